#pragma once
/// @file figure_support.h
/// What the picture-making subcommands (map --pictures, render, morph --picture,
/// eval --plot, transfer --picture) share: the font file, the figure options on
/// the command line, and the landmark alignment of M1 onto M2.

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/register/similarity.h"
#include "lsmap/render/figures.h"
#include "lsmap/render/font.h"

namespace lsmap::cli {

/// The standard Debian path of DejaVu Sans (package fonts-dejavu-core).
inline constexpr const char* kDejaVuSans = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// The figure font: the file $LSMAP_FONT if set, else kDejaVuSans, read once
/// per process. Throws InputError naming the path (and the package to install)
/// when it is missing or not a font.
std::shared_ptr<const Font> load_figure_font();

/// The command-line figure options.
struct FigureArgs {
  std::string view = "front", up = "auto";
  double clip = 95;
  bool log = false;
};

/// Adds --view and --up and, with `scale`, --clip and --log.
void add_figure_options(CLI::App& app, FigureArgs& args, bool scale);

/// FigureOptions from `args` (view, up, clip, log) with the figure font loaded.
/// Throws UsageError for a bad --view / --up / --clip, InputError as load_figure_font().
FigureOptions figure_options(const FigureArgs& args);

/// The similarity taking the landmarks of M1 (vertices v1) onto those of M2
/// (v2) (fit_similarity), as an affine map, for drawing M1 in M2's frame.
/// Empty when fit_similarity refuses (fewer than 3 or collinear landmarks):
/// then `note`, when given, says why and the figure is drawn unaligned.
std::optional<Eigen::Affine3d> landmark_alignment(const Mesh& m1, const Mesh& m2,
                                                  const std::vector<Index>& v1,
                                                  const std::vector<Index>& v2,
                                                  std::string* note = nullptr);

/// `s` (x -> scale * rotation * x + translation) as an affine map.
Eigen::Affine3d similarity_affine(const Similarity& s);

/// The pre-alignment lsmap map recorded in a report.json (`alignment`:
/// fitted, scale, rotation, translation; docs/formats.md), so that a figure
/// draws M1 in M2's frame with the very transform the map used. Empty when
/// the report says it was not fitted, and also when the report has no
/// well-formed `alignment` (a map folder older than schema 2): then `note`,
/// when given, says so, and the caller may fit one from the landmarks.
std::optional<Eigen::Affine3d> report_alignment(const nlohmann::json& report,
                                                std::string* note = nullptr);

}  // namespace lsmap::cli
