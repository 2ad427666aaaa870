// lsmap render: headless PNG pictures of a mesh, or the thesis' Fig. 6.2 of a
// finished `lsmap map` run. Files are read and written here; the pictures are
// made in memory by lsmap::render.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "cli_inputs.h"
#include "figure_support.h"
#include "lsmap/core/error.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/render/compose.h"
#include "lsmap/render/figures.h"
#include "lsmap/render/png.h"
#include "lsmap/render/render.h"
#include "map_folder.h"
#include "text_table.h"

namespace lsmap::cli {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string mesh, map_dir, out, size, scalar, dots, range;
  FigureArgs figure;
  int dots_column = 0;
  bool flat = false;
};

// "WxH" -> (W, H); empty keeps the defaults.
void parse_size(const std::string& text, int& w, int& h) {
  if (text.empty()) return;
  const size_t x = text.find_first_of("xX");
  auto number = [&](const std::string& s) {
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || errno != 0 || v < 1 || v > 16384) {
      throw UsageError("--size '" + text + "': expected WxH with 1 to 16384 pixels per side");
    }
    return static_cast<int>(v);
  };
  if (x == std::string::npos) throw UsageError("--size '" + text + "': expected WxH, e.g. 800x600");
  w = number(text.substr(0, x));
  h = number(text.substr(x + 1));
}

// "lo,hi" -> range.
void parse_range(const std::string& text, Scalar& lo, Scalar& hi) {
  const size_t c = text.find(',');
  char* e1 = nullptr;
  char* e2 = nullptr;
  if (c != std::string::npos) {
    const std::string a = text.substr(0, c), b = text.substr(c + 1);
    lo = std::strtod(a.c_str(), &e1);
    hi = std::strtod(b.c_str(), &e2);
    if (!a.empty() && !b.empty() && *e1 == '\0' && *e2 == '\0' && std::isfinite(lo) &&
        std::isfinite(hi) && lo < hi) {
      return;
    }
  }
  throw UsageError("--range '" + text + "': expected LO,HI with LO < HI");
}

// One value per vertex: numbers separated by blanks, commas or newlines.
Vector read_scalar(const std::string& path, Index n) {
  std::vector<Scalar> values;
  for (const TableRow& row : read_table(path, Separators::commas_or_blanks)) {
    for (const std::string& f : row.fields) {
      values.push_back(parse_number(path, row.line, f, false, "; expected one value per vertex"));
    }
  }
  if (static_cast<Index>(values.size()) != n) {
    throw_input_error(path, "",
                      "has " + std::to_string(values.size()) +
                          " values; expected one per vertex (" + std::to_string(n) + ")");
  }
  return Eigen::Map<const Vector>(values.data(), n);
}

// Column `column` of every line: vertex indices of the mesh.
std::vector<Index> read_vertex_column(const std::string& path, int column, Index n,
                                      const std::string& what) {
  std::vector<Index> out;
  for (const TableRow& row : read_table(path, Separators::commas_or_blanks)) {
    if (static_cast<int>(row.fields.size()) <= column) {
      throw_input_error(path, "line " + std::to_string(row.line),
                        "has " + std::to_string(row.fields.size()) + " fields; expected at least " +
                            std::to_string(column + 1));
    }
    out.push_back(parse_vertex(path, row.line, row.fields[static_cast<size_t>(column)], n, what));
  }
  return out;
}

void write_png(const std::string& path, const std::vector<unsigned char>& bytes) {
  write_file_atomically(path, [&](std::ostream& os) {
    os.write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  });
}

