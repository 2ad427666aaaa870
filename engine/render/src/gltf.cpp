#include "lsmap/render/gltf.h"

#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>

#include "lsmap/core/error.h"

namespace lsmap {

namespace {

// glTF constants (the specification's enum values).
constexpr int kFloat = 5126, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr std::uint32_t kMagic = 0x46546C67;      // "glTF"
constexpr std::uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kBinChunk = 0x004E4942;   // "BIN\0"

// The binary buffer and the JSON arrays that describe its pieces.
struct Builder {
  std::vector<unsigned char> bin;
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();

  void pad4() {
    while (bin.size() % 4 != 0) bin.push_back(0);
  }
  // Appends raw bytes as a buffer view; returns its index.
  int view(const void* data, size_t bytes, int target) {
    pad4();
    nlohmann::json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
    if (target != 0) v["target"] = target;
    const auto* p = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), p, p + bytes);
    views.push_back(v);
    return static_cast<int>(views.size()) - 1;
  }
  int accessor(nlohmann::json a) {
    accessors.push_back(std::move(a));
    return static_cast<int>(accessors.size()) - 1;
  }
  // VEC3 float accessor of the rows of p, with min/max.
  int vec3(const Points& p) {
    std::vector<float> f(static_cast<size_t>(p.rows()) * 3);
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    for (Index i = 0; i < p.rows(); ++i) {
      for (int k = 0; k < 3; ++k) {
        const float x = static_cast<float>(p(i, k));
        f[static_cast<size_t>(i) * 3 + k] = x;
        if (i == 0 || x < lo[k]) lo[k] = x;
        if (i == 0 || x > hi[k]) hi[k] = x;
      }
    }
    const int v = view(f.data(), f.size() * sizeof(float), kArrayBuffer);
    return accessor({{"bufferView", v},
                     {"componentType", kFloat},
                     {"count", p.rows()},
                     {"type", "VEC3"},
                     {"min", {lo[0], lo[1], lo[2]}},
                     {"max", {hi[0], hi[1], hi[2]}}});
  }
  int scalars(const std::vector<float>& x, bool min_max) {
    const int v = view(x.data(), x.size() * sizeof(float), 0);
    nlohmann::json a = {
        {"bufferView", v}, {"componentType", kFloat}, {"count", x.size()}, {"type", "SCALAR"}};
    if (min_max) {
      float lo = x[0], hi = x[0];
      for (const float y : x) {
        lo = std::min(lo, y);
        hi = std::max(hi, y);
      }
      a["min"] = {lo};
      a["max"] = {hi};
    }
    return accessor(a);
  }
  int indices(const Triangles& t) {
    std::vector<std::uint32_t> ix(static_cast<size_t>(t.rows()) * 3);
    for (Index f = 0; f < t.rows(); ++f) {
      for (int k = 0; k < 3; ++k)
        ix[static_cast<size_t>(f) * 3 + k] = static_cast<std::uint32_t>(t(f, k));
    }
    const int v = view(ix.data(), ix.size() * sizeof(std::uint32_t), kElementArrayBuffer);
    return accessor({{"bufferView", v},
                     {"componentType", kUnsignedInt},
                     {"count", ix.size()},
                     {"type", "SCALAR"}});
  }
};

void check(const MorphMesh& m) {
  const std::string what = "encode_glb_morph: mesh '" + m.name + "'";
  if (m.base.rows() != m.target.rows()) {
    throw UsageError(what + " has " + std::to_string(m.base.rows()) + " base and " +
                     std::to_string(m.target.rows()) + " target positions; expected equal counts");
  }
  if (!m.base.allFinite() || !m.target.allFinite() || !m.translation.allFinite()) {
    throw UsageError(what + ": a coordinate is not finite");
  }
  if (m.faces.size() > 0 && (m.faces.minCoeff() < 0 || m.faces.maxCoeff() >= m.base.rows())) {
    throw UsageError(what + ": a face index is out of range; expected 0 to " +
                     std::to_string(m.base.rows() - 1));
  }
}

void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<unsigned char>((v >> (8 * k)) & 0xFF));
}

}  // namespace

std::vector<unsigned char> encode_glb_morph(const std::vector<MorphMesh>& meshes,
                                            const GltfOptions& options) {
  if (meshes.empty()) throw UsageError("encode_glb_morph: no mesh");
  if (!(options.seconds > 0)) throw UsageError("encode_glb_morph: expected seconds > 0");
  for (const MorphMesh& m : meshes) check(m);

  Builder b;
  nlohmann::json nodes = nlohmann::json::array(), json_meshes = nlohmann::json::array(),
                 channels = nlohmann::json::array(), samplers = nlohmann::json::array();
  const float s = static_cast<float>(options.seconds);
  const int times = b.scalars({0.0F, s, 2 * s}, true);  // animation input: min/max required
  const int weights = b.scalars({0.0F, 1.0F, 0.0F}, false);
  for (size_t k = 0; k < meshes.size(); ++k) {
    const MorphMesh& m = meshes[k];
    const int position = b.vec3(m.base);
    const int delta = b.vec3(m.target - m.base);
    const int index = b.indices(m.faces);
    json_meshes.push_back({{"name", m.name},
                           {"primitives",
                            {{{"attributes", {{"POSITION", position}}},
                              {"indices", index},
                              {"mode", 4},
                              {"targets", {{{"POSITION", delta}}}}}}},
                           {"weights", {0.0}},
                           // Blender and three.js read the shape keys' names from here.
                           {"extras", {{"targetNames", {m.target_name}}}}});
    nlohmann::json node = {{"name", m.name}, {"mesh", k}};
    if (!m.translation.isZero()) {
      node["translation"] = {m.translation[0], m.translation[1], m.translation[2]};
    }
    nodes.push_back(node);
    samplers.push_back({{"input", times}, {"output", weights}, {"interpolation", "LINEAR"}});
    channels.push_back({{"sampler", k}, {"target", {{"node", k}, {"path", "weights"}}}});
  }
  b.pad4();
  nlohmann::json scene_nodes = nlohmann::json::array();
  for (size_t k = 0; k < meshes.size(); ++k) scene_nodes.push_back(k);
  const nlohmann::json gltf = {
      {"asset", {{"version", "2.0"}, {"generator", "lsmap morph"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", scene_nodes}}}},
      {"nodes", nodes},
      {"meshes", json_meshes},
      {"animations", {{{"name", "morph"}, {"channels", channels}, {"samplers", samplers}}}},
      {"buffers", {{{"byteLength", b.bin.size()}}}},
      {"bufferViews", b.views},
      {"accessors", b.accessors}};
  std::string text = gltf.dump();
  while (text.size() % 4 != 0) text.push_back(' ');  // the JSON chunk is padded with spaces

  const size_t total = 12 + 8 + text.size() + 8 + b.bin.size();
  if (total > 0xFFFFFFFFull) {
    throw UsageError("encode_glb_morph: the scene needs " + std::to_string(total) +
                     " bytes; a GLB holds at most 4 GiB");
  }
  std::vector<unsigned char> out;
  out.reserve(total);
  put_u32(out, kMagic);
  put_u32(out, 2);
  put_u32(out, static_cast<std::uint32_t>(total));
  put_u32(out, static_cast<std::uint32_t>(text.size()));
  put_u32(out, kJsonChunk);
  out.insert(out.end(), text.begin(), text.end());
  put_u32(out, static_cast<std::uint32_t>(b.bin.size()));
  put_u32(out, kBinChunk);
  out.insert(out.end(), b.bin.begin(), b.bin.end());
  return out;
}

}  // namespace lsmap
