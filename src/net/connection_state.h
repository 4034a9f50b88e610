#pragma once
// Private to the net layer: what a Connection holds, shared with the key-value bucket (which
// needs the natsConnection, the requests and the record of refused subjects).

#include <nats/nats.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "net/connection.h"
#include "net/status.h"
#include "net/subscription_state.h"

namespace improv::net {

// A message's headers, name and value, in the order sent.
using Headers = std::vector<std::pair<std::string, std::string>>;

struct ConnectionState {
  ConnectOptions options;
  natsConnection* connection = nullptr;
  // Set when the Connection starts closing: no user callback runs after that.
  std::atomic<bool> closing{false};

  // Guards everything below; `changed` wakes requests and the destructor.
  mutable std::mutex mutex;
  std::condition_variable changed;
  bool closed = false;  // nats.c's closed callback has run (its last callback)
  // The latest asynchronous errors (at most kKeptErrors), each with its number (from 1).
  static constexpr std::size_t kKeptErrors = 64;
  std::deque<std::pair<std::uint64_t, Error>> async_errors;
  std::uint64_t async_error_count = 0;

  // Requests share one subscription to INBOX_PREFIX.*; each waits for INBOX_PREFIX.TOKEN.
  struct Pending {
    std::string subject;
    std::optional<Result<std::string>> outcome;
  };
  std::string inbox_prefix;
  std::unique_ptr<SubscriptionState> responses;
  std::uint64_t next_token = 0;
  std::map<std::uint64_t, Pending*> pending;
  std::mutex responses_mutex;  // creating `responses`, once

  // The server's refusal of a publish to `subject` reported since error number `since`, if any:
  // from the errors recorded, or from nats.c's own last error, which nats.c sets on its reading
  // thread before it hands the error to the callback thread.
  std::optional<Error> publish_refused_since(std::uint64_t since, std::string_view subject) const;
  std::uint64_t error_count() const;

  // Creates the shared response subscription if there is none yet.
  Status ensure_responses();
  // Sends `data` with `headers` to `subject` and waits for one reply, at most `timeout`: what
  // Connection::request promises (the key-value bucket's writes come this way too, so that a
  // refused one fails at once).
  Result<std::string> request(std::string_view subject, const Headers& headers,
                              std::string_view data, std::chrono::milliseconds timeout);
  // Closes the connection, waiting a bounded time for nats.c's last callback; false when it did
  // not come (the state must then outlive us: nats.c may still call it).
  bool close();

  // nats.c's callbacks; `closure` is the ConnectionState.
  static void on_error(natsConnection*, natsSubscription*, natsStatus status, void* closure);
  static void on_disconnected(natsConnection*, void* closure);
  static void on_reconnected(natsConnection*, void* closure);
  static void on_connected(natsConnection*, void* closure);
  static void on_closed(natsConnection*, void* closure);
  // The wait before reconnection attempt `attempts` (from 1), in milliseconds.
  static int64_t reconnect_delay(natsConnection*, int attempts, void* closure);
  std::minstd_rand jitter{std::random_device{}()};  // used on nats.c's reconnecting thread only
};

}  // namespace improv::net
