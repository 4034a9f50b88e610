#pragma once
// Interest in a subject on a Connection (Connection::subscribe makes one).

#include <memory>

namespace improv::net {

struct SubscriptionState;  // subscription_state.h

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

}  // namespace improv::net
