#pragma once
// Errors as values for the net layer. Every call that can fail in an expected way (the server is
// gone, a key is absent, a revision is stale, the server refused a subject) returns a Status or a
// Result<T>; none throws. An Error keeps nats.c's own status code and words, and adds a kind the
// rest of Improv can branch on without knowing nats.c.

#include <string>
#include <utility>
#include <variant>

namespace improv::net {

// What went wrong, in terms a caller acts on.
enum class ErrorKind {
  timeout,        // no answer within the time given
  not_found,      // no such key (or it was deleted), bucket or stream
  not_permitted,  // the server refused this subject to this user (a permission violation)
  conflict,       // create: the key exists; update: the revision given is not the latest
  no_responders,  // a request to a subject nobody subscribes to
  connection,     // not connected (yet), reconnecting, closed, or no server could be reached
  invalid,        // a bad argument: an empty subject, a bucket name outside A-Za-z0-9_-
  other,          // anything else; the text says what
};

// The name of `kind` ("timeout", "not permitted", …), for messages.
const char* to_string(ErrorKind kind);

struct Error {
  ErrorKind kind = ErrorKind::other;
  int nats_status = 0;  // nats.c's natsStatus, 0 when the wrapper itself found the error
  std::string text;     // nats.c's or the server's words, e.g. `Permissions Violation for
                        // Publish to "improv.x.direct"`
};

// "KIND: TEXT", for logs and replies.
std::string describe(const Error& error);

// Success, or an Error.
class [[nodiscard]] Status {
 public:
  Status() = default;  // success
  Status(Error error) : error_(std::move(error)) {}

  bool ok() const { return std::holds_alternative<std::monostate>(error_); }
  explicit operator bool() const { return ok(); }
  // Only when !ok().
  const Error& error() const { return std::get<Error>(error_); }

 private:
  std::variant<std::monostate, Error> error_;
};

// A value, or an Error.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}
  Result(Error error) : value_(std::move(error)) {}

  bool ok() const { return std::holds_alternative<T>(value_); }
  explicit operator bool() const { return ok(); }
  // Only when ok().
  T& value() & { return std::get<T>(value_); }
  const T& value() const& { return std::get<T>(value_); }
  T&& value() && { return std::get<T>(std::move(value_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  // Only when !ok().
  const Error& error() const { return std::get<Error>(value_); }
  // The error as a Status (success when ok()).
  Status status() const { return ok() ? Status() : Status(error()); }

 private:
  std::variant<T, Error> value_;
};

}  // namespace improv::net
