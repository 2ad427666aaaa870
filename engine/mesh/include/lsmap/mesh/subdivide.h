#pragma once
/// @file subdivide.h
/// Uniform 1-to-4 triangle subdivision: midpoint (linear) and Loop's scheme.
///
/// Both functions split every triangle (a, b, c) into four by one new vertex on
/// each unique edge. Vertex order of the result: the old vertices first, in
/// their order (index i stays i), then one vertex per unique edge in the edge
/// order of edges() in topology.h (edge e, with end points a < b sorted
/// lexicographically, becomes vertex V + e). Face f becomes faces 4f .. 4f+3:
/// (a, m_ab, m_ca), (m_ab, b, m_bc), (m_ca, m_bc, c), (m_ab, m_bc, m_ca), so the
/// orientation of every face is kept. The result has V + E vertices and 4F faces
/// and the same topology (Euler characteristic, boundary loops, components).
///
/// Per-vertex attributes (colours, normals, per-vertex UVs) are carried with
/// the same linear stencil as the positions (normals are therefore not unit
/// length). Per-corner UVs (OBJ `vt`) are dropped. The result is deterministic:
/// it depends only on the input arrays, never on threads or addresses.

#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// Midpoint (linear) subdivision: old vertices keep their positions, each edge
/// gets its midpoint, so the surface does not move.
/// Throws InputError if a face has a repeated vertex index.
/// O(V + F log F).
Mesh midpoint_subdivide(const Mesh& mesh);

/// One step of Loop subdivision (Loop 1987), with the usual boundary rules.
///
/// - Interior edge (two faces (a, b, c) and (b, a, d)): 3/8 (a + b) + 1/8 (c + d).
/// - Boundary or non-manifold edge (one face side, or more than two): (a + b) / 2,
///   i.e. such edges are creases and boundary curves are subdivided as curves.
/// - Interior vertex of valence n: (1 − nβ) v + β Σ neighbours, with Loop's
///   β = (5/8 − (3/8 + 1/4 cos(2π/n))²) / n.
/// - Vertex on exactly two crease edges (a regular boundary vertex): 3/4 v + 1/8
///   (sum of its two crease neighbours), so a boundary curve only depends on itself.
/// - Any other vertex (a corner with one or more than two crease edges, a pinch
///   vertex whose faces form several fans, an unreferenced vertex): kept in place.
///
/// A planar input stays in its plane (every stencil is an affine combination).
/// Throws InputError if a face has a repeated vertex index. O(V + F log F).
Mesh loop_subdivide(const Mesh& mesh);

}  // namespace lsmap
