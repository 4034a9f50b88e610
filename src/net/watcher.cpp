#include "net/watcher.h"

#include <nats/nats.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "net/entry_of.h"
#include "net/nats_error.h"

namespace improv::net {

struct Watcher::State {
  // What it pulls from: nats.c's watch, or an ordered consumer of the bucket's stream.
  kvWatcher* watch = nullptr;
  natsSubscription* subscription = nullptr;
  std::string prefix;  // the subscription's: its subjects' part before the key
  Callback callback;
  WatchQueue* queue = nullptr;
  std::atomic<bool> stopping{false};
  std::thread thread;

  // Hands `event` over; false when the watcher stopped while waiting for room in the queue.
  bool deliver(WatchEvent event) {
    if (callback) {
      callback(std::move(event));
      return true;
    }
    while (!queue->try_push(event)) {
      if (stopping) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
  }

  // Waits at most `timeout_ms` for the next write: NATS_OK with it in `entry`, or NATS_OK with
  // none (nats.c's marker after a watch's initial values), or the status that ended the wait.
  natsStatus pull(std::optional<Entry>& entry, int64_t timeout_ms) {
    if (watch != nullptr) {
      kvEntry* next = nullptr;
      natsStatus status = kvWatcher_Next(&next, watch, timeout_ms);
      if (next != nullptr) {
        entry = entry_of(next);
        kvEntry_Destroy(next);
      }
      return status;
    }
    natsMsg* next = nullptr;
    natsStatus status = natsSubscription_NextMsg(&next, subscription, timeout_ms);
    if (next != nullptr) {
      entry = entry_of(next, prefix);
      natsMsg_Destroy(next);
    }
    return status;
  }

  void run() {
    bool initial_done = false;
    while (!stopping) {
      std::optional<Entry> entry;
      // Stopping wakes this at once; the bound only keeps a lost wake-up from mattering.
      natsStatus status = pull(entry, 1000);
      if (stopping) return;
      // A slow consumer lost messages from nats.c's queue and says so once; the ordered
      // consumer underneath starts again from the last sequence delivered: go on.
      if (status == NATS_TIMEOUT || status == NATS_SLOW_CONSUMER) continue;
      if (status != NATS_OK) {
        deliver(WatchEnded{error_from(status, "the key-value watch stopped")});
        return;
      }
      if (!entry) {
        // nats.c's marker after the initial values (the very first result, for an empty bucket).
        if (!initial_done && !deliver(InitialValuesDone{})) return;
        initial_done = true;
        continue;
      }
      if (!deliver(std::move(*entry))) return;
    }
  }

  ~State() {
    stopping = true;
    if (watch != nullptr) kvWatcher_Stop(watch);
    if (subscription != nullptr) natsSubscription_Unsubscribe(subscription);
    if (thread.joinable()) thread.join();
    if (watch != nullptr) kvWatcher_Destroy(watch);
    if (subscription != nullptr) natsSubscription_Destroy(subscription);
  }
};

Watcher::Watcher(kvWatcher* watch, Callback callback, WatchQueue* queue)
    : state_(std::make_unique<State>()) {
  state_->watch = watch;
  start(std::move(callback), queue);
}

Watcher::Watcher(natsSubscription* subscription, std::string prefix, Callback callback,
                 WatchQueue* queue)
    : state_(std::make_unique<State>()) {
  state_->subscription = subscription;
  state_->prefix = std::move(prefix);
  start(std::move(callback), queue);
}

void Watcher::start(Callback callback, WatchQueue* queue) {
  state_->callback = std::move(callback);
  state_->queue = queue;
  State* running = state_.get();
  state_->thread = std::thread([running] { running->run(); });
}

Watcher::~Watcher() = default;

}  // namespace improv::net
