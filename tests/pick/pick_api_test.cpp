// The HTTP API of `lsmap pick` without a browser: a real PickServer on a free
// 127.0.0.1 port, driven with httplib's client (docs/picker.md).
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "lsmap/io/mesh_io.h"
#include "lsmap/landmarks/landmark_file.h"
#include "pick_assets.h"
#include "pick_server.h"
#include "pick_session.h"
#include "test_data.h"

// Last: <httplib.h> pulls in <resolv.h>, whose `_res` macro breaks Eigen headers after it.
#include <httplib.h>

namespace lsmap::pick {
namespace {

using nlohmann::json;

std::vector<float> decode_f32(const std::string& b64) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
  };
  std::string bytes;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : b64) {
    const int v = value(c);
    if (v < 0) break;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<char>((acc >> bits) & 0xffu));
    }
  }
  std::vector<float> out(bytes.size() / 4);
  std::memcpy(out.data(), bytes.data(), out.size() * 4);
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json e2_pairs() {
  std::ifstream in(test::source_file("data/e2/landmarks.csv"));
  const RawLandmarks raw = read_landmarks_csv(in, "data/e2/landmarks.csv");
  json pairs = json::array();
  for (const RawLandmark& r : raw) {
    pairs.push_back({{"src", {{"vertex", r.src.vertex}}}, {"dst", {{"vertex", r.dst.vertex}}}});
  }
  return pairs;
}

/// A loopback TCP connection to `port`.
int connect_loopback(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd >= 0 && ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// Sends `request` as is and returns what comes back until the server closes
/// the connection (at most 10 s).
std::string raw_exchange(int port, const std::string& request) {
  const int fd = connect_loopback(port);
  if (fd < 0) return {};
  timeval tv{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  std::string out;
  char buffer[4096];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;) {
    out.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

class PickApi : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string p1 = test::source_file("data/e2/m1.off");
    const std::string p2 = test::source_file("data/e2/m2.off");
    PickOptions opt;
    dir_ = test::temp_dir();
    opt.save_dir = dir_;
    opt.save_stem = "default";
    session_ = std::make_unique<PickSession>(PickMesh{read_mesh(p1), p1},
                                             PickMesh{read_mesh(p2), p2}, opt);
    server_ = std::make_unique<PickServer>(*session_);
    port_ = server_->bind("127.0.0.1", 0);
    thread_ = std::thread([this] { server_->serve(); });
    for (int i = 0; i < 500 && !server_->running(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_TRUE(server_->running());
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(60, 0);
    client_->set_default_headers({{"X-Lsmap-Token", server_->token()}});
  }
  void TearDown() override {
    server_->stop();
    if (thread_.joinable()) thread_.join();
  }

  /// POSTs JSON; returns (status, parsed body).
  std::pair<int, json> post(const std::string& path, const json& body) {
    auto res = client_->Post(path.c_str(), body.dump(), "application/json");
    if (!res) return {0, json()};
    return {res->status, json::parse(res->body)};
  }

  std::string dir_;  ///< --save-dir
  std::unique_ptr<PickSession> session_;
  std::unique_ptr<PickServer> server_;
  std::unique_ptr<httplib::Client> client_;
  std::thread thread_;
  int port_ = 0;
};

TEST(PickBase64, Rfc4648Vectors) {
  EXPECT_EQ(base64("", 0), "");
  EXPECT_EQ(base64("f", 1), "Zg==");
  EXPECT_EQ(base64("fo", 2), "Zm8=");
  EXPECT_EQ(base64("foobar", 6), "Zm9vYmFy");
}

TEST_F(PickApi, InfoNamesBothMeshes) {
  auto res = client_->Get("/api/info");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  const json info = json::parse(res->body);
  EXPECT_EQ(info["m1"]["vertices"], 1000);
  EXPECT_EQ(info["m2"]["faces"], 2000);
  EXPECT_EQ(info["bundled"], three_bundled());
  EXPECT_TRUE(info["pairs"].is_array());
  EXPECT_EQ(info["options"]["mode"], "fast");
}

TEST_F(PickApi, MeshBufferIsTheEnginesIndexedMesh) {
  const Mesh m1 = read_mesh(test::source_file("data/e2/m1.off"));
  auto res = client_->Get("/api/mesh/1");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  const std::string& b = res->body;
  ASSERT_EQ(b.size(), 16u + 12u * 1000u + 12u * 2000u);
  EXPECT_EQ(b.substr(0, 4), "LSMB");
  std::uint32_t header[3];
  std::memcpy(header, b.data() + 4, sizeof header);
  EXPECT_EQ(header[0], 1u);
  EXPECT_EQ(header[1], 1000u);
  EXPECT_EQ(header[2], 2000u);
  std::vector<float> pos(3000);
  std::memcpy(pos.data(), b.data() + 16, pos.size() * 4);
  std::vector<std::uint32_t> idx(6000);
  std::memcpy(idx.data(), b.data() + 16 + 12000, idx.size() * 4);
  for (Index v : {0, 1, 517, 999}) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_FLOAT_EQ(pos[3 * v + c], static_cast<float>(m1.vertices()(v, c)));
    }
  }
  for (Index f : {0, 1, 1234, 1999}) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(idx[3 * f + c], m1.faces()(f, c));
  }
  auto missing = client_->Get("/api/mesh/3");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST_F(PickApi, ServesTheEmbeddedPage) {
  auto res = client_->Get("/");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_NE(res->get_header_value("Content-Type").find("text/html"), std::string::npos);
  EXPECT_NE(res->body.find("lsmap pick"), std::string::npos);
  if (three_bundled()) {
    for (const char* url : {"/app.js", "/three.module.js", "/three.core.js", "/OrbitControls.js"}) {
      auto js = client_->Get(url);
      ASSERT_TRUE(js) << url;
      EXPECT_EQ(js->status, 200) << url;
      EXPECT_NE(js->get_header_value("Content-Type").find("javascript"), std::string::npos);
      EXPECT_GT(js->body.size(), 1000u) << url;
    }
  } else {
    EXPECT_NE(res->body.find("three.js was not bundled"), std::string::npos);
  }
  auto none = client_->Get("/nothing.js");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 404);
}

