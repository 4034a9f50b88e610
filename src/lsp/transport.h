#pragma once
// The base protocol of the Language Server Protocol: messages framed by a `Content-Length`
// header and a blank line. Reading is bounded whatever the input: a header block longer than
// kMaxHeaderBytes or a body longer than the reader's limit is skipped (read and dropped, never
// held), and reported as a frame error so that the server can answer it and go on.

#include <cstddef>
#include <istream>
#include <string>
#include <string_view>

namespace improv::lsp {

struct Frame {
  enum class Kind {
    message,  // body holds a message's bytes
    error,    // a frame that could not be read (what is in `body`); the reader goes on after it
    end,      // the input ended
  };
  Kind kind = Kind::end;
  std::string body;
};

class FrameReader {
 public:
  static constexpr std::size_t kMaxHeaderBytes = 8192;
  static constexpr std::size_t kDefaultMaxBody = std::size_t{16} << 20;  // 16 MiB

  explicit FrameReader(std::istream& in, std::size_t max_body = kDefaultMaxBody)
      : in_(in), max_body_(max_body) {}

  // The next frame: a message, a frame error, or the end of the input.
  Frame next();

 private:
  std::istream& in_;
  std::size_t max_body_;
};

// `body` framed for sending: its Content-Length header, a blank line, the body.
std::string frame(std::string_view body);

}  // namespace improv::lsp
