#pragma once
/// @file generators.h
/// The experiment pairs of thesis Tables 6.1–6.3 that the shared data lacks
/// (E2 tori, E3 Armadillo ↔ deformed Armadillo, E4 closed ↔ holed pair), built
/// deterministically: the same inputs give the same bytes on every run.

#include <string>

namespace lsmap::experiments {

/// Where the generators read and write.
struct GeneratorOptions {
  std::string out_dir;      ///< the pair's folder (created if missing)
  std::string shared_data;  ///< the ../shared/data folder
  bool verbose = true;      ///< print the summary and the landmark table to stdout
};

/// E2: "large" torus (R = 1, r = 0.5) and "small" torus (R = 1, r = 0.2), each a
/// 40 x 25 parametric grid (1000 vertices, 2000 faces), and 16 landmark pairs on
/// a 4 x 4 grid of the same parameter positions. Writes m1.off, m2.off,
/// landmarks.csv, info.json.
void generate_tori(const GeneratorOptions& options);

/// E3 analogue (Armadillo 172974 v ↔ deformed Armadillo 165954 v, 41 landmarks).
/// Writes m1.ply, m2.ply (binary), landmarks.csv, info.json. See data/README.md.
void generate_e3(const GeneratorOptions& options);

/// E4 analogue (Left Hand 53054 v ↔ Right Hand 112729 v with a small hole, 53
/// landmarks). Writes m1.ply, m2.ply (binary), landmarks.csv, info.json.
void generate_e4(const GeneratorOptions& options);

/// The million-vertex pair of issue 5: TOSCA david0 and david1 (52565 v each, in
/// identity correspondence) Loop-subdivided twice (841k v each; Loop keeps the
/// correspondence: both get the same connectivity and vertex order), and 30
/// farthest-point landmarks (i, i). Writes m1.ply, m2.ply, landmarks.csv, info.json.
void generate_million(const GeneratorOptions& options);

}  // namespace lsmap::experiments
