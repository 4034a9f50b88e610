#include "lsp/transport.h"

#include <algorithm>
#include <charconv>
#include <limits>

namespace improv::lsp {
namespace {

bool starts_with_ignoring_case(std::string_view text, std::string_view prefix) {
  if (text.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    char c = text[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != prefix[i]) return false;
  }
  return true;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r'))
    text.remove_suffix(1);
  return text;
}

}  // namespace

Frame FrameReader::next() {
  // The header block: lines up to an empty one (a line break is "\r\n", or "\n" alone).
  std::string header;
  std::string line;
  bool too_long = false;
  bool any = false;
  std::size_t header_bytes = 0;
  for (;;) {
    line.clear();
    int c = 0;
    while ((c = in_.get()) != std::char_traits<char>::eof() && c != '\n') {
      any = true;
      if (++header_bytes > kMaxHeaderBytes) {
        too_long = true;
      } else {
        line += static_cast<char>(c);
      }
    }
    if (c == std::char_traits<char>::eof()) {
      if (!any) return {Frame::Kind::end, {}};
      return {Frame::Kind::error, "the input ended inside a message's header"};
    }
    any = true;
    std::string_view text = trim(line);
    if (text.empty()) {
      if (header.empty() && !too_long) continue;  // blank lines between messages
      break;
    }
    if (!too_long) {
      header += text;
      header += '\n';
    }
  }
  if (too_long) return {Frame::Kind::error, "a message's header is longer than 8192 bytes"};

  // Content-Length, the one header that matters (Content-Type may say utf-8 only).
  std::size_t length = 0;
  bool found = false;
  std::string_view rest = header;
  while (!rest.empty()) {
    std::size_t end = rest.find('\n');
    std::string_view field = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    if (starts_with_ignoring_case(field, "content-length:")) {
      std::string_view number = trim(field.substr(15));
      auto [at, error] = std::from_chars(number.data(), number.data() + number.size(), length);
      if (error != std::errc() || at != number.data() + number.size() || number.empty())
        return {Frame::Kind::error, "a Content-Length header that is not a whole number"};
      found = true;
    } else if (field.find(':') == std::string_view::npos) {
      return {Frame::Kind::error, "a header line without a colon"};
    }
  }
  if (!found) return {Frame::Kind::error, "a message without a Content-Length header"};
  if (length > max_body_) {
    in_.ignore(static_cast<std::streamsize>(std::min<std::size_t>(
        length, static_cast<std::size_t>(std::numeric_limits<std::streamsize>::max() - 1))));
    return {Frame::Kind::error, "a message longer than the server takes (16 MiB)"};
  }
  std::string body(length, '\0');
  in_.read(body.data(), static_cast<std::streamsize>(length));
  if (static_cast<std::size_t>(in_.gcount()) != length)
    return {Frame::Kind::error, "the input ended inside a message's body"};
  return {Frame::Kind::message, std::move(body)};
}

std::string frame(std::string_view body) {
  std::string out = "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n";
  out += body;
  return out;
}

}  // namespace improv::lsp
