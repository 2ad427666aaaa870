#include "pick_session.h"

#include <sys/stat.h>

#include <cstdint>
#include <cstring>
#include <sstream>

#include "lsmap/core/error.h"
#include "lsmap/core/timer.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/landmarks/landmark_files.h"
#include "lsmap/metrics/approximation.h"

namespace lsmap::pick {
namespace {

constexpr const char* kPageSource = "page landmarks";

void append_u32(std::string& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
}

void append_f32(std::string& out, float f) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);
  append_u32(out, bits);
}

/// Float32 little-endian bytes of a column-interleaved n x 3 matrix or a vector.
template <class Matrix>
std::string f32_bytes(const Matrix& m) {
  std::string out;
  out.reserve(static_cast<std::size_t>(m.size()) * 4);
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) append_f32(out, static_cast<float>(m(i, c)));
  }
  return out;
}

const nlohmann::json& member(const nlohmann::json& request, const char* key) {
  if (!request.is_object() || !request.contains(key)) {
    throw RequestError(std::string("request: missing \"") + key + "\"");
  }
  return request.at(key);
}

std::string string_member(const nlohmann::json& request, const char* key) {
  const nlohmann::json& v = member(request, key);
  if (!v.is_string()) throw RequestError(std::string("request: \"") + key + "\" must be a string");
  return v.get<std::string>();
}

/// The page's file name for a save (key "name", or "path" as before).
std::string optional_name(const nlohmann::json& request) {
  for (const char* key : {"name", "path"}) {
    if (!request.contains(key) || request.at(key).is_null()) continue;
    if (!request.at(key).is_string()) {
      throw RequestError(std::string("request: \"") + key + "\" must be a string");
    }
    const std::string name = request.at(key).get<std::string>();
    if (!name.empty()) return name;
  }
  return {};
}

void check_pair_count(std::size_t n) {
  if (n > kMaxPairs) {
    throw RequestError("request: " + std::to_string(n) + " landmark pairs; at most " +
                       std::to_string(kMaxPairs) + " are accepted");
  }
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// The file a format is saved to: `path` (or the default stem) with the
/// format's extension added when it is missing.
std::string with_extension(const std::string& path, const std::string& ext) {
  return ends_with(path, ext) ? path : path + ext;
}

std::string side_label(const MeshPoint& p) {
  return p.is_vertex() ? "vertex " + std::to_string(p.vertices[0])
                       : "a point on face " + std::to_string(p.face);
}

}  // namespace

void check_plain_file_name(const std::string& name, const std::string& what) {
  const auto bad = [&](const std::string& why) {
    throw RequestError(what + ": expected a plain file name in the save folder, " + why);
  };
  if (name.empty()) bad("not an empty one");
  if (name.size() > 200) bad("of at most 200 bytes");
  if (name[0] == '.') bad("not one starting with '.'");
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '/' || c == '\\') bad("without '/' or '\\' (saves go into --save-dir only)");
    if (u < 0x20 || u == 0x7f) bad("without NUL or other control characters");
  }
}

std::string base64(const void* data, std::size_t size) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t b0 = bytes[i];
    const std::uint32_t b1 = i + 1 < size ? bytes[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < size ? bytes[i + 2] : 0;
    const std::uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out.push_back(alphabet[(v >> 18) & 63]);
    out.push_back(alphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < size ? alphabet[(v >> 6) & 63] : '=');
    out.push_back(i + 2 < size ? alphabet[v & 63] : '=');
  }
  return out;
}

nlohmann::json pairs_to_json(const Landmarks& landmarks) {
  std::ostringstream os;
  write_landmarks_json(os, to_raw(landmarks));
  return nlohmann::json::parse(os.str()).at("pairs");
}

PickSession::PickSession(PickMesh m1, PickMesh m2, PickOptions options)
    : m1_(std::move(m1)), m2_(std::move(m2)), options_(std::move(options)) {}

void PickSession::set_initial_pairs(nlohmann::json pairs) { initial_pairs_ = std::move(pairs); }

PickSession::~PickSession() = default;

nlohmann::json PickSession::info(bool three_bundled) const {
  auto mesh_info = [](const PickMesh& m) {
    return nlohmann::json{{"path", m.path},
                          {"vertices", m.mesh.num_vertices()},
                          {"faces", m.mesh.num_faces()},
                          {"bbox_diagonal", m.mesh.bbox_diagonal()}};
  };
  const MapOptions& o = options_.map;
  return {{"m1", mesh_info(m1_)},
          {"m2", mesh_info(m2_)},
          {"bundled", three_bundled},
          {"options",
           {{"mode", to_string(o.mode)},
            {"laplacian", to_string(o.laplacian)},
            {"distance", to_string(o.distance)},
            {"component_policy", options_.policy == ComponentPolicy::pin ? "pin" : "require"},
            {"save_stem", options_.save_stem},
            {"save_dir", options_.save_dir}}},
          {"pairs", initial_pairs_}};
}

