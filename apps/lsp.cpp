#include "lsp.h"

#include <cstdio>
#include <iostream>

#include "io/motion_files.h"
#include "lsp/server.h"
#include "lsp/transport.h"

namespace improv::apps {
namespace {

// Writes one framed message to standard output at once, so the editor never waits for it.
bool send(const std::string& body) {
  const std::string framed = improv::lsp::frame(body);
  return std::fwrite(framed.data(), 1, framed.size(), stdout) == framed.size() &&
         std::fflush(stdout) == 0;
}

}  // namespace

int lsp() {
  std::ios::sync_with_stdio(false);
  improv::lsp::Server server(
      [](improv::SourceSet& sources) -> std::unique_ptr<improv::lang::MotionSource> {
        return std::make_unique<improv::io::MotionFiles>(sources);
      });
  improv::lsp::FrameReader reader(std::cin);
  for (;;) {
    improv::lsp::Frame frame = reader.next();
    if (frame.kind == improv::lsp::Frame::Kind::end) break;
    if (frame.kind == improv::lsp::Frame::Kind::error) {
      if (!send(server.frame_error(frame.body))) return 1;
      continue;
    }
    for (const std::string& message : server.receive(frame.body)) {
      if (!send(message)) return 1;
    }
    if (server.exited()) break;
  }
  return server.exit_code();
}

}  // namespace improv::apps
