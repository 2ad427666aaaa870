// The GLB container of encode_glb_morph(), read back field by field. (The CLI
// test cli.morph_eval also loads lsmap's .glb with three.js' GLTFLoader.)
#include "lsmap/render/gltf.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "lsmap/core/error.h"

namespace lsmap {
namespace {

std::uint32_t u32(const std::vector<unsigned char>& b, size_t at) {
  return b[at] | (b[at + 1] << 8) | (b[at + 2] << 16) |
         (static_cast<std::uint32_t>(b[at + 3]) << 24);
}

struct Glb {
  nlohmann::json json;
  std::vector<unsigned char> bin;
};

Glb parse(const std::vector<unsigned char>& b) {
  EXPECT_GE(b.size(), 28u);
  EXPECT_EQ(u32(b, 0), 0x46546C67u);  // "glTF"
  EXPECT_EQ(u32(b, 4), 2u);
  EXPECT_EQ(u32(b, 8), b.size());
  const std::uint32_t jlen = u32(b, 12);
  EXPECT_EQ(u32(b, 16), 0x4E4F534Au);  // "JSON"
  EXPECT_EQ(jlen % 4, 0u);
  Glb g;
  g.json = nlohmann::json::parse(b.begin() + 20, b.begin() + 20 + jlen);
  const size_t bat = 20 + jlen;
  const std::uint32_t blen = u32(b, bat);
  EXPECT_EQ(u32(b, bat + 4), 0x004E4942u);  // "BIN\0"
  EXPECT_EQ(blen % 4, 0u);
  EXPECT_EQ(bat + 8 + blen, b.size());
  g.bin.assign(b.begin() + bat + 8, b.end());
  return g;
}

// The floats (or uint32) of accessor `a`.
template <class T>
std::vector<T> read(const Glb& g, int a, int components) {
  const auto& acc = g.json["accessors"][a];
  const auto& view = g.json["bufferViews"][acc["bufferView"].get<int>()];
  const size_t n = acc["count"].get<size_t>() * components;
  EXPECT_EQ(view["byteLength"].get<size_t>(), n * sizeof(T));
  EXPECT_EQ(view["byteOffset"].get<size_t>() % 4, 0u);
  std::vector<T> out(n);
  std::memcpy(out.data(), g.bin.data() + view["byteOffset"].get<size_t>(), n * sizeof(T));
  return out;
}

TEST(Gltf, MorphTargetHoldsTheDeltas) {
  MorphMesh m;
  m.name = "M1";
  m.target_name = "M1'";
  m.base.resize(4, 3);
  m.base << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.target = m.base * 2;
  m.target.col(0).array() += 0.5;
  m.faces.resize(4, 3);
  m.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  MorphMesh second = m;
  second.name = "M2";
  second.target_name = "M2'";
  second.translation = Vec3(3, 0, 0);
  const Glb g = parse(encode_glb_morph({m, second}));
  const auto& j = g.json;
  EXPECT_EQ(j["asset"]["version"], "2.0");
  ASSERT_EQ(j["meshes"].size(), 2u);
  ASSERT_EQ(j["nodes"].size(), 2u);
  EXPECT_EQ(j["nodes"][1]["translation"], nlohmann::json({3.0, 0.0, 0.0}));
  const auto& prim = j["meshes"][0]["primitives"][0];
  EXPECT_EQ(j["meshes"][0]["extras"]["targetNames"][0], "M1'");
  EXPECT_EQ(j["meshes"][0]["weights"], nlohmann::json({0.0}));
  const std::vector<float> pos = read<float>(g, prim["attributes"]["POSITION"].get<int>(), 3);
  const std::vector<float> delta = read<float>(g, prim["targets"][0]["POSITION"].get<int>(), 3);
  const std::vector<std::uint32_t> idx = read<std::uint32_t>(g, prim["indices"].get<int>(), 1);
  ASSERT_EQ(pos.size(), 12u);
  ASSERT_EQ(idx.size(), 12u);
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_FLOAT_EQ(pos[i * 3 + k], static_cast<float>(m.base(i, k)));
      EXPECT_FLOAT_EQ(delta[i * 3 + k], static_cast<float>(m.target(i, k) - m.base(i, k)));
    }
  }
  for (int f = 0; f < 4; ++f) {
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(idx[f * 3 + k], static_cast<std::uint32_t>(m.faces(f, k)));
  }
  // glTF requires min/max on POSITION accessors, targets included.
  const auto& pa = j["accessors"][prim["attributes"]["POSITION"].get<int>()];
  EXPECT_EQ(pa["min"], nlohmann::json({0.0, 0.0, 0.0}));
  EXPECT_EQ(pa["max"], nlohmann::json({1.0, 1.0, 1.0}));
  EXPECT_TRUE(j["accessors"][prim["targets"][0]["POSITION"].get<int>()].contains("max"));
  // One animation drives both meshes' weights 0 -> 1 -> 0.
  ASSERT_EQ(j["animations"].size(), 1u);
  const auto& anim = j["animations"][0];
  ASSERT_EQ(anim["channels"].size(), 2u);
  EXPECT_EQ(anim["channels"][1]["target"]["path"], "weights");
  EXPECT_EQ(read<float>(g, anim["samplers"][0]["output"].get<int>(), 1),
            (std::vector<float>{0, 1, 0}));
  EXPECT_EQ(read<float>(g, anim["samplers"][0]["input"].get<int>(), 1),
            (std::vector<float>{0, 2, 4}));
}

TEST(Gltf, RefusesInconsistentInput) {
  MorphMesh m;
  m.base = Points::Zero(3, 3);
  m.target = Points::Zero(2, 3);
  m.faces.resize(1, 3);
  m.faces << 0, 1, 2;
  EXPECT_THROW(encode_glb_morph({m}), UsageError);
  m.target = Points::Zero(3, 3);
  m.faces << 0, 1, 3;
  EXPECT_THROW(encode_glb_morph({m}), UsageError);
  m.faces << 0, 1, 2;
  m.target(0, 0) = std::nan("");
  EXPECT_THROW(encode_glb_morph({m}), UsageError);
  EXPECT_THROW(encode_glb_morph({}), UsageError);
}

}  // namespace
}  // namespace lsmap
