#pragma once
// The hand-over from a Watcher's thread to one consumer (the stage, on its step): a bounded ring
// of events with one producer and one consumer. Neither side takes a lock; pop() never blocks
// and allocates nothing, so a step may drain it every frame. When the ring is full the watcher's
// thread waits for room (nothing is dropped: a consumer that falls behind slows only the watch).

#include <atomic>
#include <cstddef>
#include <new>
#include <optional>
#include <vector>

#include "net/watch_event.h"

namespace improv::net {

class WatchQueue {
 public:
  // Room for `capacity` events, rounded up to a power of two (at least 2).
  explicit WatchQueue(std::size_t capacity = 1024);
  WatchQueue(const WatchQueue&) = delete;
  WatchQueue& operator=(const WatchQueue&) = delete;

  // Consumer side (one thread): the oldest event, if any.
  std::optional<WatchEvent> pop();
  // Producer side (one thread): moves `event` in and true, or false when the ring is full (then
  // `event` is left as it was).
  bool try_push(WatchEvent& event);

 private:
  std::vector<WatchEvent> slots_;
  std::size_t mask_ = 0;
  // Each index on its own cache line, so that the two threads do not share one.
  alignas(64) std::atomic<std::size_t> head_{0};  // the next slot to pop; the consumer's
  alignas(64) std::atomic<std::size_t> tail_{0};  // the next slot to fill; the producer's
};

}  // namespace improv::net
