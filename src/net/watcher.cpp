#include "net/watcher.h"

#include <nats/nats.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <utility>

#include "net/entry_of.h"
#include "net/nats_error.h"

namespace improv::net {

struct Watcher::State {
  kvWatcher* watch = nullptr;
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

  void run() {
    bool initial_done = false;
    while (!stopping) {
      kvEntry* entry = nullptr;
      // kvWatcher_Stop wakes this at once; the bound only keeps a lost wake-up from mattering.
      natsStatus status = kvWatcher_Next(&entry, watch, 1000);
      if (stopping) {
        if (entry != nullptr) kvEntry_Destroy(entry);
        return;
      }
      if (status == NATS_TIMEOUT) continue;
      if (status != NATS_OK) {
        deliver(WatchEnded{error_from(status, "the key-value watch stopped")});
        return;
      }
      if (entry == nullptr) {
        // nats.c's marker after the initial values (the very first result, for an empty bucket).
        if (!initial_done && !deliver(InitialValuesDone{})) return;
        initial_done = true;
        continue;
      }
      Entry update = entry_of(entry);
      kvEntry_Destroy(entry);
      if (!deliver(std::move(update))) return;
    }
  }

  ~State() {
    stopping = true;
    kvWatcher_Stop(watch);
    if (thread.joinable()) thread.join();
    kvWatcher_Destroy(watch);
  }
};

Watcher::Watcher(kvWatcher* watch, Callback callback, WatchQueue* queue)
    : state_(std::make_unique<State>()) {
  state_->watch = watch;
  state_->callback = std::move(callback);
  state_->queue = queue;
  State* running = state_.get();
  state_->thread = std::thread([running] { running->run(); });
}

Watcher::~Watcher() = default;

}  // namespace improv::net
