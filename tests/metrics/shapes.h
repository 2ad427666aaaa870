#pragma once
// Small generated meshes for the metrics tests.

#include "lsmap/mesh/mesh.h"

namespace lsmap::test {

/// A flat (nx+1) x (ny+1) vertex grid in the z = 0 plane with unit spacing;
/// vertex (i, j) has index j * (nx + 1) + i and position (i, j, 0); every
/// square is split along its (i, j)-(i+1, j+1) diagonal. Counter-clockwise
/// seen from +z.
Mesh flat_grid(int nx, int ny);

/// An icosphere of radius `radius` centred at the origin: the icosahedron
/// with every face subdivided `levels` times and the vertices pushed onto the
/// sphere. Outward-facing (counter-clockwise seen from outside).
Mesh icosphere(int levels, double radius = 1.0);

/// The same mesh with every face's orientation reversed.
Mesh flipped(const Mesh& mesh);

}  // namespace lsmap::test
