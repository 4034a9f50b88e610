#pragma once
// How to reach a NATS server and who to be there: the options of Connection::connect.

#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <string_view>
#include <variant>

#include "net/status.h"

namespace improv::net {

// How a connection proves who it is. One of these kinds, or none.
struct UserPassword {
  std::string user, password;
};
struct Token {
  std::string token;
};
struct CredentialsFile {
  std::string path;  // a .creds file (user JWT and NKey seed), as `nsc` or `nats` write them
};
using Credentials = std::variant<std::monostate, UserPassword, Token, CredentialsFile>;

// TLS, for a server with a `tls` block (docs/DEPLOY.md, "Credentials and TLS"). The connection
// is TLS when a URL is tls:// or a file below is given (then a server without TLS is refused),
// and also, whatever the URL, when the server requires it (nats.c follows the server). The
// server's certificate must name the host of the URL and be signed by an authority the system
// trusts (OpenSSL's default verify paths: /etc/ssl/certs on Debian, or what the SSL_CERT_FILE and
// SSL_CERT_DIR environment variables name) or by one of ca_file: nats.c adds ca_file's to the
// system's, it does not replace them.
struct Tls {
  std::string ca_file;    // PEM certificates of more authorities to trust; "" for none
  std::string cert_file;  // this client's certificate (and chain), PEM, for a server that
                          // verifies clients; "" for none (then key_file is "" too)
  std::string key_file;   // cert_file's private key, PEM
};

// Whether `url` (one or several, separated by commas) names a server by tls://.
bool wants_tls(std::string_view url);

struct ConnectOptions {
  std::string url = "nats://127.0.0.1:4222";  // several may be given, separated by commas
  std::string name;                           // how the server lists this client (may be empty)
  Credentials credentials;
  Tls tls;
  std::chrono::milliseconds connect_timeout{2000};  // per attempt to reach a server
  // Reconnection: after losing the server, try again at most max_reconnects times in a row
  // (negative: for ever), first after reconnect_wait, then after twice as long each time up to
  // max_reconnect_wait, each wait up to a tenth longer at random (so that a crowd of nodes does
  // not come back in step). What is published meanwhile waits in a buffer (nats.c's 8 MB) and
  // goes out once reconnected.
  int max_reconnects = -1;
  std::chrono::milliseconds reconnect_wait{250};
  std::chrono::milliseconds max_reconnect_wait{5000};
  // The wait before reconnection attempt `attempt` (from 1), before its jitter.
  std::chrono::milliseconds backoff(int attempt) const {
    std::chrono::milliseconds wait = reconnect_wait;
    for (int i = 1; i < attempt && wait < max_reconnect_wait; ++i) wait *= 2;
    return std::min(wait, max_reconnect_wait);
  }
  // When no server answers at first, connect() returns a connection that keeps trying in the
  // background (on_connected tells when it succeeds) instead of an error.
  bool retry_on_failed_connect = false;

  // Asynchronous errors the server or nats.c reports: permission violations, slow consumers.
  std::function<void(const Error&)> on_error;
  std::function<void()> on_disconnected;  // the link is lost; reconnection starts
  std::function<void()> on_reconnected;   // the link is back (subscriptions are restored)
  std::function<void()> on_connected;     // a first connection made in the background (above)
  std::function<void()> on_closed;        // the connection is closed for good
};

}  // namespace improv::net
