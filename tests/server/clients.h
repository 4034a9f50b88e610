#pragma once
// Clients of a real viewer server for the tests: an HTTP GET and a page's WebSocket, each
// bounded in time.

// Boost 1.74's asio uses std::exchange without including <utility> under C++20.
#include <utility>
// clang-format off
#include <boost/asio.hpp>
// clang-format on
#include <boost/beast.hpp>
#include <chrono>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>

namespace improv::server {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

// Runs `io` until its work is done, at most `seconds`; throws when that was not enough, so a
// test fails rather than hangs.
inline void run_for(asio::io_context& io, double seconds = 10) {
  io.restart();
  io.run_for(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(seconds)));
  if (!io.stopped()) throw std::runtime_error("the server did not answer in time");
}

// GET `target` from the server on `port`, as `host` names it; the body, and the status.
inline std::string http_get(std::uint16_t port, const std::string& target, unsigned* status,
                            const std::string& host = "127.0.0.1") {
  asio::io_context io;
  beast::tcp_stream stream(io);
  stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  http::request<http::empty_body> request{http::verb::get, target, 11};
  request.set(http::field::host, host);
  http::write(stream, request);
  beast::flat_buffer buffer;
  http::response<http::string_body> response;
  beast::error_code error;
  http::async_read(stream, buffer, response, [&](beast::error_code e, std::size_t) { error = e; });
  run_for(io);
  if (error) throw beast::system_error(error);
  *status = response.result_int();
  return response.body();
}

// A page's WebSocket, as the page opens it.
struct PageClient {
  asio::io_context io;
  websocket::stream<beast::tcp_stream> ws{io};
  beast::flat_buffer buffer;

  // A page's socket with `token`; `origin`, when given, is sent
  // as a browser would.
  PageClient(std::uint16_t port, const std::string& token, const std::string& origin = "") {
    beast::get_lowest_layer(ws).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    if (!origin.empty()) {
      ws.set_option(websocket::stream_base::decorator([origin](websocket::request_type& request) {
        request.set(http::field::origin, origin);
      }));
    }
    ws.handshake("127.0.0.1:" + std::to_string(port), "/ws?token=" + token);
  }
  // The next message; `binary` tells which kind it was.
  std::string next(bool* binary) {
    buffer.consume(buffer.size());
    beast::error_code error;
    ws.async_read(buffer, [&](beast::error_code e, std::size_t) { error = e; });
    run_for(io);
    if (error) throw beast::system_error(error);
    *binary = ws.got_binary();
    return beast::buffers_to_string(buffer.data());
  }
  // Reads until a text message contains every part (at most `limit` messages).
  std::string until(std::initializer_list<std::string_view> parts, int limit = 20000) {
    for (int i = 0; i < limit; ++i) {
      bool binary = false;
      std::string m = next(&binary);
      if (binary) continue;
      bool all = true;
      for (std::string_view p : parts) all = all && m.find(p) != std::string::npos;
      if (all) return m;
    }
    return "";
  }
};

// Reads pose frames for `seconds` of wall time; how many came.
inline int frames_for(PageClient& client, double seconds) {
  auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int frames = 0;
  while (std::chrono::steady_clock::now() < end) {
    bool binary = false;
    client.next(&binary);
    frames += binary;
  }
  return frames;
}

}  // namespace improv::server
