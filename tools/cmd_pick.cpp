// lsmap pick M1 M2: a landmark picker in the browser (thesis §6.1's GUI
// workflow), served on 127.0.0.1 until SIGINT/SIGTERM or POST /api/quit.
// See docs/picker.md.
#include <pthread.h>

#include <csignal>
#include <ctime>
#include <iostream>
#include <memory>
#include <thread>

#include "cli_common.h"
#include "cli_inputs.h"
#include "lsmap/core/error.h"
#include "lsmap/core/threads.h"
#include "lsmap/io/mesh_io.h"
#include "mapping_args.h"
#include "pick/pick_assets.h"
#include "pick/pick_server.h"
#include "pick/pick_session.h"

namespace lsmap::cli {
namespace {

struct PickArgs {
  std::string m1, m2, host = "127.0.0.1", url_file, save = "landmarks";
  std::vector<std::string> landmarks;
  MappingArgs mapping;  // for Bake
  int port = 0, threads = 0;
};

/// Waits for SIGINT/SIGTERM (blocked in every thread, taken here with
/// sigtimedwait) or for the server to stop wanting to run.
void wait_for_end(const sigset_t& signals, const pick::PickServer& server) {
  for (;;) {
    const timespec tick{0, 100 * 1000 * 1000};
    const int sig = sigtimedwait(&signals, nullptr, &tick);
    if (sig == SIGINT || sig == SIGTERM) {
      std::cerr << "lsmap pick: " << (sig == SIGINT ? "SIGINT" : "SIGTERM") << ", stopping\n";
      return;
    }
    if (server.quit_requested()) {
      std::cerr << "lsmap pick: quit requested, stopping\n";
      return;
    }
  }
}

int run_pick(const PickArgs& a) {
  // Block the stop signals before any thread exists, so that all threads
  // inherit the mask and only wait_for_end() takes them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  const ThreadLimit limit(a.threads);
  pick::PickOptions opt;
  opt.map = a.mapping.map_options();
  opt.map.dense_maps = false;  // Bake shows M1', M2'; it writes no dense map
  opt.map.compute_metrics = false;
  opt.policy = parse_component_policy(a.mapping.policy);
  opt.save_stem = a.save;

  pick::PickMesh m1{read_mesh(a.m1), a.m1};
  pick::PickMesh m2{read_mesh(a.m2), a.m2};
  pick::PickSession session(std::move(m1), std::move(m2), opt);
  if (!a.landmarks.empty()) session.set_initial_pairs(session.load_landmark_files(a.landmarks));

  pick::PickServer server(session);
  server.bind(a.host, a.port);
  if (!a.url_file.empty()) write_text(a.url_file, server.url() + "\n");
  if (!pick::three_bundled()) {
    std::cerr << "lsmap pick: warning: three.js was not bundled into this build (run "
                 "scripts/setup.sh, then rebuild); the page only says so\n";
  }
  std::cout << "lsmap pick: serving " << server.url() << std::endl;

  std::thread serving([&server] { server.serve(); });
  wait_for_end(signals, server);
  // stop() only acts once serve() listens: give a just-started thread time to.
  for (int i = 0; i < 200 && !server.running(); ++i) {
    const timespec pause{0, 10 * 1000 * 1000};
    nanosleep(&pause, nullptr);
  }
  server.stop();
  serving.join();
  std::cerr << "lsmap pick: stopped\n";
  return 0;
}

const Register reg{Command{
    "pick", "Pick landmark pairs on M1 and M2 in a browser page served on 127.0.0.1",
    [](CLI::App& app) -> std::function<int()> {
      auto a = std::make_shared<PickArgs>();
      app.add_option("m1", a->m1, "First mesh M1")->required();
      app.add_option("m2", a->m2, "Second mesh M2")->required();
      app.add_option("--landmarks,-l", a->landmarks,
                     "Landmark pairs to start from: a CSV or JSON file, or two MeshLab .pp "
                     "files (M1's then M2's)")
          ->expected(1, 2);
      app.add_option("--port", a->port, "TCP port (default 0: any free port)")
          ->check(CLI::Range(0, 65535));
      app.add_option("--host", a->host, "Address to listen on: 127.0.0.1 only")
          ->check(CLI::IsMember({"127.0.0.1"}));
      app.add_option("--open-url-file", a->url_file,
                     "Also write the page's URL into this file (for scripts)");
      app.add_option("--save", a->save,
                     "Where Save writes when the page gives no path: a file stem (default "
                     "'landmarks': landmarks.csv, landmarks.json, landmarks_m1.pp + _m2.pp)");
      add_mapping_options(app, a->mapping);  // Bake's options, as lsmap map's
      app.add_option("--threads", a->threads, "Threads (default: all cores)");
      return [a] { return run_pick(*a); };
    }}};

}  // namespace
}  // namespace lsmap::cli
