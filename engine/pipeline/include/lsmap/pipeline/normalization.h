#pragma once
/// @file normalization.h
/// Both meshes of a map in their unit frames (lsmap/mesh/unit_frame.h), and
/// the way back (issue 15): SurfaceMapper computes on the unit-frame copies,
/// so coordinates of any finite size map as at scale 1 (the method is
/// scale-invariant: every tolerance is relative), and its results are scaled
/// back into each mesh's units.

#include "lsmap/core/side.h"
#include "lsmap/mesh/unit_frame.h"
#include "lsmap/pipeline/map_result.h"

namespace lsmap {

/// M1 and M2, each in its own unit frame.
class UnitMeshes {
 public:
  /// @throws InputError naming the file of a mesh whose bounding box is zero
  ///   or whose diagonal exceeds the largest double (unit_frame()).
  UnitMeshes(const Mesh& m1, const Mesh& m2);

  /// The unit-frame copy of side s's mesh (source name, connectivity and
  /// attributes kept).
  const Mesh& mesh(Side s) const { return meshes_[s]; }
  const UnitFrame& frame(Side s) const { return frames_[s]; }

  /// Positions computed in side s's unit frame, in that mesh's units.
  /// @throws InputError naming side s's file if a coordinate overflows.
  Points to_input_units(Side s, const Points& unit_positions, const char* what) const;

  /// A result computed on the unit-frame meshes, in the input units: M1'
  /// (M2's units), M2' (M1's), the alignment and the registration's mean
  /// distances. Everything else is unitless or relative already.
  /// @throws InputError as to_input_units().
  MapResult to_input_units(MapResult unit_result) const;

 private:
  Sides<const Mesh*> inputs_;
  Sides<UnitFrame> frames_;
  Sides<Mesh> meshes_;
};

}  // namespace lsmap
