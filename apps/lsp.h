#pragma once
// improv lsp: the language server (src/lsp/) on standard input and output.

namespace improv::apps {

// Serves one editor until it sends `exit` or its input ends; the exit status (0 after a
// `shutdown` and `exit`).
int lsp();

}  // namespace improv::apps
