#pragma once
// Private to the net layer: what a Subscription holds, shared with the Connection (whose requests
// wait on one subscription of their own).

#include <nats/nats.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string_view>

#include "net/message.h"
#include "net/status.h"

namespace improv::net {

// How long a destructor waits for nats.c's last callback before giving up on it (and keeping the
// state it would call alive rather than risk a call into freed memory).
constexpr auto kLastCallbackWait = std::chrono::seconds(5);

struct SubscriptionState {
  natsConnection* connection = nullptr;
  natsSubscription* subscription = nullptr;
  MessageHandler handler;

  std::mutex mutex;
  std::condition_variable completed;
  bool complete = false;  // nats.c has delivered its last message to the handler

  // Unsubscribes and waits until the handler is done for good (unless called from the handler);
  // false when nats.c did not say so in time (the state must then outlive us).
  bool stop();

  // nats.c's callbacks; `closure` is the SubscriptionState.
  static void on_message(natsConnection*, natsSubscription*, natsMsg* message, void* closure);
  static void on_complete(void* closure);
};

// Subscribes `handler` to `subject` on `connection`.
Result<std::unique_ptr<SubscriptionState>> subscribe_state(natsConnection* connection,
                                                           std::string_view subject,
                                                           MessageHandler handler);

}  // namespace improv::net
