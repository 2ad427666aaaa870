#pragma once
/// @file pick_session.h
/// The state behind `lsmap pick`: the two meshes, the mapping options and the
/// SurfaceMapper of the last "Bake mapping". Everything the HTTP server answers
/// is computed here, as JSON or bytes, so it can be tested without a socket.
///
/// Landmark pairs travel between the page and the server as the `pairs` array
/// of the DESIGN §5 JSON format (`{"src": {"vertex": i} | {"face": f, "w":
/// [a, b, c]}, "dst": ..., "name": ...}`), 0-based. They are checked by the
/// engine's own parser and validator, so the page never decides what is valid.

#include <array>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lsmap/landmarks/landmark_file.h"
#include "lsmap/landmarks/validate.h"
#include "lsmap/mesh/mesh.h"
#include "lsmap/pipeline/surface_mapper.h"

namespace lsmap::pick {

/// Most landmark pairs one request may hold (a picker is for hand-picked pairs).
constexpr std::size_t kMaxPairs = 10000;

/// How the session maps and where it saves.
struct PickOptions {
  MapOptions map;                                     ///< used by every bake
  ComponentPolicy policy = ComponentPolicy::require;  ///< components without landmarks
  /// The one folder saves write into (`--save-dir`; made absolute by the command).
  std::string save_dir = ".";
  /// The file name "Save" uses when the page gives none: a plain name, the
  /// format's extension is added (`.csv`, `.json`, `_m1.pp` + `_m2.pp`).
  std::string save_stem = "landmarks";
};

/// Checks that `name` is a plain file name: not empty, at most 200 bytes, no
/// '/', '\\', NUL or other control character, not starting with '.'.
/// @throws RequestError  naming `what` and the rule that was broken.
void check_plain_file_name(const std::string& name, const std::string& what);

/// One input mesh and the name it was given on the command line.
struct PickMesh {
  Mesh mesh;
  std::string path;
};

/// An error the page caused (HTTP 400): a bad request body, landmarks the
/// engine rejects. Its message is the engine's.
class RequestError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A save that would replace an existing file without `"overwrite": true` (HTTP 409).
class ConflictError : public RequestError {
 public:
  using RequestError::RequestError;
};

/// Session state of the picker. Thread-safe: bake() holds a mutex, the other
/// members only read immutable data.
class PickSession {
 public:
  PickSession(PickMesh m1, PickMesh m2, PickOptions options);
  ~PickSession();

  /// The landmark pairs the page shows first (from --landmarks), in the wire
  /// format (see load_landmark_files()). Call before serving.
  void set_initial_pairs(nlohmann::json pairs);

  /// Mesh sizes and paths, the options, whether three.js is bundled, and the
  /// initial pairs: `{"m1": {"path", "vertices", "faces"}, "m2": ..., "bundled",
  /// "options": {...}, "pairs": [...]}`.
  nlohmann::json info(bool three_bundled) const;

  /// The engine's indexed buffers of M1 (`which` = 1) or M2 (2), little-endian:
  /// "LSMB", uint32 version 1, uint32 vertex count n, uint32 face count f, then
  /// 3n float32 positions and 3f uint32 corner indices (face order kept, so a
  /// face id of the page is the engine's). Throws RequestError for another `which`.
  std::string mesh_buffer(int which) const;

  /// Parses uploaded landmark text with the engine's parsers and resolves it on
  /// the meshes: `{"format": "csv"|"json", "text": "...", "name": "file.csv"}`
  /// or `{"format": "pp", "m1": "...", "m2": "..."}`. Returns `{"pairs": [...],
  /// "notes": [...]}`; positions (.pp) come back snapped, as points on faces.
  nlohmann::json parse_landmarks(const nlohmann::json& request) const;

  /// The landmark files of `--landmarks` (one CSV/JSON file or two .pp files),
  /// read, resolved and validated like `lsmap map` does, as wire-format pairs.
  nlohmann::json load_landmark_files(const std::vector<std::string>& paths) const;

  /// The files a save would write, without writing them: `{"format":
  /// "csv"|"json"|"pp", "pairs": [...], "name": optional}` → `{"files":
  /// [{"path", "name", "text"}]}`. `name` (also accepted as `path`) must be a
  /// plain file name (check_plain_file_name()); the files lie in the save
  /// folder. CSV needs vertex pairs only. At most kMaxPairs pairs.
  nlohmann::json export_landmarks(const nlohmann::json& request) const;

  /// export_landmarks(), then writes each file atomically (lsmap::io) into the
  /// save folder. An existing file is replaced only with `"overwrite": true`;
  /// otherwise ConflictError says so, and nothing is written.
  /// Returns `{"written": [paths], "pairs": n}`.
  nlohmann::json save_landmarks(const nlohmann::json& request) const;

  /// One press of "Bake mapping": `{"pairs": [...]}`. Validates the landmarks;
  /// if they differ from the last bake's, builds a new SurfaceMapper, then runs
  /// one iteration. Returns the iteration count, constraint counts, M1' and M2'
  /// (float32 positions, base64) with their per-vertex approximation error
  /// (distance to the other surface / its bbox diagonal, float32, base64) and
  /// summaries. Throws RequestError for landmarks the engine rejects.
  nlohmann::json bake(const nlohmann::json& request);

 private:
  Landmarks resolve_pairs(const nlohmann::json& pairs, LandmarkReport* report) const;
  nlohmann::json mapped_json(const Points& mapped, const Mesh& source, const Mesh& target) const;

  PickMesh m1_, m2_;
  PickOptions options_;
  nlohmann::json initial_pairs_ = nlohmann::json::array();
  std::mutex bake_mutex_;
  std::unique_ptr<SurfaceMapper> mapper_;
  std::string mapper_key_;
};

/// Resolved landmarks as wire-format pairs (the `pairs` of DESIGN §5 JSON).
nlohmann::json pairs_to_json(const Landmarks& landmarks);

/// Standard base64 (RFC 4648, with padding) of `size` bytes.
std::string base64(const void* data, std::size_t size);

}  // namespace lsmap::pick
