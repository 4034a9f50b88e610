#pragma once
// What a node sends to NATS, handed from the stage's thread (and nats.c's) to one writer thread
// of its own, so that a slow or absent server never holds up a step: key-value writes,
// publishes and replies, sent in the order handed over. Bounded: while `capacity` items wait,
// more are dropped and counted (the next write of the same key repairs a dropped one).
//
// A write that fails for want of a link (a time-out, no connection: the server or the link to
// it is down) is kept and tried again every kRetryWait, in order, with every write after it,
// until the link is back; publishes and replies go on meanwhile. At most `capacity` writes are
// kept so; past that the oldest is dropped and counted.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "net/connection.h"
#include "net/key_value.h"
#include "net/message.h"

namespace improv::net {

class Outbox {
 public:
  struct Put {
    std::string key, value;
  };
  struct Publish {
    std::string subject, data;
  };
  struct Reply {
    std::shared_ptr<const Message> to;
    std::string data;
  };
  using Item = std::variant<Put, Publish, Reply>;

  // `connection` and `bucket` must outlive the outbox.
  Outbox(Connection& connection, KeyValue& bucket, std::size_t capacity = 1 << 16);
  // Sends what still waits (for at most `kFinalDrain`; what is left then is dropped, and at most
  // one call still under way is waited for), then stops the writer.
  ~Outbox();
  Outbox(const Outbox&) = delete;
  Outbox& operator=(const Outbox&) = delete;

  static constexpr std::chrono::milliseconds kFinalDrain{3000};
  static constexpr std::chrono::milliseconds kRetryWait{250};

  // Hands every item of `batch` to the writer, and empties it; one lock for the batch.
  void send(std::vector<Item>& batch);
  void send(Item item);
  // Waits at most `timeout` until every item handed over has been sent (or failed): true when
  // they all have.
  bool drain(std::chrono::milliseconds timeout);

  std::uint64_t dropped() const { return dropped_; }  // refused: the outbox was full
  std::uint64_t failed() const { return failed_; }    // sent, and the server or link refused it
  std::optional<Error> last_error() const;

 private:
  void write();
  // The writer's: writes `item`; false when it failed for want of a link (to be tried again).
  bool put(const Put& item);
  // Tries again the writes kept in retry_, in order, up to the first that fails again.
  void retry();

  Connection& connection_;
  KeyValue& bucket_;
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, drained_;
  std::vector<Item> waiting_;
  std::deque<Put> retry_;      // the writer's: writes to try again once the link is back
  std::size_t in_flight_ = 0;  // taken by the writer, not yet sent
  bool stopping_ = false;
  std::optional<Error> last_error_;
  std::atomic<std::uint64_t> dropped_{0}, failed_{0};
  std::atomic<bool> abandon_{false};  // the final drain ran out: drop what is left
  std::thread writer_;
};

}  // namespace improv::net
