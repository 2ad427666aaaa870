#pragma once
// Small meshes and helpers shared by the landmark tests.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/mesh/mesh.h"
#include "test_data.h"

namespace lsmap::test {

/// A closed tetrahedron shifted by `offset`, vertices offset.. in `v`, faces in `f`
/// starting at row `first_vertex` / `first_face`.
inline void add_tetrahedron(Points& v, Triangles& f, Index first_vertex, Index first_face,
                            const Vec3& offset) {
  v.row(first_vertex + 0) = (offset + Vec3(0, 0, 0)).transpose();
  v.row(first_vertex + 1) = (offset + Vec3(1, 0, 0)).transpose();
  v.row(first_vertex + 2) = (offset + Vec3(0, 1, 0)).transpose();
  v.row(first_vertex + 3) = (offset + Vec3(0, 0, 1)).transpose();
  const Index a = first_vertex;
  f.row(first_face + 0) << a + 0, a + 2, a + 1;
  f.row(first_face + 1) << a + 0, a + 1, a + 3;
  f.row(first_face + 2) << a + 1, a + 2, a + 3;
  f.row(first_face + 3) << a + 0, a + 3, a + 2;
}

/// One tetrahedron (4 vertices, 4 faces).
inline Mesh tetrahedron(const std::string& source = "tet.off") {
  Points v(4, 3);
  Triangles f(4, 3);
  add_tetrahedron(v, f, 0, 0, Vec3::Zero());
  return Mesh(v, f, {}, {}, source);
}

/// Two disjoint tetrahedra (vertices 0-3 and 4-7, faces 0-3 and 4-7), plus
/// `unreferenced` extra vertices that no face uses.
inline Mesh two_tetrahedra(const std::string& source = "two-tets.off", Index unreferenced = 0) {
  Points v(8 + unreferenced, 3);
  Triangles f(8, 3);
  add_tetrahedron(v, f, 0, 0, Vec3::Zero());
  add_tetrahedron(v, f, 4, 4, Vec3(5, 0, 0));
  for (Index i = 0; i < unreferenced; ++i) v.row(8 + i) << 10, 10, 10 + i;
  return Mesh(v, f, {}, {}, source);
}

/// The message of the InputError that `f` throws (fails the test if it throws
/// nothing or something else).
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return {};
}

/// Opens a file of shared/data for reading (fails the test if it cannot).
inline std::ifstream open_shared(const std::string& relative) {
  std::ifstream in(shared_data(relative), std::ios::binary);
  EXPECT_TRUE(in.good()) << relative;
  return in;
}

}  // namespace lsmap::test
