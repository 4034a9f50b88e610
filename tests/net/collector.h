#pragma once
// What callbacks on other threads deliver, kept for a test to wait on: a thread-safe list with a
// bounded wait.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <vector>

namespace improv::net::testing {

template <typename T>
class Collector {
 public:
  void add(T item) {
    std::lock_guard lock(mutex_);
    items_.push_back(std::move(item));
    changed_.notify_all();
  }

  // Waits until there are at least `count` items, at most `bound`; whether there are.
  bool wait_for(std::size_t count, std::chrono::milliseconds bound = std::chrono::seconds(5)) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, bound, [&] { return items_.size() >= count; });
  }

  // Waits until an item satisfies `match`, at most `bound`; whether one does.
  bool wait_until(const std::function<bool(const T&)>& match,
                  std::chrono::milliseconds bound = std::chrono::seconds(5)) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, bound, [&] {
      for (const T& item : items_) {
        if (match(item)) return true;
      }
      return false;
    });
  }

  std::vector<T> items() const {
    std::lock_guard lock(mutex_);
    return items_;
  }

  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return items_.size();
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<T> items_;
};

}  // namespace improv::net::testing
