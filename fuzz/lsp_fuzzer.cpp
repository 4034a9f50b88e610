// The language server under libFuzzer: any bytes as its standard input, framed and dispatched as
// `improv lsp` does. Whatever the bytes, every frame is answered with JSON objects only, and
// nothing may crash, hang or allocate without bound.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "lsp/server.h"
#include "lsp/transport.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace improv;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  lsp::FrameReader reader(in, 1 << 16);
  lsp::Server server;
  // Initialized first, so the fuzzer reaches the documents' requests.
  server.receive(R"({"jsonrpc":"2.0","id":0,"method":"initialize","params":{}})");
  for (int frames = 0; frames < 64 && !server.exited(); ++frames) {
    lsp::Frame frame = reader.next();
    if (frame.kind == lsp::Frame::Kind::end) break;
    std::vector<std::string> out;
    if (frame.kind == lsp::Frame::Kind::error) {
      out.push_back(server.frame_error(frame.body));
    } else {
      out = server.receive(frame.body);
    }
    for (const std::string& message : out) {
      auto parsed = nlohmann::json::parse(message, nullptr, false);
      if (parsed.is_discarded() || !parsed.is_object()) __builtin_trap();
    }
  }
  return 0;
}
