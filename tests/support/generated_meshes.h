#pragma once
/// @file generated_meshes.h
/// The meshes tests generate (no files needed), in one place: every test that
/// builds a mesh in code takes it from here. Each generator is deterministic;
/// their vertex and face orders are part of what tests rely on, so a change
/// here changes the meshes of every test that uses it.

#include <array>
#include <string>
#include <vector>

#include "lsmap/mesh/mesh.h"

namespace lsmap::test {

// --- Building blocks ---------------------------------------------------------

/// A mesh from a vertex list and a face list (no attributes).
Mesh mesh_from(const std::vector<Vec3>& v, const std::vector<std::array<Index, 3>>& f,
               const std::string& name = "test");

/// The corners (shift, 0, 0), (shift + 1, 0, 0), (shift, 1, 0), (shift, 0, 1).
std::vector<Vec3> tetra_points(Scalar shift = 0);
/// Outward faces of tetra_points(): {0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}.
extern const std::vector<std::array<Index, 3>> kTetraFaces;

/// Writes a closed tetrahedron shifted by `offset` into `v` (rows first_vertex..+3)
/// and `f` (rows first_face..+3): the corners of tetra_points(), faces {0, 2, 1},
/// {0, 1, 3}, {1, 2, 3}, {0, 3, 2}.
void add_tetrahedron(Points& v, Triangles& f, Index first_vertex, Index first_face,
                     const Vec3& offset);

// --- Tetrahedra and spheres --------------------------------------------------

/// tetra_points() with kTetraFaces, source "test".
Mesh corner_tetrahedron();
/// A regular-ish tetrahedron (4 v, 4 f): (1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1.3).
Mesh skew_tetrahedron();
/// One tetrahedron from add_tetrahedron() (4 vertices, 4 faces).
Mesh tetrahedron(const std::string& source = "tet.off");
/// Two disjoint tetrahedra (vertices 0-3 and 4-7, faces 0-3 and 4-7, the second
/// shifted by 5 along x), plus `unreferenced` extra vertices that no face uses.
Mesh two_tetrahedra(const std::string& source = "two-tets.off", Index unreferenced = 0);

/// The icosahedron with corners (0, ±1, ±φ) and their cyclic permutations, not
/// normalized (12 v, 20 f), source "test".
Mesh golden_icosahedron();
/// The regular icosahedron inscribed in the unit sphere: icosphere(0).
Mesh icosahedron();
/// An icosphere of radius `radius` centred at the origin: the unit icosahedron
/// with every face subdivided `levels` times into four and the vertices pushed
/// onto the sphere (10 · 4^levels + 2 vertices). Outward-facing.
Mesh icosphere(int levels, double radius = 1.0);
/// A latitude-longitude sphere of radius r around c, poles on the y axis; with
/// `segments` divisible by 4 it has vertices at c ± (0, 0, r).
Mesh uv_sphere(int rings = 24, int segments = 48, Scalar r = 1, Vec3 c = Vec3::Zero());

// --- Tori ----------------------------------------------------------------------

/// A torus grid of nu x nv vertices (radii R, r; vertex i * nv + j), triangulated
/// consistently. `bump` adds a smooth radial wave of that relative amplitude.
Mesh torus(int nu, int nv, double R = 1.0, double r = 0.3, double bump = 0.0);
/// The torus with the faces of the grid cells in [i0, i1) x [j0, j1) removed
/// (a hole), vertex order unchanged (vertices of the hole interior become unreferenced).
Mesh torus_with_hole(int nu, int nv, int i0, int i1, int j0, int j1, double R = 1.0,
                     double r = 0.3);
/// A bumpy torus grid (tube radius 0.3 + 0.05 sin 5u cos 3w): irregular enough
/// that nearest-point answers are not trivial.
Mesh bumpy_torus(int nu, int nv);
/// A torus as an n x m periodic grid, radii 1 and 0.4, vertex j * n + i (genus 1, closed).
Mesh thick_torus(int n, int m);

// --- Planes and strips ---------------------------------------------------------

/// Planar (z = 0) triangulation of an nx x ny grid of unit cells. Every vertex
/// is moved by a uniform random offset of up to `jitter` (< 0.25) cell sizes in
/// x and y, and each cell is split along a random diagonal when
/// `random_diagonals`, which makes many triangles obtuse. Orientation stays
/// positive for jitter < 0.25.
Mesh planar_grid(int nx, int ny, double jitter, unsigned seed, bool random_diagonals);
/// True iff vertex i of planar_grid(nx, ny, ...) lies on the boundary.
bool planar_grid_is_boundary(int nx, int ny, int i);
/// A flat (nx+1) x (ny+1) vertex grid in the z = 0 plane with unit spacing;
/// vertex (i, j) has index j * (nx + 1) + i and position (i, j, 0); every
/// square is split along its (i, j)-(i+1, j+1) diagonal. Counter-clockwise
/// seen from +z.
Mesh flat_grid(int nx, int ny);
/// An n x m grid of quads in the plane z = 0 with wavy vertex positions, split
/// into triangles (one boundary loop).
Mesh wavy_plane_grid(int n, int m);
/// An m x n grid of quads split into triangles; `wrap` glues opposite sides into a torus.
Mesh quad_grid(Index m, Index n, bool wrap);
/// A Möbius strip of n quads (2n vertices, 2n triangles).
Mesh moebius(Index n);

// --- Operations --------------------------------------------------------------

/// The disjoint union of a and b, b translated by `offset` along x.
Mesh disjoint_union(const Mesh& a, const Mesh& b, double offset);
/// The same mesh with every face's orientation reversed.
Mesh flipped(const Mesh& mesh);

/// Reads a plain ASCII OFF file (triangles only; polygons fanned), independent
/// of lsmap::io, for tests that check io against it. Throws std::runtime_error.
Mesh read_plain_off(const std::string& path);

}  // namespace lsmap::test
