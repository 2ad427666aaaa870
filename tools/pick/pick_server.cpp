#include "pick_server.h"

#include <httplib.h>

#include <atomic>
#include <iostream>
#include <mutex>

#include "lsmap/core/error.h"
#include "pick_assets.h"

namespace lsmap::pick {
namespace {

/// JSON answers. With the charset parameter httplib does not brotli-compress
/// them (it does for exactly "application/json"), which costs more time than a
/// loopback connection saves.
constexpr const char* kJson = "application/json; charset=utf-8";

void send_error(httplib::Response& res, int status, const std::string& kind,
                const std::string& message) {
  res.status = status;
  res.set_content(nlohmann::json{{"error", message}, {"kind", kind}}.dump(), kJson);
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
        const nlohmann::json body = nlohmann::json::parse(req.body);
        res.set_content(fn(body).dump(), kJson);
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
                  << nlohmann::json::parse(res.body).at("error").get<std::string>() << "\n";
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
    if (req.method == "POST") {
      const std::string origin = req.get_header_value("Origin");
      const std::string self = "://" + req.get_header_value("Host");
      const bool same_origin = origin.empty() || origin == "http" + self;
      if (!same_origin || !starts_with(req.get_header_value("Content-Type"), "application/json")) {
        send_error(res, 403, "request",
                   "request: POST needs Content-Type application/json from this page's origin");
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
    server.set_payload_max_length(std::size_t{256} << 20);
    server.set_pre_routing_handler(
        [this](const httplib::Request& req, httplib::Response& res) { return guard(req, res); });
    server.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
          send_error(res, 500, "internal", "internal error");
        });
    server.Get("/api/info", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(session.info(three_bundled()).dump(), kJson);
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
  return "http://" + impl_->host + ":" + std::to_string(impl_->port) + "/";
}

}  // namespace lsmap::pick
