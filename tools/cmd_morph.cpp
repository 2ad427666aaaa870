// lsmap morph: frames of the linear morph from M1 to M1' (thesis Fig. 6.4).
#include <cstdio>
#include <iostream>

#include "cli_common.h"
#include "lsmap/core/error.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/pipeline/surface_mapper.h"
#include "output_stage.h"

namespace lsmap::cli {
namespace {

struct MorphArgs {
  std::string from, to, out, format = "obj";
  int frames = 4;
};

int run_morph(const MorphArgs& a) {
  const Mesh m = read_mesh(a.from);
  const Mesh target = read_mesh(a.to);
  if (target.num_vertices() != m.num_vertices() || target.faces() != m.faces()) {
    throw_input_error(a.to, "",
                      "has " + std::to_string(target.num_vertices()) + " vertices / " +
                          std::to_string(target.num_faces()) +
                          " faces or other faces; expected the connectivity of " + a.from +
                          " (a mapped mesh such as m1_as_m2 from lsmap map)");
  }
  if (a.frames < 2) throw UsageError("--frames: expected at least 2 (the two ends)");
  // All frames appear together or not at all (OutputStage, row 32).
  OutputStage stage;
  stage.create_folder(a.out);
  for (int k = 0; k < a.frames; ++k) {
    const double t = static_cast<double>(k) / (a.frames - 1);
    char name[64];
    std::snprintf(name, sizeof name, "/frame_%03d.", k);
    write_mesh(stage.path_for(a.out + name + a.format),
               m.with_vertices(morph_frame(m.vertices(), target.vertices(), t)));
  }
  stage.commit();
  std::cout << "lsmap morph: " << a.frames << " frames -> " << a.out << "\n";
  return 0;
}

const Register reg{Command{
    "morph", "Linear morph frames from a mesh to its mapped copy (thesis Fig. 6.4)",
    [](CLI::App& app) -> std::function<int()> {
      auto a = std::make_shared<MorphArgs>();
      app.add_option("mesh", a->from, "The mesh M1")->required();
      app.add_option("mapped", a->to, "Its mapped copy M1' (same connectivity), e.g. m1_as_m2.obj")
          ->required();
      app.add_option("--out,-o", a->out, "Output folder for frame_000.* ... frame_<N-1>.*")
          ->required();
      app.add_option("--frames,-n", a->frames,
                     "Number of frames including both ends, 2..10000 (default 4)")
          ->check(CLI::Range(2, 10000));
      app.add_option("--format", a->format, "obj (default), off, ply")
          ->check(CLI::IsMember({"obj", "off", "ply"}));
      return [a] { return run_morph(*a); };
    }}};

}  // namespace
}  // namespace lsmap::cli
