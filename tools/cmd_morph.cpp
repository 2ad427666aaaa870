// lsmap morph: the linear morph from M1 (aligned onto M1' by a similarity) to
// M1' (thesis Fig. 6.4): mesh frames, a glTF scene with M1' as a morph target,
// or a picture strip.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli_common.h"
#include "figure_support.h"
#include "lsmap/core/error.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/pipeline/surface_mapper.h"
#include "lsmap/register/similarity.h"
#include "lsmap/render/figures.h"
#include "lsmap/render/gltf.h"
#include "lsmap/render/png.h"
#include "output_stage.h"

namespace lsmap::cli {
namespace {

namespace fs = std::filesystem;

/// More frames than this is a mistake, not a morph (issue 15: no hangs).
constexpr int kMaxFrames = 10000;
/// Panels of --picture at most (evenly spread over t = 0 .. 1).
constexpr int kMaxPictureFrames = 8;

struct MorphArgs {
  std::string from, to, out, format = "obj", picture;
  std::vector<std::string> second;  // M2 M2'
  FigureArgs figure;
  int frames = 4;
  bool no_align = false;
};

// One morph: start (M1, moved by the similarity unless --no-align) and end (M1').
struct Morph {
  Mesh mesh;     // M1's connectivity and attributes
  Points start;  // frame t = 0
  Points end;    // frame t = 1
  std::string name, end_name;
};

Morph load_morph(const std::string& from, const std::string& to, bool align,
                 const std::string& name) {
  Mesh m = read_mesh(from);
  const Mesh target = read_mesh(to);
  if (target.num_vertices() != m.num_vertices() || target.faces() != m.faces()) {
    throw_input_error(to, "",
                      "has " + std::to_string(target.num_vertices()) + " vertices / " +
                          std::to_string(target.num_faces()) +
                          " faces or other faces; expected the connectivity of " + from +
                          " (a mapped mesh such as m1_as_m2 from lsmap map)");
  }
  Morph r{m, m.vertices(), target.vertices(), name, name + "'"};
  if (align) {
    // Every vertex of M1 corresponds to the same vertex of M1': the best
    // similarity between them puts M1 where M1' is, so that the morph shows the
    // change of shape rather than a move across the scene.
    try {
      r.start = fit_similarity(m.vertices(), target.vertices()).apply(m.vertices());
    } catch (const InputError& e) {
      throw_input_error(
          from, "",
          std::string("cannot be aligned onto ") + to + " (" + e.what() + "); pass --no-align");
    }
  }
  return r;
}

std::vector<Mesh> frames_of(const Morph& m, int n) {
  std::vector<Mesh> out;
  for (int k = 0; k < n; ++k) {
    const double t = n > 1 ? static_cast<double>(k) / (n - 1) : 0;
    out.push_back(m.mesh.with_vertices(morph_frame(m.start, m.end, t)));
  }
  return out;
}

// Translation putting `b`'s meshes to the right of `a`'s (+x, a tenth of a gap).
Vec3 beside(const Morph& a, const Morph& b) {
  const Scalar a_hi = std::max(a.start.col(0).maxCoeff(), a.end.col(0).maxCoeff());
  const Scalar a_lo = std::min(a.start.col(0).minCoeff(), a.end.col(0).minCoeff());
  const Scalar b_lo = std::min(b.start.col(0).minCoeff(), b.end.col(0).minCoeff());
  return {a_hi - b_lo + 0.1 * (a_hi - a_lo), 0, 0};
}

void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  write_file_atomically(path, [&](std::ostream& os) {
    os.write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  });
}

int run_morph(const MorphArgs& a) {
  if (a.frames < 2 || a.frames > kMaxFrames) {
    throw UsageError("--frames " + std::to_string(a.frames) + ": expected 2 (the two ends) to " +
                     std::to_string(kMaxFrames));
  }
  if (a.out.empty() && a.picture.empty()) {
    throw UsageError("morph: nothing to write; give --out and/or --picture");
  }
  const bool gltf = a.format == "gltf";
  if (gltf && !a.out.empty() && fs::path(a.out).extension() != ".glb") {
    throw UsageError("--format gltf: --out '" + a.out + "' should name a .glb file");
  }
  // Fonts and options before the work, so that a missing font fails early.
  FigureOptions fo;
  if (!a.picture.empty()) fo = figure_options(a.figure);

  std::vector<Morph> morphs{load_morph(a.from, a.to, !a.no_align, "M1")};
  if (!a.second.empty()) morphs.push_back(load_morph(a.second[0], a.second[1], !a.no_align, "M2"));

  // Everything in memory first; then the files, all or none.
  std::vector<unsigned char> glb, png;
  if (gltf && !a.out.empty()) {
    std::vector<MorphMesh> scene;
    for (size_t k = 0; k < morphs.size(); ++k) {
      const Morph& m = morphs[k];
      MorphMesh mm{m.name, m.end_name, m.start, m.end, m.mesh.faces(), Vec3::Zero()};
      if (k == 1) mm.translation = beside(morphs[0], m);
      scene.push_back(std::move(mm));
    }
    glb = encode_glb_morph(scene);
  }
  if (!a.picture.empty()) {
    const int n = std::min(a.frames, kMaxPictureFrames);
    fo.panel_width = fo.panel_height = 260;
    std::vector<Image> rows;
    for (const Morph& m : morphs) rows.push_back(morph_strip(frames_of(m, n), fo));
    png = encode_png(compose_column(rows, fo.layout));
  }

  OutputStage stage;
  if (!a.out.empty() && !gltf) {
    stage.create_folder(a.out);
    for (const Morph& m : morphs) {
      const std::vector<Mesh> frames = frames_of(m, a.frames);
      for (int k = 0; k < a.frames; ++k) {
        char name[64];
        std::snprintf(name, sizeof name, "/%sframe_%03d.", m.name == "M1" ? "" : "m2_", k);
        write_mesh(stage.path_for(a.out + name + a.format), frames[k]);
      }
    }
  }
  if (!glb.empty()) write_bytes(stage.path_for(a.out), glb);
  if (!png.empty()) write_bytes(stage.path_for(a.picture), png);
  stage.commit();
  std::cout << "lsmap morph: " << (a.no_align ? "unaligned" : "aligned by a similarity") << ", "
            << morphs.size() << (morphs.size() == 1 ? " mesh" : " meshes");
  if (!a.out.empty()) {
    std::cout << (gltf ? ", morph target" : ", " + std::to_string(a.frames) + " frames") << " -> "
              << a.out;
  }
  if (!a.picture.empty()) std::cout << ", picture -> " << a.picture;
  std::cout << "\n";
  return 0;
}

const Register reg{Command{
    "morph", "Linear morph from a mesh to its mapped copy: frames, a glTF shape key or a picture",
    [](CLI::App& app) -> std::function<int()> {
      auto a = std::make_shared<MorphArgs>();
      app.add_option("mesh", a->from, "The mesh M1")->required();
      app.add_option("mapped", a->to, "Its mapped copy M1' (same connectivity), e.g. m1_as_m2.obj")
          ->required();
      app.add_option("--out,-o", a->out,
                     "obj/off/ply: output folder for frame_000.* ... frame_<N-1>.*; gltf: the "
                     ".glb file");
      app.add_option("--frames,-n", a->frames,
                     "Number of frames including both ends (default 4; 2 to 10000)");
      app.add_option("--format", a->format,
                     "obj (default), off, ply: one mesh per frame; gltf: one .glb with M1 and M1' "
                     "as its morph target (a shape key in Blender and three.js), animated "
                     "0 -> 1 -> 0")
          ->check(CLI::IsMember({"obj", "off", "ply", "gltf"}));
      app.add_option("--m2", a->second,
                     "M2 M2': also morph M2 onto M2' (e.g. m2.off out/m2_as_m1.obj): a second "
                     "mesh in the .glb, beside the first, a second row in --picture, "
                     "m2_frame_* in the folder")
          ->expected(2);
      app.add_flag("--no-align", a->no_align,
                   "Start from M1 where it is. By default M1 is first moved onto M1' by the "
                   "least-squares similarity of their vertices (every vertex of M1 corresponds "
                   "to the same vertex of M1'), so the morph shows the change of shape only");
      app.add_option("--picture", a->picture,
                     "Also write a PNG strip of up to 8 frames t = 0 .. 1 (thesis Fig. 6.4)");
      add_figure_options(app, a->figure, false);
      app.footer(
          "Examples:\n"
          "  lsmap morph cow.off out/m1_as_m2.obj --out frames --frames 10\n"
          "  lsmap morph cow.off out/m1_as_m2.obj --format gltf --out cow.glb "
          "--m2 bull.off out/m2_as_m1.obj\n"
          "  lsmap morph cow.off out/m1_as_m2.obj --picture morph.png");
      return [a] { return run_morph(*a); };
    }}};

}  // namespace
}  // namespace lsmap::cli
