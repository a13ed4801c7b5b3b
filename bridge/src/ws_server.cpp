#include "ws_server.hpp"

#include <algorithm>
#include <condition_variable>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "adaptarm/bridge/protocol.hpp"

namespace adaptarm::bridge {
namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;

}  // namespace

struct WsServer::Impl {
  Handlers handlers;
  Server server;
  std::uint16_t port = 0;
  // I/O thread only: the open connections by id.
  std::map<ClientId, Handle> connections;
  ClientId next_id = 1;
  std::thread io_thread;
  std::mutex done_mutex;
  std::condition_variable done_cv;
  bool done = false;

  Server::connection_ptr connection(ClientId id) {
    const auto it = connections.find(id);
    if (it == connections.end()) return nullptr;
    websocketpp::lib::error_code ec;
    auto con = server.get_con_from_hdl(it->second, ec);
    return ec ? nullptr : con;
  }
  ClientId id_of(const Handle& hdl) const {
    for (const auto& [id, h] : connections) {
      if (!h.owner_before(hdl) && !hdl.owner_before(h)) return id;
    }
    return 0;
  }
};

WsServer::WsServer(const std::string& address, std::uint16_t port, Handlers handlers)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.handlers = std::move(handlers);
  s.server.clear_access_channels(websocketpp::log::alevel::all);
  s.server.clear_error_channels(websocketpp::log::elevel::all);
  s.server.init_asio();
  s.server.set_reuse_addr(true);
  s.server.set_socket_init_handler([](Handle, asio::ip::tcp::socket& socket) {
    asio::error_code ignored;
    socket.set_option(asio::ip::tcp::no_delay(true), ignored);  // small frames at loop rate
  });
  // Foxglove clients ask for the subprotocol; anything else is refused in the handshake.
  s.server.set_validate_handler([this](Handle hdl) {
    auto con = impl_->server.get_con_from_hdl(hdl);
    const auto& offered = con->get_requested_subprotocols();
    if (std::find(offered.begin(), offered.end(), kSubprotocol) == offered.end()) {
      con->set_status(websocketpp::http::status_code::bad_request, std::string("subprotocol ") + kSubprotocol + " required");
      return false;
    }
    con->select_subprotocol(kSubprotocol);
    return true;
  });
  // A browser opening the bridge's address: the live page, on the WebSocket's own port.
  s.server.set_http_handler([this](Handle hdl) {
    auto con = impl_->server.get_con_from_hdl(hdl);
    HttpResponse response;
    if (con->get_request().get_method() != "GET") {
      response = {405, "text/plain; charset=utf-8", "only GET\n"};
    } else if (impl_->handlers.on_http) {
      response = impl_->handlers.on_http(con->get_resource());
    }
    con->set_status(static_cast<websocketpp::http::status_code::value>(response.status));
    con->replace_header("Content-Type", response.content_type);
    con->replace_header("Cache-Control", "no-store");
    con->set_body(std::move(response.body));
  });
  s.server.set_open_handler([this](Handle hdl) {
    const ClientId id = impl_->next_id++;
    impl_->connections[id] = hdl;
    std::string remote;
    websocketpp::lib::error_code ec;
    if (auto con = impl_->server.get_con_from_hdl(hdl, ec); !ec) remote = con->get_remote_endpoint();
    if (impl_->handlers.on_open) impl_->handlers.on_open(id, remote);
  });
  s.server.set_close_handler([this](Handle hdl) {
    const ClientId id = impl_->id_of(hdl);
    if (id == 0) return;
    impl_->connections.erase(id);
    if (impl_->handlers.on_close) impl_->handlers.on_close(id);
  });
  s.server.set_message_handler([this](Handle hdl, Server::message_ptr message) {
    const ClientId id = impl_->id_of(hdl);
    if (id == 0 || message->get_opcode() != websocketpp::frame::opcode::text) return;  // no client publishing
    if (impl_->handlers.on_text) impl_->handlers.on_text(id, message->get_payload());
  });

  asio::error_code ec;
  const asio::ip::address ip = asio::ip::make_address(address, ec);
  if (ec) throw std::runtime_error("--address: '" + address + "' is not an IP address (" + ec.message() + ")");
  s.server.listen(asio::ip::tcp::endpoint(ip, port), ec);
  if (!ec) s.server.start_accept(ec);
  if (ec) {
    throw std::runtime_error("bridge: cannot listen on " + address + ":" + std::to_string(port) + ": " + ec.message());
  }
  s.port = s.server.get_local_endpoint(ec).port();
  s.io_thread = std::thread([this] {
    impl_->server.run();
    std::lock_guard<std::mutex> lock(impl_->done_mutex);
    impl_->done = true;
    impl_->done_cv.notify_all();
  });
}

WsServer::~WsServer() { shutdown(); }

void WsServer::shutdown() {
  Impl& s = *impl_;
  if (!s.io_thread.joinable()) return;
  post([this] {
    websocketpp::lib::error_code ignored;
    impl_->server.stop_listening(ignored);
    for (const auto& [id, hdl] : impl_->connections) {
      impl_->server.close(hdl, websocketpp::close::status::going_away, "server stopping", ignored);
    }
  });
  {
    // Clients get a second to acknowledge the close; then the I/O loop is stopped regardless.
    std::unique_lock<std::mutex> lock(s.done_mutex);
    if (!s.done_cv.wait_for(lock, std::chrono::seconds(1), [&] { return s.done; })) {
      lock.unlock();
      s.server.stop();
    }
  }
  s.io_thread.join();
}

std::uint16_t WsServer::port() const { return impl_->port; }

void WsServer::post(std::function<void()> fn) { asio::post(impl_->server.get_io_service(), std::move(fn)); }

void WsServer::post_after(std::chrono::microseconds delay, std::function<void()> fn) {
  auto timer = std::make_shared<asio::steady_timer>(impl_->server.get_io_service(), delay);
  timer->async_wait([timer, fn = std::move(fn)](const asio::error_code& ec) {
    if (!ec) fn();
  });
}

bool WsServer::send_text(ClientId client, const std::string& text) {
  auto con = impl_->connection(client);
  if (!con) return false;
  return !con->send(text, websocketpp::frame::opcode::text);
}

bool WsServer::send_binary(ClientId client, const std::uint8_t* data, std::size_t size) {
  auto con = impl_->connection(client);
  if (!con) return false;
  return !con->send(data, size, websocketpp::frame::opcode::binary);
}

std::size_t WsServer::buffered_amount(ClientId client) {
  auto con = impl_->connection(client);
  return con ? con->get_buffered_amount() : 0;
}

}  // namespace adaptarm::bridge
