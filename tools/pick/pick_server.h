#pragma once
/// @file pick_server.h
/// The HTTP side of `lsmap pick` (cpp-httplib): the embedded page and the JSON
/// API of docs/picker.md, on 127.0.0.1 only.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "pick_session.h"

namespace lsmap::pick {

/// Threads that serve connections (each connection holds one while it is open).
constexpr int kServerThreads = 64;
/// Largest body of POST /api/landmarks/parse (an uploaded landmark file).
constexpr std::size_t kMaxParseBody = std::size_t{2} << 20;
/// Largest body of the other POST endpoints (a pair list).
constexpr std::size_t kMaxPairsBody = std::size_t{4} << 20;

/// Serves a PickSession. Requests are answered on a pool of kServerThreads
/// threads, with a 2 s read timeout; every error a request causes becomes an
/// HTTP error with the engine's message, never a crash. Refused with 403:
/// requests whose Host header is not this server's own address, API calls
/// without the session token (header `X-Lsmap-Token` or query `token`), and
/// POSTs that are not `application/json` or come from another origin (a page of
/// another site, or another local user, cannot drive the picker or write files).
/// Bodies over the endpoint's limit get 413, bodies nested deeper than
/// max_json_depth 400.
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

  /// "http://HOST:PORT/?token=TOKEN" after bind(): the page's address.
  std::string url() const;

  /// "http://HOST:PORT/" after bind().
  std::string base_url() const;

  /// The session token every API call must carry (random, 32 hex digits).
  const std::string& token() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lsmap::pick
