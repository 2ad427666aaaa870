#pragma once
/// @file pick_server.h
/// The HTTP side of `lsmap pick` (cpp-httplib): the embedded page and the JSON
/// API of docs/picker.md, on 127.0.0.1 only.

#include <functional>
#include <memory>
#include <string>

#include "pick_session.h"

namespace lsmap::pick {

/// Serves a PickSession. Requests are answered on httplib's thread pool; every
/// error a request causes becomes an HTTP error with the engine's message, never
/// a crash. Requests whose Host header is not this server's own address, and
/// POSTs that are not `application/json` or come from another origin, get 403
/// (a page of another site cannot drive the picker or write files).
class PickServer {
 public:
  /// @param session  must outlive the server.
  explicit PickServer(PickSession& session);
  ~PickServer();
  PickServer(const PickServer&) = delete;
  PickServer& operator=(const PickServer&) = delete;

  /// Binds `host`:`port`; port 0 takes any free port. Returns the bound port.
  /// @throws UsageError  if the port cannot be bound (in use, not allowed).
  int bind(const std::string& host, int port);

  /// Serves until stop(); blocks the calling thread. bind() first.
  void serve();

  /// Stops serve() (from any thread; also after POST /api/quit).
  void stop();

  /// True while serve() is accepting connections.
  bool running() const;

  /// True once POST /api/quit has been received.
  bool quit_requested() const;

  /// Called (on a server thread) after POST /api/quit was answered; by default
  /// nothing more happens, the owner polls quit_requested().
  void on_quit(std::function<void()> callback);

  /// "http://HOST:PORT/" after bind().
  std::string url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lsmap::pick
