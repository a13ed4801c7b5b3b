#pragma once
// The WebSocket side of the bridge: websocketpp on standalone Asio, one I/O thread, only
// clients that ask for the foxglove.websocket.v1 subprotocol. websocketpp stays inside
// ws_server.cpp; everything here runs on the I/O thread unless it says otherwise.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace adaptarm::bridge {

using ClientId = std::uint64_t;

class WsServer {
 public:
  /// The answer to a plain HTTP request (no WebSocket upgrade).
  struct HttpResponse {
    int status = 404;
    std::string content_type = "text/plain; charset=utf-8";
    std::string body;
  };
  struct Handlers {
    std::function<void(ClientId, const std::string& remote)> on_open;
    /// GET of `resource` (path and query); unset: every HTTP request gets 404.
    std::function<HttpResponse(const std::string& resource)> on_http;
    std::function<void(ClientId)> on_close;
    std::function<void(ClientId, const std::string& text)> on_text;
  };

  /// Binds and listens (port 0: any free port). Throws std::runtime_error naming address:port.
  WsServer(const std::string& address, std::uint16_t port, Handlers handlers);
  ~WsServer();  // shutdown()
  /// Closes every connection and joins the I/O thread; later posts are never run. Idempotent.
  void shutdown();
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;

  /// The bound port (the real one when 0 was asked for). Any thread.
  std::uint16_t port() const;
  /// Runs `fn` on the I/O thread. Any thread.
  void post(std::function<void()> fn);
  /// Runs `fn` on the I/O thread after `delay`. Any thread.
  void post_after(std::chrono::microseconds delay, std::function<void()> fn);

  /// False if the client is gone.
  bool send_text(ClientId client, const std::string& text);
  bool send_binary(ClientId client, const std::uint8_t* data, std::size_t size);
  /// Bytes queued in the socket's send buffer not yet written.
  std::size_t buffered_amount(ClientId client);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adaptarm::bridge
