#pragma once
/// @file test_data.h
/// Paths to the real meshes tests read (never copied into the repository).

#include <string>

namespace lsmap::test {

/// Path of a file under ../shared/data (e.g. "paper/horse.ply"). Fails the
/// current test (and returns the path anyway) if the file does not exist.
std::string shared_data(const std::string& relative);
/// Path of a CGAL demo mesh (e.g. "armadillo.off"), unpacked by scripts/setup.sh.
std::string cgal_mesh(const std::string& name);
/// Path of a file in the repository (e.g. "data/torus.off").
std::string source_file(const std::string& relative);
/// A fresh empty temporary directory for this test (removed by the OS, not the test).
std::string temp_dir();

}  // namespace lsmap::test
