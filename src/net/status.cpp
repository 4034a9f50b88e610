#include "net/status.h"

namespace improv::net {

const char* to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::timeout:
      return "timeout";
    case ErrorKind::not_found:
      return "not found";
    case ErrorKind::not_permitted:
      return "not permitted";
    case ErrorKind::conflict:
      return "conflict";
    case ErrorKind::no_responders:
      return "no responders";
    case ErrorKind::connection:
      return "connection";
    case ErrorKind::invalid:
      return "invalid";
    case ErrorKind::other:
      break;
  }
  return "error";
}

std::string describe(const Error& error) {
  return std::string(to_string(error.kind)) + ": " + error.text;
}

}  // namespace improv::net
