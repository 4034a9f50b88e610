#pragma once
// A thread of its own that runs the jobs handed to it, one at a time, in the order given: for
// the round trips a node makes off the stage's thread (settling a take, forwarding a
// directive), whose answers the jobs post back to the stage's thread themselves.
//
// The destructor lets the job under way finish and drops those still waiting.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>

namespace improv::net {

class Worker {
 public:
  // At most `capacity` jobs wait at once.
  explicit Worker(std::size_t capacity = std::numeric_limits<std::size_t>::max());
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // From any thread: false, and `job` not taken, when `capacity` jobs wait already.
  bool submit(std::function<void()> job);

 private:
  void run();

  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> waiting_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace improv::net
