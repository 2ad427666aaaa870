#pragma once
/// @file landmark_meshes.h
/// Two fixed small meshes that the landmark harnesses resolve and validate
/// parsed landmarks against: M1 a tetrahedron, M2 two disjoint triangles and an
/// isolated vertex (two components, one unreferenced vertex).

#include "lsmap/mesh/mesh.h"

namespace lsmap_fuzz {

inline const lsmap::Mesh& landmark_m1() {
  static const lsmap::Mesh m = [] {
    lsmap::Points v(4, 3);
    v << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
    lsmap::Triangles f(4, 3);
    f << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
    return lsmap::Mesh(v, f);
  }();
  return m;
}

inline const lsmap::Mesh& landmark_m2() {
  static const lsmap::Mesh m = [] {
    lsmap::Points v(7, 3);
    v << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0, 9, 9, 9;
    lsmap::Triangles f(2, 3);
    f << 0, 1, 2, 3, 4, 5;
    return lsmap::Mesh(v, f);
  }();
  return m;
}

}  // namespace lsmap_fuzz
