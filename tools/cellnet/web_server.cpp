// SPDX-License-Identifier: Apache-2.0
// Boost 1.74's Asio needs <utility> before it with g++ 12 in C++20.
#include <utility>

#include "web_server.hpp"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <sstream>

#include "web_client_queue.hpp"
#include "web_static_files.hpp"
#include "web_token.hpp"

namespace cellnet::cli {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

namespace {

constexpr std::size_t REQUEST_BODY_LIMIT = 64 * 1024;
constexpr std::size_t MESSAGE_LIMIT = 64 * 1024;
constexpr auto REQUEST_TIMEOUT = std::chrono::seconds(30);
// The page's own sources only: no script, style, image or connection to any other host.
constexpr const char* CONTENT_SECURITY_POLICY =
    "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; "
    "connect-src 'self'; frame-ancestors 'none'";

std::string_view view(beast::string_view text) { return {text.data(), text.size()}; }

/// The host name of a Host header, without its port.
std::string host_name(const std::string& host) {
  if (!host.empty() && host.front() == '[') return host.substr(0, host.find(']') + 1);
  return host.substr(0, host.rfind(':'));
}

std::string address_of(const tcp::socket& socket) {
  beast::error_code error;
  const auto endpoint = socket.remote_endpoint(error);
  if (error) return "?";
  return endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
}

Response status_only(const Request& request, http::status status) {
  Response response{status, request.version()};
  response.set(http::field::cache_control, "no-store");
  if (status == http::status::unauthorized) response.set(http::field::www_authenticate, "Bearer");
  response.keep_alive(request.keep_alive());
  response.prepare_payload();
  return response;
}

}  // namespace

bool host_allowed(const std::string& host, bool token_required) {
  if (host.empty()) return false;
  return token_required || is_loopback_address(host_name(host));
}

bool origin_allowed(const std::string& origin, const std::string& host) {
  return !host.empty() && origin == "http://" + host;
}

class WebSocketSession;

struct WebServer::Impl {
  WebServerOptions options;
  WebHandlers handlers;
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  std::set<std::shared_ptr<WebSocketSession>> sessions;

  void accept();
  [[nodiscard]] bool authorized(const Request& request) const {
    if (options.token.empty()) return true;
    const std::string given =
        token_of_request(view(request[http::field::authorization]), view(request.target()),
                         view(request[http::field::cookie]));
    return tokens_equal(given, options.token);
  }
};

/// One WebSocket client: its bounded queue and one write at a time.
class WebSocketSession : public std::enable_shared_from_this<WebSocketSession> {
 public:
  WebSocketSession(tcp::socket socket, WebServer::Impl& server, std::string client)
      : ws_(std::move(socket)),
        server_(server),
        client_(std::move(client)),
        queue_(server.options.queue_frames, server.options.queue_bytes) {}

  void accept(Request request) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(MESSAGE_LIMIT);
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code error) {
      if (error) return;
      self->server_.sessions.insert(self);
      self->queue_.push_snapshot(std::make_shared<const std::string>(self->server_.handlers.snapshot()));
      self->write_next();
      self->read();
    });
  }

  void deliver(const ClientQueue::Frame& frame) {
    queue_.push(frame);
    write_next();
  }

  void close() {
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
  }

 private:
  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code error, std::size_t) {
      if (error) return self->leave();
      const std::string message = beast::buffers_to_string(self->buffer_.data());
      self->buffer_.consume(self->buffer_.size());
      self->deliver(std::make_shared<const std::string>(self->server_.handlers.answer(message, self->client_)));
      self->read();
    });
  }

  void write_next() {
    if (in_flight_) return;
    if (queue_.wants_snapshot()) {
      queue_.push_snapshot(std::make_shared<const std::string>(server_.handlers.snapshot()));
    }
    if (queue_.empty()) return;
    in_flight_ = queue_.front();
    queue_.pop();
    ws_.text(true);
    ws_.async_write(asio::buffer(*in_flight_), [self = shared_from_this()](beast::error_code error, std::size_t) {
      self->in_flight_.reset();
      if (error) return self->leave();
      self->write_next();
    });
  }

  void leave() { server_.sessions.erase(shared_from_this()); }

  websocket::stream<beast::tcp_stream> ws_;
  WebServer::Impl& server_;
  std::string client_;
  beast::flat_buffer buffer_;
  ClientQueue queue_;
  ClientQueue::Frame in_flight_;  ///< kept alive until its write completes
};