std::vector<Index> unique_sorted(std::vector<Index> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

int run_map_figure(const RenderArgs& a, const FigureOptions& fo) {
  const MapFolder folder(a.map_dir);
  const Mesh m1 = read_mesh(folder.input_path(1));
  const Mesh m2 = read_mesh(folder.input_path(2));
  const Mesh m1_as_m2 = folder.read_mapped(MapDirection::m1_to_m2, m1);
  const Mesh m2_as_m1 = folder.read_mapped(MapDirection::m2_to_m1, m2);
  const auto [c1, c2] = folder.read_correspondence_vertices(m1.num_vertices(), m2.num_vertices());
  const nlohmann::json& report = folder.report();
  const std::string report_path = folder.report_path();
  // The first constraints.initial pairs are the user's landmarks (lsmap map
  // writes them first); without that count every pair is drawn small.
  size_t initial = 0;
  if (const auto it = report.find("constraints"); it != report.end() && it->is_object() &&
                                                  it->contains("initial") &&
                                                  (*it)["initial"].is_number_unsigned()) {
    initial = std::min((*it)["initial"].get<size_t>(), c1.size());
  } else {
    std::cerr << "lsmap render: note: " << report_path
              << " has no constraints.initial; landmarks are not told apart\n";
  }
  FigureConstraints c;
  c.landmarks1.assign(c1.begin(), c1.begin() + initial);
  c.landmarks2.assign(c2.begin(), c2.begin() + initial);
  c.enrichment1 = unique_sorted({c1.begin() + initial, c1.end()});
  c.enrichment2 = unique_sorted({c2.begin() + initial, c2.end()});
  FigureOptions options = fo;
  // The pre-alignment the map used (report.json); a folder without one (older
  // than schema 2) gets it fitted from the landmarks, as lsmap map would.
  std::string note;
  options.m1_to_m2 = report_alignment(report, &note);
  if (!options.m1_to_m2 && report.contains("alignment")) {
    std::cerr << "lsmap render: note: figure drawn without aligning M1 to M2: " << note << "\n";
  } else if (!options.m1_to_m2) {
    note.clear();
    options.m1_to_m2 = landmark_alignment(m1, m2, c.landmarks1, c.landmarks2, &note);
    if (!note.empty()) std::cerr << "lsmap render: note: " << note << "\n";
  }
  write_png(a.out, figure_6_2_png(m1, m1_as_m2, m2, m2_as_m1, c, options));
  std::cout << "lsmap render: Fig. 6.2 of " << a.map_dir << " (" << c.landmarks1.size()
            << " landmarks, " << c.enrichment1.size() << " + " << c.enrichment2.size()
            << " enrichment vertices) -> " << a.out << "\n";
  return 0;
}

int run_render(const RenderArgs& a) {
  if (a.mesh.empty() == a.map_dir.empty()) {
    throw UsageError("render: give either a MESH or --map DIR (exactly one)");
  }
  int w = 0, h = 0;
  parse_size(a.size, w, h);
  FigureOptions fo = figure_options(a.figure);
  fo.smooth = !a.flat;
  if (!a.map_dir.empty()) {
    if (!a.scalar.empty() || !a.dots.empty()) {
      throw UsageError("render --map: --scalar and --dots apply to a single MESH only");
    }
    if (w > 0) {
      fo.panel_width = w;
      fo.panel_height = h;
    }
    if (!a.range.empty()) {
      Scalar lo = 0, hi = 0;
      parse_range(a.range, lo, hi);
      fo.range_max = hi;
    }
    return run_map_figure(a, fo);
  }

  const Mesh mesh = read_mesh(a.mesh);
  RenderStyle style;
  if (w > 0) {
    style.width = w;
    style.height = h;
  }
  style.view = fo.view;
  style.smooth = fo.smooth;
  style.camera = fit_camera({&mesh.vertices()}, fo.view, pca_frame(mesh.vertices(), fo.up),
                            style.width, style.height);
  std::vector<Scalar> values;
  if (!a.scalar.empty()) {
    style.color_source = ColorSource::scalar;
    style.scalar = read_scalar(a.scalar, mesh.num_vertices());
    values.assign(style.scalar.data(), style.scalar.data() + style.scalar.size());
    ColorScale scale = make_color_scale(values, fo.clip_percentile, fo.log_scale, false);
    if (!a.range.empty()) parse_range(a.range, scale.lo, scale.hi);
    if (scale.log && !(scale.lo > 0)) {
      throw UsageError("--log with --range '" + a.range + "': expected LO > 0");
    }
    style.scale = scale;
  } else if (mesh.attributes().colors.rows() == mesh.num_vertices() && mesh.num_vertices() > 0) {
    style.color_source = ColorSource::vertex_colors;
    style.colors = mesh.attributes().colors.leftCols(3);
  }
  if (!a.dots.empty()) {
    DotSet dots;
    for (const Index v : read_vertex_column(a.dots, a.dots_column, mesh.num_vertices(), a.mesh)) {
      dots.points.push_back(mesh.vertex(v));
    }
    style.dots.push_back(std::move(dots));
  }
  Image image = render_mesh(mesh, style);
  if (style.color_source == ColorSource::scalar) {
    const ColorScale scale = *style.scale;
    Scalar max_value = -std::numeric_limits<Scalar>::infinity();
    for (const Scalar v : values) {
      if (std::isfinite(v)) max_value = std::max(max_value, v);
    }
    LegendOptions legend;
    legend.caption = fs::path(a.scalar).filename().string() + (scale.log ? ", log scale" : "") +
                     " (max " + format_value(max_value) + ")";
    legend.clipped_high = max_value > scale.hi;
    if (legend.clipped_high && a.range.empty()) {
      legend.high_note = format_value(fo.clip_percentile) + "th percentile";
    }
    ComposeOptions co = fo.layout;
    image = compose_column(
        {image, legend_bar(std::clamp(image.width() / 2, 100, 640), 14, scale, legend, co)}, co);
  }
  write_png(a.out, encode_png(image));
  std::cout << "lsmap render: " << a.mesh << " (" << to_string(fo.view) << ", " << image.width()
            << "x" << image.height() << ") -> " << a.out << "\n";
  return 0;
}

const Register reg{Command{
    "render", "Headless PNG pictures of a mesh, or of a map result (thesis Fig. 6.2)",
    [](CLI::App& app) -> std::function<int()> {
      auto a = std::make_shared<RenderArgs>();
      app.add_option("mesh", a->mesh,
                     "Mesh to render (OBJ/OFF/PLY/STL; its vertex colours are used if it has any); "
                     "or use --map");
      app.add_option("--map", a->map_dir,
                     "Output folder of lsmap map: render thesis Fig. 6.2 (M1 | M2' | M1' | M2, "
                     "coloured by approximation error, the landmarks numbered, the enrichment "
                     "constraints as small dots; M1 aligned to M2 by the landmarks' similarity, "
                     "one camera for all panels)");
      app.add_option("--out,-o", a->out, "PNG file to write (atomically)")->required();
      add_figure_options(app, a->figure, true);
      app.add_option("--size", a->size,
                     "Image size WxH (default 800x800; with --map the size of one panel, "
                     "default 400x400)");
      app.add_option("--scalar", a->scalar,
                     "Colour by a per-vertex scalar (viridis), one value per vertex; adds a "
                     "legend under the picture");
      app.add_option("--range", a->range,
                     "Colour scale range LO,HI (default: the data's minimum to --clip's "
                     "percentile; with --map only HI is used, the error scale is 0..HI)");
      app.add_option("--dots", a->dots,
                     "Draw vertices as dots: a CSV whose lines start with vertex "
                     "indices (# comments), e.g. correspondences.csv");
      app.add_option("--dots-column", a->dots_column,
                     "Which comma-separated column of --dots holds the indices (default 0)")
          ->check(CLI::NonNegativeNumber);
      app.add_flag("--flat", a->flat, "Flat shading (triangle normals) instead of smooth");
      app.footer(
          "Text uses DejaVu Sans (/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf, Debian's "
          "fonts-dejavu-core; $LSMAP_FONT overrides).\n"
          "Examples:\n"
          "  lsmap render --map out/demo --out fig.png\n"
          "  lsmap render --map out/e1 --up z --view three-quarter --log --out fig.png\n"
          "  lsmap render horse.ply --size 800x600 --out horse.png\n"
          "  lsmap render cow.off --scalar field.txt --clip 99 --out field.png");
      return [a] { return run_render(*a); };
    }}};

}  // namespace
}  // namespace lsmap::cli
