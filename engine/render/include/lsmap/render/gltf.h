#pragma once
/// @file gltf.h
/// Morphs as glTF 2.0 binary files (.glb): each mesh with its mapped shape as
/// one morph target (a shape key in Blender, morphTargetInfluences in
/// three.js) and an animation of its weight 0 -> 1 -> 0. Bytes in memory; the
/// caller writes the file.

#include <string>
#include <vector>

#include "lsmap/core/types.h"

namespace lsmap {

/// One mesh of a morph scene.
struct MorphMesh {
  std::string name;         ///< node and mesh name, e.g. "M1"
  std::string target_name;  ///< the morph target's name (mesh.extras.targetNames), e.g. "M1'"
  Points base;              ///< positions at weight 0 (one row per vertex)
  Points target;            ///< positions at weight 1 (same rows as base)
  Triangles faces;          ///< indices into the rows
  Vec3 translation = Vec3::Zero();  ///< the node's translation (to set meshes side by side)
};

/// Options of encode_glb_morph().
struct GltfOptions {
  double seconds = 2;  ///< duration of 0 -> 1 (the animation returns to 0 in as long)
};

/// A GLB (glTF 2.0 binary: 12-byte header, JSON chunk, BIN chunk) holding one
/// node per mesh: positions (float32, with the min/max glTF requires), uint32
/// indices, one morph target of POSITION deltas (target - base), initial
/// weight 0, and one animation "morph" driving every mesh's weight along
/// 0 -> 1 -> 0 (linear). Coordinates are written as they are (glTF is y-up).
/// No normals on purpose: Blender imports given normals as custom normals,
/// which do not follow a shape key, while it (and three.js, flat-shaded)
/// computes its own from the morphed positions.
/// Throws UsageError if there is no mesh, base and target rows differ, a face
/// index is out of range, or a coordinate is not finite.
std::vector<unsigned char> encode_glb_morph(const std::vector<MorphMesh>& meshes,
                                            const GltfOptions& options = {});

}  // namespace lsmap
