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
#include <variant>

#include "net/status.h"

// nats.c's handle types, declared as nats.h declares them, so this header needs no nats.h.
typedef struct __natsMsg natsMsg;
typedef struct __natsConnection natsConnection;

namespace improv::net {

struct ConnectionState;  // connection.cpp and key_value.cpp
struct SubscriptionState;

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

struct ConnectOptions {
  std::string url = "nats://127.0.0.1:4222";  // several may be given, separated by commas
  std::string name;                           // how the server lists this client (may be empty)
  Credentials credentials;
  std::chrono::milliseconds connect_timeout{2000};  // per attempt to reach a server
  // Reconnection: after losing the server, try again at most max_reconnects times in a row
  // (negative: for ever), first after reconnect_wait, then after twice as long each time up to
  // max_reconnect_wait, each wait up to a tenth longer at random (so that a crowd of nodes does
  // not come back in step). What is published meanwhile waits in a buffer (nats.c's 8 MB) and
  // goes out once reconnected.
  int max_reconnects = -1;
  std::chrono::milliseconds reconnect_wait{250};
  std::chrono::milliseconds max_reconnect_wait{5000};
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

// A received message. Owns its bytes; may be moved to another thread. respond() needs the
// Connection it came from to still be alive.
class Message {
 public:
  Message() = default;
  Message(Message&&) noexcept;
  Message& operator=(Message&&) noexcept;
  ~Message();

  std::string_view subject() const;
  std::string_view reply() const;  // empty when the sender expects no answer
  std::string_view data() const;   // the payload, any bytes
  // The first value of header `name`, if the message has it.
  std::optional<std::string_view> header(std::string_view name) const;
  // Publishes `data` to the reply subject; an error when there is none.
  Status respond(std::string_view data) const;

 private:
  friend struct SubscriptionState;
  friend struct ConnectionState;
  Message(natsMsg* message, natsConnection* connection);  // owns message, borrows connection
  natsMsg* message_ = nullptr;
  natsConnection* connection_ = nullptr;
};

// Interest in a subject, delivering to a handler until destroyed or unsubscribe()d. When either
// returns, the handler is not running and will not run again.
class Subscription {
 public:
  Subscription();
  Subscription(Subscription&&) noexcept;
  Subscription& operator=(Subscription&&) noexcept;
  ~Subscription();

  bool active() const;
  void unsubscribe();

 private:
  friend class Connection;
  explicit Subscription(std::unique_ptr<SubscriptionState> state);
  std::unique_ptr<SubscriptionState> state_;
};

class Connection {
 public:
  using MessageHandler = std::function<void(Message)>;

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
