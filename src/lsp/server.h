#pragma once
// The language server of `improv lsp`: JSON-RPC messages in, JSON-RPC messages out, with no
// I/O of its own (the program frames them on standard input and output; tests and the fuzzer
// call it directly). It keeps the documents the editor has open, compiles each on open and
// change with the files it includes (open ones as the editor has them, others from disk), and
// answers from the syntax trees and the name index of that compilation:
// publishDiagnostics, documentSymbol, formatting, definition, references, rename, hover and
// completion.
//
// Whatever the input, it answers: a message that is not JSON is a parse error (-32700), one that
// is not a request or notification an invalid request (-32600), an unknown method -32601, bad
// parameters -32602, and a request before `initialize` -32002.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "lang/motion_source.h"

namespace improv::lsp {

// What reads the motion files a scene's actions import (`define ACTION "X" from "FILE"`): the
// program hands one in (io::MotionFiles), as the language server links only the language.
// Without one, an import is an error at its `from`.
using lang::MotionReader;

class Server {
 public:
  explicit Server(MotionReader motion = {});
  ~Server();
  Server(Server&&) noexcept;
  Server& operator=(Server&&) noexcept;

  // The messages (JSON text) that answer one message's bytes: its response when it is a
  // request, and any notifications it causes (publishDiagnostics).
  std::vector<std::string> receive(std::string_view body);
  // The answer to a frame that could not be read at all (`why`): a parse error without an id.
  std::string frame_error(std::string_view why) const;

  // After the `exit` notification: the server is done, with exit_code() (0 after `shutdown`).
  bool exited() const { return exited_; }
  int exit_code() const { return shut_down_ ? 0 : 1; }

  struct Document;

 private:
  std::vector<std::string> handle(std::string_view body);

  std::map<std::string, std::unique_ptr<Document>> documents_;  // by URI
  MotionReader motion_;
  bool initialized_ = false;
  bool shut_down_ = false;
  bool exited_ = false;
};

// A file:// URI's path (percent escapes decoded); any other URI as it is.
std::string uri_to_path(std::string_view uri);
// The file:// URI of an absolute path.
std::string path_to_uri(std::string_view path);

}  // namespace improv::lsp
