// HTTP requests under libFuzzer: any bytes through Beast's request parser as the viewer server
// sets it up, then the checks every request meets: its Host, its Origin, and its target resolved
// to a file of the page. No target may resolve to anything but a regular file inside web/, and
// nothing may crash. The same bytes are also tried as a bare target.

// Boost 1.74's asio uses std::exchange without including <utility> under C++20.
#include <utility>
// clang-format off
#include <boost/beast/http.hpp>
// clang-format on

#include <cstdint>
#include <filesystem>
#include <string_view>

#include "server/access.h"
#include "server/web_files.h"

namespace {

namespace fs = std::filesystem;
namespace http = boost::beast::http;

const fs::path& root() {
  static const fs::path path = fs::canonical(IMPROV_SOURCE_DIR "/web");
  return path;
}

// A resolved file must be a regular file inside the page's folder.
void check(const std::optional<fs::path>& file) {
  if (!file) return;
  auto [in_root, in_file] = std::mismatch(root().begin(), root().end(), file->begin(), file->end());
  if (in_root != root().end() || !fs::is_regular_file(*file)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const improv::server::WebFiles files(root());
  static const improv::server::Access access({"studio.local"}, {"http://example.org:8000"});
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  check(files.resolve(bytes));

  http::request_parser<http::string_body> parser;
  parser.header_limit(8 * 1024);
  parser.body_limit(16 * 1024);
  boost::beast::error_code error;
  parser.put(boost::asio::buffer(data, size), error);
  if (error || !parser.is_header_done()) return 0;
  const auto& request = parser.get();
  auto text = [](boost::beast::string_view s) { return std::string_view(s.data(), s.size()); };
  const std::string_view host = text(request[http::field::host]);
  if (access.host_allowed(host)) {
    access.origin_allowed(text(request[http::field::origin]), host);
    check(files.resolve(text(request.target())));
  }
  return 0;
}
