#pragma once
// A message received from a NATS server (nats.c's natsMsg underneath, never seen here).

#include <functional>
#include <optional>
#include <string_view>

#include "net/status.h"

// nats.c's handle types, declared as nats.h declares them, so this header needs no nats.h.
typedef struct __natsMsg natsMsg;
typedef struct __natsConnection natsConnection;

namespace improv::net {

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
  friend struct ConnectionState;  // tells a no-responders status from a reply
  Message(natsMsg* message, natsConnection* connection);  // owns message, borrows connection
  natsMsg* message_ = nullptr;
  natsConnection* connection_ = nullptr;
};

// What a subscription calls with each message it receives.
using MessageHandler = std::function<void(Message)>;

}  // namespace improv::net