TEST_F(PickApi, RefusesForeignHostsOriginsAndFormPosts) {
  auto rebound = client_->Get("/api/info", httplib::Headers{{"Host", "attacker.example"}});
  ASSERT_TRUE(rebound);
  EXPECT_EQ(rebound->status, 403);
  auto form = client_->Post("/api/quit", "x=1", "text/plain");
  ASSERT_TRUE(form);
  EXPECT_EQ(form->status, 403);
  auto cross = client_->Post("/api/quit", httplib::Headers{{"Origin", "http://attacker.example"}},
                             "{}", "application/json");
  ASSERT_TRUE(cross);
  EXPECT_EQ(cross->status, 403);
  EXPECT_FALSE(server_->quit_requested());
}

TEST_F(PickApi, SavesJsonCsvAndPickedPoints) {
  const std::string& dir = dir_;
  const json mixed =
      json::array({{{"src", {{"vertex", 240}}}, {"dst", {{"face", 5}, {"w", {0.2, 0.3, 0.5}}}}},
                   {{"src", {{"vertex", 260}}}, {"dst", {{"vertex", 260}}}}});
  auto [status, body] =
      post("/api/landmarks/save", {{"format", "json"}, {"name", "picked.json"}, {"pairs", mixed}});
  ASSERT_EQ(status, 200) << body.dump();
  EXPECT_EQ(body["pairs"], 2);
  std::istringstream saved(read_file(dir + "/picked.json"));
  const RawLandmarks raw = read_landmarks_json(saved, "picked.json");
  ASSERT_EQ(raw.size(), 2u);
  EXPECT_EQ(raw[0].src.kind, RawPoint::Kind::vertex);
  EXPECT_EQ(raw[0].src.vertex, 240);
  EXPECT_EQ(raw[0].dst.kind, RawPoint::Kind::face);
  EXPECT_EQ(raw[0].dst.face, 5);
  EXPECT_DOUBLE_EQ(raw[0].dst.weights[2], 0.5);

  auto [csv_status, csv_body] =
      post("/api/landmarks/save", {{"format", "csv"}, {"name", "x"}, {"pairs", mixed}});
  EXPECT_EQ(csv_status, 400);
  EXPECT_NE(csv_body["error"].get<std::string>().find("CSV holds vertex pairs only"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.csv"));

  const json vertices = json::array({mixed[1]});
  auto [ok_status, ok_body] =
      post("/api/landmarks/save", {{"format", "csv"}, {"path", "v"}, {"pairs", vertices}});
  ASSERT_EQ(ok_status, 200) << ok_body.dump();
  std::istringstream csv(read_file(dir + "/v.csv"));
  const RawLandmarks raw_csv = read_landmarks_csv(csv, "v.csv");
  ASSERT_EQ(raw_csv.size(), 1u);
  EXPECT_EQ(raw_csv[0].src.vertex, 260);

  auto [pp_status, pp_body] =
      post("/api/landmarks/save", {{"format", "pp"}, {"name", "pts.pp"}, {"pairs", mixed}});
  ASSERT_EQ(pp_status, 200) << pp_body.dump();
  EXPECT_EQ(pp_body["written"], json::array({dir + "/pts_m1.pp", dir + "/pts_m2.pp"}));
  std::istringstream a(read_file(dir + "/pts_m1.pp")), b(read_file(dir + "/pts_m2.pp"));
  EXPECT_EQ(
      pair_picked_points(read_picked_points(a, "m1.pp"), read_picked_points(b, "m2.pp")).size(),
      2u);

  // Without a name, the --save name is used, in --save-dir.
  auto [def_status, def_body] = post("/api/landmarks/save", {{"format", "json"}, {"pairs", mixed}});
  ASSERT_EQ(def_status, 200) << def_body.dump();
  EXPECT_EQ(def_body["written"][0], dir + "/default.json");
}

TEST_F(PickApi, ParsesUploadedTextWithTheEnginesParsers) {
  auto [status, body] =
      post("/api/landmarks/parse", {{"format", "csv"}, {"text", "0,0\n10, 10\n"}});
  ASSERT_EQ(status, 200) << body.dump();
  ASSERT_EQ(body["pairs"].size(), 2u);
  EXPECT_EQ(body["pairs"][1]["dst"]["vertex"], 10);

  auto [bad_status, bad_body] = post(
      "/api/landmarks/parse", {{"format", "csv"}, {"text", "0,0\n1,5000\n"}, {"name", "up.csv"}});
  EXPECT_EQ(bad_status, 400);
  const std::string msg = bad_body["error"];
  EXPECT_NE(msg.find("up.csv"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;

  // .pp files exported by the picker come back as the same points, snapped.
  const json pairs = json::array({{{"src", {{"vertex", 240}}}, {"dst", {{"vertex", 260}}}},
                                  {{"src", {{"vertex", 7}}}, {"dst", {{"vertex", 8}}}}});
  auto [ex_status, ex_body] = post("/api/landmarks/export", {{"format", "pp"}, {"pairs", pairs}});
  ASSERT_EQ(ex_status, 200) << ex_body.dump();
  ASSERT_EQ(ex_body["files"].size(), 2u);
  auto [pp_status, pp_body] = post(
      "/api/landmarks/parse",
      {{"format", "pp"}, {"m1", ex_body["files"][0]["text"]}, {"m2", ex_body["files"][1]["text"]}});
  ASSERT_EQ(pp_status, 200) << pp_body.dump();
  ASSERT_EQ(pp_body["pairs"].size(), 2u);
  const json& snapped = pp_body["pairs"][0]["dst"];
  ASSERT_TRUE(snapped.contains("face")) << snapped.dump();
  const Mesh m2 = read_mesh(test::source_file("data/e2/m2.off"));
  const Vec3 w(snapped["w"][0], snapped["w"][1], snapped["w"][2]);
  Vec3 at = Vec3::Zero();
  for (int c = 0; c < 3; ++c) at += w[c] * m2.vertex(m2.faces()(snapped["face"].get<Index>(), c));
  EXPECT_LT((at - m2.vertex(260)).norm(), 1e-9);

  auto [fmt_status, fmt_body] = post("/api/landmarks/parse", {{"format", "xml"}, {"text", ""}});
  EXPECT_EQ(fmt_status, 400);
}

TEST_F(PickApi, BakeIteratesAndRebuildsOnNewLandmarks) {
  const json pairs = e2_pairs();
  auto [s1, r1] = post("/api/bake", {{"pairs", pairs}});
  ASSERT_EQ(s1, 200) << r1.dump();
  EXPECT_EQ(r1["iterations"], 1);
  EXPECT_EQ(r1["rebuilt"], true);
  EXPECT_EQ(r1["landmarks"], 16);
  EXPECT_GE(r1["constraints"]["total"].get<int>(), 16);
  for (const char* side : {"m1_as_m2", "m2_as_m1"}) {
    const json& m = r1[side];
    EXPECT_EQ(m["vertices"], 1000);
    EXPECT_EQ(decode_f32(m["positions"]).size(), 3000u) << side;
    const std::vector<float> err = decode_f32(m["error"]);
    ASSERT_EQ(err.size(), 1000u) << side;
    const double mean = m["error_mean"];
    EXPECT_TRUE(mean >= 0 && mean < 0.05) << side << " " << mean;
    EXPECT_LE(*std::max_element(err.begin(), err.end()), m["error_max"].get<double>() * 1.0001);
  }
  auto [s2, r2] = post("/api/bake", {{"pairs", pairs}});
  ASSERT_EQ(s2, 200) << r2.dump();
  EXPECT_EQ(r2["iterations"], 2);
  EXPECT_EQ(r2["rebuilt"], false);

  json fewer = pairs;
  fewer.erase(fewer.size() - 1);
  auto [s3, r3] = post("/api/bake", {{"pairs", fewer}});
  ASSERT_EQ(s3, 200) << r3.dump();
  EXPECT_EQ(r3["iterations"], 1);
  EXPECT_EQ(r3["rebuilt"], true);
  EXPECT_EQ(r3["landmarks"], 15);
}

TEST_F(PickApi, InputErrorsAre400WithTheEnginesMessage) {
  auto [s0, r0] = post("/api/bake", {{"pairs", json::array()}});
  EXPECT_EQ(s0, 400);
  EXPECT_NE(r0["error"].get<std::string>().find("landmark"), std::string::npos) << r0.dump();

  const json out_of_range = json::array({{{"src", {{"vertex", 5000}}}, {"dst", {{"vertex", 0}}}}});
  auto [s1, r1] = post("/api/bake", {{"pairs", out_of_range}});
  EXPECT_EQ(s1, 400);
  EXPECT_NE(r1["error"].get<std::string>().find("5000"), std::string::npos) << r1.dump();

  const json bad_weights =
      json::array({{{"src", {{"face", 0}, {"w", {0.9, 0.9, 0.9}}}}, {"dst", {{"vertex", 0}}}}});
  auto [s2, r2] = post("/api/bake", {{"pairs", bad_weights}});
  EXPECT_EQ(s2, 400);
  EXPECT_NE(r2["error"].get<std::string>().find("sum to 1"), std::string::npos) << r2.dump();

  auto raw = client_->Post("/api/bake", "{not json", "application/json");
  ASSERT_TRUE(raw);
  EXPECT_EQ(raw->status, 400);
  auto [s3, r3] = post("/api/bake", {{"landmarks", 1}});
  EXPECT_EQ(s3, 400);
  EXPECT_NE(r3["error"].get<std::string>().find("pairs"), std::string::npos);

  // The server is still there, and a good bake still works.
  auto [s4, r4] = post("/api/bake", {{"pairs", e2_pairs()}});
  EXPECT_EQ(s4, 200) << r4.dump();
}

TEST_F(PickApi, QuitIsAnsweredAndRecorded) {
  bool called = false;
  server_->on_quit([&called] { called = true; });
  auto [status, body] = post("/api/quit", json::object());
  EXPECT_EQ(status, 200);
  EXPECT_EQ(body["quit"], true);
  EXPECT_TRUE(server_->quit_requested());
  EXPECT_TRUE(called);
}

// Issue 15, class 2: every API call needs the session token of the printed URL.
TEST_F(PickApi, ApiCallsNeedTheSessionToken) {
  const std::string url = server_->url();
  ASSERT_NE(url.find("/?token=" + server_->token()), std::string::npos) << url;
  EXPECT_EQ(server_->token().size(), 32u);
  httplib::Client bare("127.0.0.1", port_);
  for (const char* path : {"/api/info", "/api/mesh/1"}) {
    auto res = bare.Get(path);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 403) << path;
    EXPECT_NE(res->body.find("session token"), std::string::npos) << res->body;
  }
  auto wrong = bare.Get("/api/info", httplib::Headers{{"X-Lsmap-Token", std::string(32, '0')}});
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 403);
  auto save =
      bare.Post("/api/landmarks/save", R"({"format": "json", "pairs": []})", "application/json");
  ASSERT_TRUE(save);
  EXPECT_EQ(save->status, 403);
  auto quit = bare.Post("/api/quit", "{}", "application/json");
  ASSERT_TRUE(quit);
  EXPECT_EQ(quit->status, 403);
  EXPECT_FALSE(server_->quit_requested());
  // In the query, as the printed URL has it; and the page itself needs none.
  auto query = bare.Get(("/api/info?token=" + server_->token()).c_str());
  ASSERT_TRUE(query);
  EXPECT_EQ(query->status, 200);
  auto page = bare.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
}

// Issue 15, class 2: saves stay in --save-dir, under plain names, and never
// replace a file unless asked to.
TEST_F(PickApi, SavesOnlyPlainNamesIntoTheSaveDirAndNeverOverwriteSilently) {
  const json pairs = json::array({{{"src", {{"vertex", 1}}}, {"dst", {{"vertex", 2}}}}});
  const std::string outside = dir_ + "-outside";
  std::filesystem::remove_all(outside);
  std::filesystem::create_directories(outside);
  for (const std::string& name :
       {outside + "/abs.json", std::string("../escaped.json"), std::string("sub/x.json"),
        std::string("..\\x.json"), std::string("nul\0.json", 9), std::string("bell\a.json"),
        std::string("line\nbreak.json"), std::string(".hidden.json"), std::string(".."),
        std::string(300, 'a')}) {
    for (const char* format : {"json", "csv", "pp"}) {
      auto [status, body] =
          post("/api/landmarks/save", {{"format", format}, {"name", name}, {"pairs", pairs}});
      EXPECT_EQ(status, 400) << name << ": " << body.dump();
      EXPECT_NE(body["error"].get<std::string>().find("expected a plain file name"),
                std::string::npos)
          << body.dump();
    }
  }
  EXPECT_TRUE(std::filesystem::is_empty(outside));
  EXPECT_TRUE(std::filesystem::is_empty(dir_));
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/../escaped.json"));

  auto [s1, b1] =
      post("/api/landmarks/save", {{"format", "json"}, {"name", "k"}, {"pairs", pairs}});
  ASSERT_EQ(s1, 200) << b1.dump();
  const std::string first = read_file(dir_ + "/k.json");
  const json other = json::array({{{"src", {{"vertex", 3}}}, {"dst", {{"vertex", 4}}}}});
  auto [s2, b2] =
      post("/api/landmarks/save", {{"format", "json"}, {"name", "k"}, {"pairs", other}});
  EXPECT_EQ(s2, 409) << b2.dump();
  EXPECT_NE(b2["error"].get<std::string>().find("k.json already exists in " + dir_),
            std::string::npos)
      << b2.dump();
  EXPECT_NE(b2["error"].get<std::string>().find("overwrite"), std::string::npos);
  EXPECT_EQ(read_file(dir_ + "/k.json"), first);
  // A .pp save checks both files before writing either.
  std::ofstream(dir_ + "/pp_m2.pp") << "mine";
  auto [s3, b3] = post("/api/landmarks/save", {{"format", "pp"}, {"name", "pp"}, {"pairs", pairs}});
  EXPECT_EQ(s3, 409) << b3.dump();
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/pp_m1.pp"));
  EXPECT_EQ(read_file(dir_ + "/pp_m2.pp"), "mine");
  auto [s4, b4] = post("/api/landmarks/save",
                       {{"format", "json"}, {"name", "k"}, {"pairs", other}, {"overwrite", true}});
  ASSERT_EQ(s4, 200) << b4.dump();
  EXPECT_NE(read_file(dir_ + "/k.json"), first);
}

// Issue 15, classes 1 and 2: deep, huge, over-long and non-UTF-8 bodies.
TEST_F(PickApi, DeepOrHugeBodiesAre400Or413) {
  auto deep =
      client_->Post("/api/bake", "{\"pairs\": " + std::string(200000, '['), "application/json");
  ASSERT_TRUE(deep);
  EXPECT_EQ(deep->status, 400);
  EXPECT_NE(deep->body.find("nested deeper than 64 levels"), std::string::npos) << deep->body;
  auto deep_pairs = post("/api/bake", {{"pairs", json::parse("[[[[[[[[[[[[1]]]]]]]]]]]]")}});
  EXPECT_EQ(deep_pairs.first, 400);

  // Refused from the headers, before the body is read: only the headers are sent.
  const std::string huge = raw_exchange(
      port_, "POST /api/landmarks/parse HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port_) +
                 "\r\nX-Lsmap-Token: " + server_->token() +
                 "\r\nContent-Type: application/json\r\nContent-Length: " +
                 std::to_string(5 << 20) + "\r\n\r\n");
  EXPECT_EQ(huge.rfind("HTTP/1.1 413", 0), 0u) << huge;
  EXPECT_NE(huge.find("limit of 2048 KiB"), std::string::npos) << huge;

  std::string many;
  for (std::size_t i = 0; i <= kMaxPairs; ++i) many += "0,0\n";
  auto [s1, b1] = post("/api/landmarks/parse", {{"format", "csv"}, {"text", many}});
  EXPECT_EQ(s1, 400);
  EXPECT_NE(b1["error"].get<std::string>().find("at most 10000"), std::string::npos) << b1.dump();
  json pairs = json::array();
  for (std::size_t i = 0; i <= kMaxPairs; ++i) {
    pairs.push_back({{"src", {{"vertex", 0}}}, {"dst", {{"vertex", 0}}}});
  }
  auto [s2, b2] = post("/api/bake", {{"pairs", pairs}});
  EXPECT_EQ(s2, 400);

  for (const std::string& body : {std::string("{\"format\": \"csv\", \"text\": \"\xff\xfe\"}"),
                                  std::string("{\"format\": \"csv\", \"text\": \"0,0\"}\xc3")}) {
    auto bad = client_->Post("/api/landmarks/parse", body, "application/json");
    ASSERT_TRUE(bad);
    EXPECT_EQ(bad->status, 400) << bad->body;
    EXPECT_NO_THROW(json::parse(bad->body)) << bad->body;
  }
  // A CSV error quoting a multi-byte character cut in the middle is still valid JSON.
  auto [s3, b3] =
      post("/api/landmarks/parse",
           {{"format", "csv"}, {"text", "0," + std::string(60, 'x') + "\u00e9\u00e9\n"}});
  EXPECT_EQ(s3, 400) << b3.dump();
}

// Issue 15, class 2: slow or silent clients do not block the others.
TEST_F(PickApi, TricklingConnectionsDoNotBlockOtherRequests) {
  constexpr int kTricklers = 16;  // twice httplib's default pool on a small machine
  std::vector<int> socks;
  for (int i = 0; i < kTricklers; ++i) {
    const int fd = connect_loopback(port_);
    ASSERT_GE(fd, 0);
    const std::string start =
        "GET /api/info HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port_) + "\r\nX-Slow: ";
    ASSERT_GT(::send(fd, start.data(), start.size(), MSG_NOSIGNAL), 0);
    socks.push_back(fd);
  }
  std::atomic<bool> done{false};
  std::thread trickle([&] {
    while (!done) {
      for (const int fd : socks) ::send(fd, "a", 1, MSG_NOSIGNAL);
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  httplib::Client other("127.0.0.1", port_);
  other.set_connection_timeout(5, 0);
  other.set_read_timeout(5, 0);
  auto res = other.Get("/api/info", httplib::Headers{{"X-Lsmap-Token", server_->token()}});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  done = true;
  trickle.join();
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_LT(seconds, 3.0);
  // A connection that sends nothing is closed after the 2 s read timeout.
  const int silent = connect_loopback(port_);
  ASSERT_GE(silent, 0);
  timeval tv{10, 0};
  ::setsockopt(silent, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const auto t1 = std::chrono::steady_clock::now();
  char c = 0;
  EXPECT_EQ(::recv(silent, &c, 1, 0), 0);  // orderly close by the server
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 5.0);
  ::close(silent);
  for (const int fd : socks) ::close(fd);
}

}  // namespace
}  // namespace lsmap::pick
