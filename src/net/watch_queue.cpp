#include "net/watch_queue.h"

#include <bit>
#include <utility>

namespace improv::net {

WatchQueue::WatchQueue(std::size_t capacity)
    : slots_(std::bit_ceil(capacity < 2 ? std::size_t{2} : capacity)), mask_(slots_.size() - 1) {}

std::optional<WatchEvent> WatchQueue::pop() {
  std::size_t head = head_.load(std::memory_order_relaxed);
  if (head == tail_.load(std::memory_order_acquire)) return std::nullopt;
  std::optional<WatchEvent> event(std::move(slots_[head & mask_]));
  head_.store(head + 1, std::memory_order_release);
  return event;
}

bool WatchQueue::try_push(WatchEvent& event) {
  std::size_t tail = tail_.load(std::memory_order_relaxed);
  if (tail - head_.load(std::memory_order_acquire) == slots_.size()) return false;
  slots_[tail & mask_] = std::move(event);
  tail_.store(tail + 1, std::memory_order_release);
  return true;
}

}  // namespace improv::net
