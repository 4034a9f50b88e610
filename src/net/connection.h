#pragma once
// A connection to a NATS server (nats.c underneath, never seen here): publish, request, subscribe,
// flush, and reconnection after the server or the link goes away.
//
// Threads. nats.c runs its own threads, and every callback runs on one of them, never on the
// caller's: a subscription's handler on that subscription's delivery thread (one message at a
// time, in order); on_error, on_disconnected, on_reconnected, on_connected and on_closed on
// nats.c's callback thread. A callback must not block for long and must not destroy the object
// it belongs to (a Subscription from its own handler, the Connection from one of its callbacks).
// Every method may be called from any thread.
//
// Errors. Expected failures are values (net/status.h). NATS reports a refused subject only
// asynchronously (`-ERR 'Permissions Violation …'`): the connection records it, passes it to
// on_error, and wakes any request to that subject at once, so a denied request fails with
// ErrorKind::not_permitted and the server's words within a round trip, not as a time-out. A plain
// publish() cannot know; publish_confirmed() waits for the server to have read it and reports
// such a refusal.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "net/connect_options.h"
#include "net/message.h"
#include "net/status.h"
#include "net/subscription.h"

namespace improv::net {

struct ConnectionState;  // connection_state.h

class Connection {
 public:
  // Connects (SendAsap on: each publish goes out at once, no batching). An error when no server
  // answers (unless retry_on_failed_connect) or the credentials are refused.
  static Result<Connection> connect(ConnectOptions options);

  Connection(Connection&&) noexcept;
  Connection& operator=(Connection&&) noexcept;
  // Closes the connection and waits (at most a few seconds) until nats.c has made its last
  // callback, so no callback outlives it.
  ~Connection();

  // Sends `data` to `subject`; success means it was handed to nats.c (buffered while
  // reconnecting), not that the server accepted it.
  Status publish(std::string_view subject, std::string_view data);
  // Sends and waits until the server has read it (a round trip): not_permitted, with the server's
  // words, when the server refused the subject to this user; timeout after `timeout`.
  Status publish_confirmed(std::string_view subject, std::string_view data,
                           std::chrono::milliseconds timeout = std::chrono::seconds(2));
  // Sends `data` to `subject` and waits for one reply, at most `timeout`: the reply's payload, or
  // timeout, no_responders (nobody subscribes), not_permitted (refused, reported within a round
  // trip), connection.
  Result<std::string> request(std::string_view subject, std::string_view data,
                              std::chrono::milliseconds timeout);
  // Delivers every message on `subject` (wildcards `*` and `>` allowed) to `handler`, on the
  // subscription's own thread. A refused subscription is reported through on_error.
  Result<Subscription> subscribe(std::string_view subject, MessageHandler handler);
  // Waits until the server has read everything sent so far.
  Status flush(std::chrono::milliseconds timeout = std::chrono::seconds(2));

  bool connected() const;
  // The URL of the server it is connected to; empty while not connected.
  std::string connected_url() const;
  // The latest asynchronous error (a permission violation, a slow consumer), if any.
  std::optional<Error> last_async_error() const;

 private:
  friend class KeyValue;
  explicit Connection(std::unique_ptr<ConnectionState> state);
  std::unique_ptr<ConnectionState> state_;
};

}  // namespace improv::net