/// One HTTP connection: static files, or the upgrade to a WebSocketSession.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, WebServer::Impl& server) : stream_(std::move(socket)), server_(server) {}

  void read() {
    parser_.emplace();
    parser_->body_limit(REQUEST_BODY_LIMIT);
    stream_.expires_after(REQUEST_TIMEOUT);
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code error, std::size_t) {
      if (error) return self->close();
      self->handle(self->parser_->release());
    });
  }

 private:
  void handle(Request request) {
    const std::string host(request[http::field::host]);
    if (!host_allowed(host, !server_.options.token.empty())) return send(status_only(request, http::status::forbidden));
    if (!server_.authorized(request)) return send(status_only(request, http::status::unauthorized));
    const std::string_view target = view(request.target());
    const std::string_view path = target.substr(0, target.find('?'));
    if (websocket::is_upgrade(request)) {
      if (path != "/ws") return send(status_only(request, http::status::not_found));
      if (!origin_allowed(std::string(request[http::field::origin]), host)) {
        return send(status_only(request, http::status::forbidden));
      }
      stream_.expires_never();
      const std::string client = address_of(stream_.socket());
      std::make_shared<WebSocketSession>(stream_.release_socket(), server_, client)->accept(std::move(request));
      return;
    }
    if (request.method() != http::verb::get && request.method() != http::verb::head) {
      return send(status_only(request, http::status::method_not_allowed));
    }
    const auto file = resolve_static_file(server_.options.root, target);
    if (!file) return send(status_only(request, http::status::not_found));
    std::ifstream in(*file, std::ios::binary);
    std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    Response response{http::status::ok, request.version()};
    response.set(http::field::content_type, std::string(content_type_of(*file)));
    response.set(http::field::cache_control, "no-store");
    response.set("X-Content-Type-Options", "nosniff");
    response.set("Content-Security-Policy", CONTENT_SECURITY_POLICY);
    if (!server_.options.token.empty() && !query_parameter(target, "token").empty()) {
      // The page's own requests (scripts, the WebSocket) then carry the token without it in every URL.
      response.set(http::field::set_cookie, "cellnet_token=" + server_.options.token + "; Path=/; SameSite=Strict");
    }
    response.keep_alive(request.keep_alive());
    if (request.method() == http::verb::head) {
      response.content_length(body.size());
    } else {
      response.body() = std::move(body);
      response.prepare_payload();
    }
    send(std::move(response));
  }

  void send(Response response) {
    auto shared = std::make_shared<Response>(std::move(response));
    http::async_write(stream_, *shared, [self = shared_from_this(), shared](beast::error_code error, std::size_t) {
      if (error || shared->need_eof()) return self->close();
      self->read();
    });
  }

  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
  }

  beast::tcp_stream stream_;
  WebServer::Impl& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

void WebServer::Impl::accept() {
  acceptor.async_accept(asio::make_strand(io), [this](beast::error_code error, tcp::socket socket) {
    if (!acceptor.is_open()) return;
    if (!error) std::make_shared<HttpSession>(std::move(socket), *this)->read();
    accept();
  });
}

WebServer::WebServer(WebServerOptions options, WebHandlers handlers) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->handlers = std::move(handlers);
}

WebServer::~WebServer() = default;

std::optional<std::string> WebServer::listen() {
  beast::error_code error;
  const auto address = asio::ip::make_address(impl_->options.bind == "localhost" ? "127.0.0.1" : impl_->options.bind,
                                              error);
  if (error) return "'" + impl_->options.bind + "' is not an IP address";
  const tcp::endpoint endpoint{address, impl_->options.port};
  auto& acceptor = impl_->acceptor;
  if (acceptor.open(endpoint.protocol(), error); error) return "cannot open a socket: " + error.message();
  acceptor.set_option(asio::socket_base::reuse_address(true), error);
  if (acceptor.bind(endpoint, error); error) {
    return "cannot listen on " + impl_->options.bind + ":" + std::to_string(impl_->options.port) + ": " +
           error.message();
  }
  if (acceptor.listen(asio::socket_base::max_listen_connections, error); error) {
    return "cannot listen: " + error.message();
  }
  impl_->accept();
  return std::nullopt;
}

std::uint16_t WebServer::port() const {
  beast::error_code error;
  return impl_->acceptor.local_endpoint(error).port();
}

void WebServer::broadcast(const std::string& frame) {
  if (impl_->sessions.empty()) return;
  const auto shared = std::make_shared<const std::string>(frame);
  // A session that fails while writing leaves the set: iterate over a copy.
  const auto sessions = impl_->sessions;
  for (const auto& session : sessions) session->deliver(shared);
}

std::size_t WebServer::clients() const { return impl_->sessions.size(); }

void WebServer::run(std::chrono::milliseconds period, const std::function<void()>& tick) {
  asio::signal_set signals(impl_->io, SIGINT, SIGTERM);
  signals.async_wait([this](beast::error_code, int) { stop(); });
  asio::steady_timer timer(impl_->io);
  std::function<void()> arm = [&] {
    timer.expires_after(period);
    timer.async_wait([&](beast::error_code error) {
      if (error) return;
      tick();
      arm();
    });
  };
  arm();
  impl_->io.run();
  for (const auto& session : impl_->sessions) session->close();
  impl_->sessions.clear();
}

void WebServer::stop() {
  asio::post(impl_->io, [this] {
    beast::error_code ignored;
    impl_->acceptor.close(ignored);
    impl_->io.stop();
  });
}

}  // namespace cellnet::cli
