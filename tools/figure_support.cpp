#include "figure_support.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <mutex>

#include "lsmap/core/error.h"
#include "lsmap/register/similarity.h"

namespace lsmap::cli {

std::shared_ptr<const Font> load_figure_font() {
  static std::mutex mutex;
  static std::shared_ptr<const Font> font;
  const std::lock_guard<std::mutex> lock(mutex);
  if (font) return font;
  const char* env = std::getenv("LSMAP_FONT");
  const bool from_env = env != nullptr && *env != '\0';
  const std::string path = from_env ? env : kDejaVuSans;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw_input_error(path, "",
                      from_env ? "cannot be opened (LSMAP_FONT names the font of figures)"
                               : "not found: figures need the DejaVu Sans font; install Debian's "
                                 "fonts-dejavu-core (scripts/setup.sh does) or set LSMAP_FONT to "
                                 "a TrueType font file");
  }
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  font = Font::from_bytes(std::move(bytes), path);
  return font;
}

void add_figure_options(CLI::App& app, FigureArgs& args, bool scale) {
  app.add_option("--view", args.view,
                 "front (default: the broadest side, from the PCA of the target), side, top, "
                 "three-quarter")
      ->check(CLI::IsMember({"front", "side", "top", "three-quarter"}));
  app.add_option("--up", args.up,
                 "World axis drawn up: auto (default: y or z, from the shape's principal "
                 "axes: y-up for a shape thinnest along z, z-up for one thinnest along y), x, "
                 "y, z, -x, -y, -z")
      ->check(CLI::IsMember({"auto", "x", "y", "z", "-x", "-y", "-z", "+x", "+y", "+z"}));
  if (scale) {
    app.add_option("--clip", args.clip,
                   "Colour scale ends at this percentile of the values (default 95; 100: the "
                   "maximum); higher values get the top colour, marked on the legend")
        ->check(CLI::Range(1.0, 100.0));
    app.add_flag("--log", args.log, "Logarithmic colour scale");
  }
}

FigureOptions figure_options(const FigureArgs& args) {
  FigureOptions fo;
  fo.view = parse_view(args.view);
  fo.up = parse_up_axis(args.up);
  if (!(args.clip >= 1 && args.clip <= 100)) {
    throw UsageError("--clip " + std::to_string(args.clip) + ": expected a percentile 1 to 100");
  }
  fo.clip_percentile = args.clip;
  fo.log_scale = args.log;
  fo.layout.font = load_figure_font();
  return fo;
}

std::optional<Eigen::Affine3d> landmark_alignment(const Mesh& m1, const Mesh& m2,
                                                  const std::vector<Index>& v1,
                                                  const std::vector<Index>& v2, std::string* note) {
  const size_t n = std::min(v1.size(), v2.size());
  Points from(static_cast<Index>(n), 3), to(static_cast<Index>(n), 3);
  for (size_t k = 0; k < n; ++k) {
    from.row(static_cast<Index>(k)) = m1.vertex(v1[k]).transpose();
    to.row(static_cast<Index>(k)) = m2.vertex(v2[k]).transpose();
  }
  try {
    return similarity_affine(fit_similarity(from, to));
  } catch (const InputError& e) {
    if (note != nullptr) {
      *note = std::string("figure drawn without aligning M1 to M2: ") + e.what();
    }
    return std::nullopt;
  }
}

Eigen::Affine3d similarity_affine(const Similarity& s) {
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  a.linear() = s.scale * s.rotation;
  a.translation() = s.translation;
  return a;
}

std::optional<Eigen::Affine3d> report_alignment(const nlohmann::json& report, std::string* note) {
  auto missing = [&](const std::string& why) -> std::optional<Eigen::Affine3d> {
    if (note != nullptr) *note = why;
    return std::nullopt;
  };
  const auto it = report.find("alignment");
  if (it == report.end() || !it->is_object()) return missing("report.json has no alignment");
  const nlohmann::json& a = *it;
  const auto number = [](const nlohmann::json& j) {
    return j.is_number() && std::isfinite(j.get<double>());
  };
  if (!a.contains("fitted") || !a["fitted"].is_boolean()) {
    return missing("report.json's alignment has no fitted flag");
  }
  if (!a["fitted"].get<bool>()) {
    return missing("the map was not pre-aligned (fewer than 3 or collinear landmarks)");
  }
  const nlohmann::json* rows = a.contains("rotation") ? &a["rotation"] : nullptr;
  const nlohmann::json* t = a.contains("translation") ? &a["translation"] : nullptr;
  bool ok = a.contains("scale") && number(a["scale"]) && a["scale"].get<double>() > 0 && rows &&
            rows->is_array() && rows->size() == 3 && t && t->is_array() && t->size() == 3;
  Similarity s;
  for (int i = 0; ok && i < 3; ++i) {
    const nlohmann::json& row = (*rows)[static_cast<size_t>(i)];
    ok = row.is_array() && row.size() == 3 && number((*t)[static_cast<size_t>(i)]);
    for (int j = 0; ok && j < 3; ++j) {
      ok = number(row[static_cast<size_t>(j)]);
      if (ok) s.rotation(i, j) = row[static_cast<size_t>(j)].get<double>();
    }
    if (ok) s.translation[i] = (*t)[static_cast<size_t>(i)].get<double>();
  }
  if (!ok)
    return missing("report.json's alignment is not a scale, a 3x3 rotation and a translation");
  s.scale = a["scale"].get<double>();
  return similarity_affine(s);
}

}  // namespace lsmap::cli
