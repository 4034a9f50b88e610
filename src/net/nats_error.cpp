#include "net/nats_error.h"

namespace improv::net {

ErrorKind kind_of(natsStatus status) {
  switch (status) {
    case NATS_TIMEOUT:
      return ErrorKind::timeout;
    case NATS_NOT_FOUND:
      return ErrorKind::not_found;
    case NATS_NOT_PERMITTED:
    case NATS_CONNECTION_AUTH_FAILED:
      return ErrorKind::not_permitted;
    case NATS_NO_RESPONDERS:
      return ErrorKind::no_responders;
    case NATS_CONNECTION_CLOSED:
    case NATS_CONNECTION_DISCONNECTED:
    case NATS_NO_SERVER:
    case NATS_NOT_YET_CONNECTED:
    case NATS_STALE_CONNECTION:
    case NATS_IO_ERROR:
    case NATS_SECURE_CONNECTION_WANTED:
    case NATS_SECURE_CONNECTION_REQUIRED:
    case NATS_SSL_ERROR:  // a failed TLS handshake: the server's certificate is not trusted, say
    case NATS_DRAINING:
      return ErrorKind::connection;
    case NATS_INVALID_ARG:
    case NATS_INVALID_SUBJECT:
    case NATS_INVALID_TIMEOUT:
    case NATS_MAX_PAYLOAD:
      return ErrorKind::invalid;
    default:
      return ErrorKind::other;
  }
}

Error error_from(natsStatus status, std::string_view context) {
  natsStatus last = NATS_OK;
  const char* text = nats_GetLastError(&last);
  // The thread's last error may be older than this call, when the call failed without setting
  // one (an absent key, say): then only the status's own text is about it.
  std::string words = (last == status && text != nullptr && *text != '\0')
                          ? std::string(text)
                          : std::string(natsStatus_GetText(status));
  Error error{kind_of(status), static_cast<int>(status), {}};
  // JetStream's "wrong last sequence" (error 10071) is a lost compare-and-set.
  if (status == NATS_ERR && words.find("wrong last sequence") != std::string::npos) {
    error.kind = ErrorKind::conflict;
  }
  error.text = context.empty() ? std::move(words) : std::string(context) + ": " + words;
  return error;
}

bool refuses_publish(std::string_view text, std::string_view subject) {
  std::string quoted = "\"" + std::string(subject) + "\"";
  return text.find("Permissions Violation for Publish") != std::string_view::npos &&
         text.find(quoted) != std::string_view::npos;
}

}  // namespace improv::net