std::string PickSession::mesh_buffer(int which) const {
  if (which != 1 && which != 2) throw RequestError("mesh: expected 1 or 2");
  const Mesh& m = which == 1 ? m1_.mesh : m2_.mesh;
  std::string out = "LSMB";
  append_u32(out, 1);
  append_u32(out, static_cast<std::uint32_t>(m.num_vertices()));
  append_u32(out, static_cast<std::uint32_t>(m.num_faces()));
  out += f32_bytes(m.vertices());
  for (Index f = 0; f < m.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) append_u32(out, static_cast<std::uint32_t>(m.faces()(f, c)));
  }
  return out;
}

Landmarks PickSession::resolve_pairs(const nlohmann::json& pairs, LandmarkReport* report) const {
  if (!pairs.is_array()) throw RequestError("request: \"pairs\" must be an array");
  check_pair_count(pairs.size());
  const nlohmann::json doc = {
      {"format", "landmark-pairs"}, {"version", 1}, {"index_base", 0}, {"pairs", pairs}};
  std::istringstream in(doc.dump());
  const RawLandmarks raw = read_landmarks_json(in, kPageSource);
  ResolveReport rr;
  Landmarks resolved = resolve_landmarks(raw, m1_.mesh, m2_.mesh, kPageSource, {}, &rr);
  if (report) {
    *report =
        validate_landmarks(resolved, m1_.mesh, m2_.mesh, kPageSource, options_.policy, rr.elements);
    report->notes.insert(report->notes.begin(), rr.notes.begin(), rr.notes.end());
  }
  return resolved;
}

nlohmann::json PickSession::parse_landmarks(const nlohmann::json& request) const {
  const std::string format = string_member(request, "format");
  RawLandmarks raw;
  std::string source = request.contains("name") && request.at("name").is_string()
                           ? request.at("name").get<std::string>()
                           : "uploaded " + format;
  if (format == "pp") {
    std::istringstream a(string_member(request, "m1")), b(string_member(request, "m2"));
    raw = pair_picked_points(read_picked_points(a, source + " (M1)"),
                             read_picked_points(b, source + " (M2)"));
  } else if (format == "csv" || format == "json") {
    std::istringstream in(string_member(request, "text"));
    raw = format == "json" ? read_landmarks_json(in, source) : read_landmarks_csv(in, source);
  } else {
    throw RequestError("request: \"format\" must be csv, json or pp, not \"" + format + "\"");
  }
  check_pair_count(raw.size());
  ResolveReport rr;
  const Landmarks resolved = resolve_landmarks(raw, m1_.mesh, m2_.mesh, source, {}, &rr);
  return {{"pairs", pairs_to_json(resolved)}, {"notes", rr.notes}};
}

nlohmann::json PickSession::load_landmark_files(const std::vector<std::string>& paths) const {
  std::string source;
  const RawLandmarks raw = read_landmark_files(paths, 0, &source);
  const Landmarks resolved = resolve_landmarks(raw, m1_.mesh, m2_.mesh, source);
  return pairs_to_json(resolved);
}

nlohmann::json PickSession::export_landmarks(const nlohmann::json& request) const {
  const std::string format = string_member(request, "format");
  const Landmarks lm = resolve_pairs(member(request, "pairs"), nullptr);
  if (lm.empty()) throw RequestError("save: there are no landmark pairs to save");
  std::string path = optional_name(request);
  if (path.empty()) path = options_.save_stem;
  check_plain_file_name(path, "save");
  nlohmann::json files = nlohmann::json::array();
  auto add = [&files, this](const std::string& file, const std::string& text) {
    files.push_back({{"path", options_.save_dir + "/" + file}, {"name", file}, {"text", text}});
  };
  std::ostringstream os;
  if (format == "csv") {
    for (std::size_t i = 0; i < lm.size(); ++i) {
      for (const MeshPoint* p : {&lm[i].src, &lm[i].dst}) {
        if (!p->is_vertex()) {
          throw RequestError("save as CSV: pair " + std::to_string(i + 1) + " has " +
                             side_label(*p) + " on " + (p == &lm[i].src ? "M1" : "M2") +
                             "; CSV holds vertex pairs only: save as JSON or .pp, or pick "
                             "with \"snap to vertex\"");
        }
      }
    }
    write_landmarks_csv(os, to_raw(lm));
    add(with_extension(path, ".csv"), os.str());
  } else if (format == "json") {
    write_landmarks_json(os, to_raw(lm));
    add(with_extension(path, ".json"), os.str());
  } else if (format == "pp") {
    const std::string stem = ends_with(path, ".pp") ? path.substr(0, path.size() - 3) : path;
    for (const auto side : {LandmarkSide::src, LandmarkSide::dst}) {
      const PickMesh& m = side == LandmarkSide::src ? m1_ : m2_;
      const std::string file = stem + (side == LandmarkSide::src ? "_m1.pp" : "_m2.pp");
      PickedPoints pp = to_picked_points(lm, m.mesh, side, file);
      pp.mesh_file = m.path;
      std::ostringstream ps;
      write_picked_points(ps, pp);
      add(file, ps.str());
    }
  } else {
    throw RequestError("save: \"format\" must be csv, json or pp, not \"" + format + "\"");
  }
  return {{"files", files}, {"pairs", lm.size()}};
}

