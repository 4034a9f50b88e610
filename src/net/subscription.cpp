#include "net/subscription.h"

#include <nats/nats.h>

#include <string>
#include <utility>

#include "net/nats_error.h"
#include "net/subscription_state.h"

namespace improv::net {
namespace {

// The subscription whose handler this thread is running, so that stop() from inside the handler
// does not wait for itself.
thread_local SubscriptionState* delivering = nullptr;

}  // namespace

void SubscriptionState::on_message(natsConnection* connection, natsSubscription*, natsMsg* message,
                                   void* closure) {
  auto* state = static_cast<SubscriptionState*>(closure);
  delivering = state;
  state->handler(Message(message, connection));
  delivering = nullptr;
}

void SubscriptionState::on_complete(void* closure) {
  auto* state = static_cast<SubscriptionState*>(closure);
  std::lock_guard lock(state->mutex);
  state->complete = true;
  state->completed.notify_all();
}

bool SubscriptionState::stop() {
  if (subscription == nullptr) return true;
  natsSubscription_Unsubscribe(subscription);
  bool done = true;
  if (delivering != this) {
    std::unique_lock lock(mutex);
    done = completed.wait_for(lock, kLastCallbackWait, [&] { return complete; });
  }
  natsSubscription_Destroy(subscription);
  subscription = nullptr;
  return done;
}

Result<std::unique_ptr<SubscriptionState>> subscribe_state(natsConnection* connection,
                                                           std::string_view subject,
                                                           MessageHandler handler) {
  auto state = std::make_unique<SubscriptionState>();
  state->connection = connection;
  state->handler = std::move(handler);
  std::string name(subject);
  natsStatus status = natsConnection_Subscribe(&state->subscription, connection, name.c_str(),
                                               SubscriptionState::on_message, state.get());
  if (status != NATS_OK) return error_from(status, "cannot subscribe to " + name);
  if (natsSubscription_SetOnCompleteCB(state->subscription, SubscriptionState::on_complete,
                                       state.get()) != NATS_OK) {
    // Closed already (its connection closed in between): nothing is left to deliver.
    state->complete = true;
  }
  return state;
}

Subscription::Subscription() = default;
Subscription::Subscription(std::unique_ptr<SubscriptionState> state) : state_(std::move(state)) {}
Subscription::Subscription(Subscription&&) noexcept = default;

Subscription& Subscription::operator=(Subscription&& other) noexcept {
  if (this != &other) {
    unsubscribe();
    state_ = std::move(other.state_);
  }
  return *this;
}

Subscription::~Subscription() { unsubscribe(); }

bool Subscription::active() const {
  return state_ != nullptr && state_->subscription != nullptr &&
         natsSubscription_IsValid(state_->subscription);
}

void Subscription::unsubscribe() {
  if (state_ == nullptr) return;
  // When nats.c never said it was done, it might still call the handler: keep the state.
  if (!state_->stop()) (void)state_.release();
  state_.reset();
}

}  // namespace improv::net
