#pragma once
/// @file test_meshes.h
/// Small generated meshes and a minimal OFF reader for the Laplacian tests.

#include <string>

#include "lsmap/mesh/mesh.h"

namespace lsmap::test {

/// Planar (z = 0) triangulation of an nx x ny grid of unit cells. Every vertex
/// is moved by a uniform random offset of up to `jitter` (< 0.25) cell sizes in
/// x and y, and each cell is split along a random diagonal when
/// `random_diagonals`, which makes many triangles obtuse. Orientation stays
/// positive for jitter < 0.25.
Mesh planar_grid(int nx, int ny, double jitter, unsigned seed, bool random_diagonals);

/// True iff vertex i of planar_grid(nx, ny, ...) lies on the boundary.
bool planar_grid_is_boundary(int nx, int ny, int i);

/// Regular icosahedron inscribed in the unit sphere (12 v, 20 f).
Mesh icosahedron();

/// Icosahedron subdivided `levels` times (each triangle into four), projected
/// onto the unit sphere: 10 * 4^levels + 2 vertices.
Mesh icosphere(int levels);

/// Torus with nu x nv vertices, radii R (tube centre) and r (tube).
Mesh torus(int nu, int nv, double R, double r);

/// A regular-ish tetrahedron (4 v, 4 f).
Mesh tetrahedron();

/// The disjoint union of a and b, b translated by `offset` along x.
Mesh disjoint_union(const Mesh& a, const Mesh& b, double offset);

/// Reads a plain ASCII OFF file (triangles only; polygons fanned). For tests
/// only: the tests use lsmap::io's read_mesh when its header is present.
Mesh read_off(const std::string& path);

}  // namespace lsmap::test