nlohmann::json PickSession::save_landmarks(const nlohmann::json& request) const {
  const nlohmann::json exported = export_landmarks(request);
  const bool overwrite = request.contains("overwrite") && request.at("overwrite").is_boolean() &&
                         request.at("overwrite").get<bool>();
  // Every file of the set is checked before the first is written (.pp saves two).
  if (!overwrite) {
    for (const nlohmann::json& f : exported.at("files")) {
      struct stat st {};
      if (::lstat(f.at("path").get<std::string>().c_str(), &st) == 0) {
        throw ConflictError("save: " + f.at("name").get<std::string>() + " already exists in " +
                            options_.save_dir +
                            "; choose another file name, or tick \"overwrite\" to replace it");
      }
    }
  }
  nlohmann::json written = nlohmann::json::array();
  for (const nlohmann::json& f : exported.at("files")) {
    const std::string path = f.at("path").get<std::string>();
    const std::string text = f.at("text").get<std::string>();
    write_file_atomically(
        path, [&text](std::ostream& os) { os << text; },
        overwrite ? IfExists::replace : IfExists::fail);
    written.push_back(path);
  }
  return {{"written", written}, {"pairs", exported.at("pairs")}};
}

nlohmann::json PickSession::mapped_json(const Points& mapped, const Mesh& source,
                                        const Mesh& target) const {
  const ApproximationError e = approximation_error(source.with_vertices(mapped), target, true);
  const std::string pos = f32_bytes(mapped);
  const std::string err = f32_bytes(e.per_vertex);
  return {{"vertices", mapped.rows()},
          {"positions", base64(pos.data(), pos.size())},
          {"error", base64(err.data(), err.size())},
          {"error_mean", e.mean},
          {"error_rms", e.rms},
          {"error_max", e.max},
          {"evaluated", e.evaluated}};
}

nlohmann::json PickSession::bake(const nlohmann::json& request) {
  const std::lock_guard<std::mutex> lock(bake_mutex_);
  Timer timer;
  LandmarkReport report;
  resolve_pairs(member(request, "pairs"), &report);
  const std::array<std::vector<Index>, 2> pins = pinned_vertices(report);
  const std::string key = pairs_to_json(report.landmarks).dump();
  const bool rebuild = !mapper_ || key != mapper_key_;
  if (rebuild) {
    mapper_.reset();
    mapper_key_.clear();
    mapper_ =
        std::make_unique<SurfaceMapper>(m1_.mesh, m2_.mesh, report.landmarks, options_.map, pins);
    mapper_key_ = key;
  }
  try {
    mapper_->iterate();
    // The registration stage (fast mode's default, --register): the next Bake's
    // iterate() re-solves the least-squares maps and this registers them again.
    if (options_.map.resolved().register_mode == RegisterMode::arap) mapper_->register_sides();
  } catch (...) {
    mapper_.reset();  // a failed iteration may leave the systems half updated
    mapper_key_.clear();
    throw;
  }
  const MapResult r = mapper_->result(false);
  nlohmann::json added = nlohmann::json::array();
  for (std::size_t i = report.landmarks.size(); i < r.correspondences.size(); ++i) {
    added.push_back(
        {r.correspondences[i].src.nearest_vertex(), r.correspondences[i].dst.nearest_vertex()});
  }
  return {{"iterations", mapper_->iterations()},
          {"rebuilt", rebuild},
          {"landmarks", report.landmarks.size()},
          {"constraints",
           {{"initial", r.initial_constraints},
            {"total", r.correspondences.size()},
            {"per_iteration", r.constraints_per_iteration}}},
          {"added_pairs", added},
          {"notes", report.notes},
          {"m1_as_m2", mapped_json(mapper_->m1_as_m2(), m1_.mesh, m2_.mesh)},
          {"m2_as_m1", mapped_json(mapper_->m2_as_m1(), m2_.mesh, m1_.mesh)},
          {"seconds", timer.seconds()}};
}

}  // namespace lsmap::pick
