#include "pick_server.h"

#include <httplib.h>

#include <atomic>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <random>

#include "lsmap/core/error.h"
#include "pick_assets.h"

namespace lsmap::pick {
namespace {

/// JSON answers. With the charset parameter httplib does not brotli-compress
/// them (it does for exactly "application/json"), which costs more time than a
/// loopback connection saves.
constexpr const char* kJson = "application/json; charset=utf-8";

/// JSON text of an answer. Messages may quote the request's bytes (a parse error
/// shows what it read), which need not be UTF-8: those are replaced, not thrown on.
std::string dump(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void send_error(httplib::Response& res, int status, const std::string& kind,
                const std::string& message) {
  res.status = status;
  res.set_content(dump(nlohmann::json{{"error", message}, {"kind", kind}}), kJson);
}

/// 32 hex digits from the system's random source: the session token.
std::string random_token() {
  std::random_device rd;
  std::string out;
  char hex[9];
  for (int i = 0; i < 4; ++i) {
    std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(rd()));
    out += hex;
  }
  return out;
}

/// Compares in time independent of where the strings differ.
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

/// Largest body each POST endpoint takes (docs/picker.md, "Limits").
std::size_t body_limit(const std::string& path) {
  if (path == "/api/landmarks/parse") return kMaxParseBody;
  if (path == "/api/quit") return 1024;
  return kMaxPairsBody;
}

/// Parses a request body with the nesting limit of landmark files.
nlohmann::json parse_body(const std::string& body) {
  struct TooDeep {};
  const nlohmann::json::parser_callback_t depth_limit =
      [](int depth, nlohmann::json::parse_event_t event, nlohmann::json&) {
        if ((event == nlohmann::json::parse_event_t::object_start ||
             event == nlohmann::json::parse_event_t::array_start) &&
            depth >= max_json_depth) {
          throw TooDeep{};
        }
        return true;
      };
  try {
    return nlohmann::json::parse(body, depth_limit);
  } catch (const TooDeep&) {
    throw RequestError("request: arrays and objects nested deeper than " +
                       std::to_string(max_json_depth) + " levels");
  }
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

struct PickServer::Impl {
  PickSession& session;
  httplib::Server server;
  std::string host;
  int port = 0;
  std::string token = random_token();
  std::atomic<bool> quit{false};
  std::mutex quit_mutex;
  std::function<void()> quit_callback;

  explicit Impl(PickSession& s) : session(s) {}

  /// Host names the page may be reached under (DNS rebinding is refused).
  bool allowed_host(const std::string& value) const {
    const std::string p = ":" + std::to_string(port);
    return value == host + p || value == "127.0.0.1" + p || value == "localhost" + p;
  }

  /// Answers a JSON POST with `fn(body)`; every failure is an error response.
  httplib::Server::Handler json_post(std::function<nlohmann::json(const nlohmann::json&)> fn) {
    return [fn](const httplib::Request& req, httplib::Response& res) {
      try {
        const nlohmann::json body = parse_body(req.body);
        res.set_content(dump(fn(body)), kJson);
      } catch (const ConflictError& e) {
        send_error(res, 409, "conflict", e.what());
      } catch (const nlohmann::json::exception& e) {
        send_error(res, 400, "request", std::string("request: invalid JSON: ") + e.what());
      } catch (const RequestError& e) {
        send_error(res, 400, "request", e.what());
      } catch (const UsageError& e) {
        send_error(res, 400, "usage", e.what());
      } catch (const InputError& e) {
        send_error(res, 400, "input", e.what());
      } catch (const NumericalError& e) {
        send_error(res, 500, "numerical", e.what());
      } catch (const std::bad_alloc&) {
        send_error(res, 500, "internal", "out of memory");
      } catch (const std::exception& e) {
        send_error(res, 500, "internal", std::string("internal error: ") + e.what());
      }
      if (res.status >= 400) {
        std::cerr << "lsmap pick: " << req.method << " " << req.path << ": " << res.status << ": "
                  << nlohmann::json::parse(res.body).at("error").get<std::string>().substr(0, 500)
                  << "\n";
      }
    };
  }

  httplib::Server::HandlerResponse guard(const httplib::Request& req, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Content-Type-Options", "nosniff");
    if (!allowed_host(req.get_header_value("Host"))) {
      send_error(res, 403, "request", "request: Host must be this server's 127.0.0.1 address");
      return httplib::Server::HandlerResponse::Handled;
    }
    // Every API call carries the session token of the printed URL (the page
    // reads it from its own address); the static files hold no data.
    if (starts_with(req.path, "/api/")) {
      const std::string given = req.has_header("X-Lsmap-Token")
                                    ? req.get_header_value("X-Lsmap-Token")
                                    : req.get_param_value("token");
      if (!same_secret(given, token)) {
        send_error(res, 403, "request",
                   "request: missing or wrong session token; open the URL that lsmap pick printed "
                   "(it ends in ?token=...)");
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    if (req.method == "POST") {
      const std::string origin = req.get_header_value("Origin");
      const std::string self = "://" + req.get_header_value("Host");
      const bool same_origin = origin.empty() || origin == "http" + self;
      if (!same_origin || !starts_with(req.get_header_value("Content-Type"), "application/json")) {
        send_error(res, 403, "request",
                   "request: POST needs Content-Type application/json from this page's origin");
        return httplib::Server::HandlerResponse::Handled;
      }
      // Refused before the body is read (the pre-routing handler runs first).
      const std::size_t limit = body_limit(req.path);
      const std::string length = req.get_header_value("Content-Length");
      const bool digits = length.find_first_not_of("0123456789") == std::string::npos;
      if (!length.empty() && (!digits || length.size() > 15 || std::stoull(length) > limit)) {
        send_error(res, 413, "request",
                   "request: the body is larger than this endpoint's limit of " +
                       std::to_string(limit / 1024) + " KiB");
        res.set_header("Connection", "close");
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    return httplib::Server::HandlerResponse::Unhandled;
  }

  void routes() {
    // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a second
    // server would silently share a busy --port instead of failing.
    server.set_socket_options([](socket_t sock) {
      int yes = 1;
      setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const void*>(&yes), sizeof yes);
    });
    // Bodies without a Content-Length (chunked) stop at the largest endpoint limit.
    server.set_payload_max_length(kMaxPairsBody);
    // A connection that sends nothing for 2 s is closed, and 64 threads serve
    // connections, so a few slow or trickling clients cannot block the page.
    server.set_read_timeout(2, 0);
    server.set_write_timeout(5, 0);
    server.set_keep_alive_timeout(2);
    server.new_task_queue = [] { return new httplib::ThreadPool(kServerThreads); };
    server.set_pre_routing_handler(
        [this](const httplib::Request& req, httplib::Response& res) { return guard(req, res); });
    server.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
          send_error(res, 500, "internal", "internal error");
        });
    server.Get("/api/info", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(dump(session.info(three_bundled())), kJson);
    });
    server.Get(R"(/api/mesh/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
      const std::string which = req.matches[1];
      if (which != "1" && which != "2") {
        send_error(res, 404, "request", "mesh: expected /api/mesh/1 or /api/mesh/2");
        return;
      }
      res.set_content(session.mesh_buffer(which == "1" ? 1 : 2), "application/octet-stream");
    });
    server.Post("/api/landmarks/parse",
                json_post([this](const nlohmann::json& b) { return session.parse_landmarks(b); }));
    server.Post("/api/landmarks/export",
                json_post([this](const nlohmann::json& b) { return session.export_landmarks(b); }));
    server.Post("/api/landmarks/save",
                json_post([this](const nlohmann::json& b) { return session.save_landmarks(b); }));
    server.Post("/api/bake",
                json_post([this](const nlohmann::json& b) { return session.bake(b); }));
    server.Post("/api/quit", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(R"({"quit": true})", kJson);
      quit = true;
      std::function<void()> cb;
      {
        const std::lock_guard<std::mutex> lock(quit_mutex);
        cb = quit_callback;
      }
      if (cb) cb();
    });
    server.Get(R"(/[A-Za-z0-9_.\-]*)", [](const httplib::Request& req, httplib::Response& res) {
      const Asset* a = find_asset(req.path);
      if (!a) {
        send_error(res, 404, "request", "not found: " + req.path);
        return;
      }
      res.set_content(a->data, a->size, mime_type(a->url));
    });
  }
};

PickServer::PickServer(PickSession& session) : impl_(std::make_unique<Impl>(session)) {
  impl_->routes();
}

PickServer::~PickServer() { stop(); }

int PickServer::bind(const std::string& host, int port) {
  impl_->host = host;
  if (port == 0) {
    impl_->port = impl_->server.bind_to_any_port(host);
    if (impl_->port <= 0) throw UsageError("--port: cannot bind any port on " + host);
  } else {
    if (!impl_->server.bind_to_port(host, port)) {
      throw UsageError("--port: cannot bind " + host + ":" + std::to_string(port) +
                       " (in use or not allowed)");
    }
    impl_->port = port;
  }
  return impl_->port;
}

void PickServer::serve() { impl_->server.listen_after_bind(); }

void PickServer::stop() {
  if (impl_->server.is_running()) impl_->server.stop();
}

bool PickServer::running() const { return impl_->server.is_running(); }

bool PickServer::quit_requested() const { return impl_->quit; }

void PickServer::on_quit(std::function<void()> callback) {
  const std::lock_guard<std::mutex> lock(impl_->quit_mutex);
  impl_->quit_callback = std::move(callback);
}

std::string PickServer::url() const {
  return "http://" + impl_->host + ":" + std::to_string(impl_->port) + "/?token=" + impl_->token;
}

std::string PickServer::base_url() const {
  return "http://" + impl_->host + ":" + std::to_string(impl_->port) + "/";
}

const std::string& PickServer::token() const { return impl_->token; }

}  // namespace lsmap::pick
