#pragma once
/// @file generated_meshes.h
/// Small meshes generated in tests (no files needed).

#include "lsmap/mesh/mesh.h"

namespace lsmap::test {

/// A torus grid of nu x nv vertices (radii R, r), triangulated consistently.
/// `bump` adds a smooth radial wave of that relative amplitude (0 = round tube).
Mesh torus(int nu, int nv, double R = 1.0, double r = 0.3, double bump = 0.0);

/// The torus with the faces of the grid cells in [i0, i1) x [j0, j1) removed
/// (a hole), vertex order unchanged (vertices of the hole interior become unreferenced).
Mesh torus_with_hole(int nu, int nv, int i0, int i1, int j0, int j1, double R = 1.0,
                     double r = 0.3);

}  // namespace lsmap::test
