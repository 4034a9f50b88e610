#pragma once
// A JetStream key-value bucket (nats.c underneath, never seen here): get, put, create, update
// (compare-and-set on the revision), erase, and a Watcher that follows every change.
//
// Threads. A KeyValue may be used from any thread. Its calls block for a round trip to the
// server (at most BucketOptions::timeout). A Watcher (net/watcher.h) runs a thread of its own.
//
// Errors. Expected failures are values (net/status.h): not_found for an absent or deleted key,
// conflict for a create that finds the key or an update whose revision is not the latest,
// invalid for a key outside nats' rules, timeout, connection. A write the server refuses to
// this user (the key's subject is denied) fails within a round trip as not_permitted with the
// server's words: writes go through the Connection's own requests, which hear of the refusal.
// A refused get ends at the time-out, and is then not_permitted too.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "net/connection.h"
#include "net/status.h"
#include "net/watch_event.h"
#include "net/watch_queue.h"
#include "net/watcher.h"

namespace improv::net {

enum class Storage { file, memory };

struct BucketOptions {
  std::string name;                  // A-Z a-z 0-9 _ - only; the stream is KV_<name>
  std::chrono::milliseconds ttl{0};  // how long a value lives after its last write; 0: for ever
  Storage storage = Storage::file;
  int history = 1;   // values kept per key (1–64); 1: the latest only
  int replicas = 1;  // copies in a cluster (1–5)
  // The JetStream domain of the server that holds the bucket, when it is not the one this
  // connection reaches (a hub, seen from a leaf server without JetStream): "" for that one's.
  std::string domain;
  // How long each call waits for JetStream's answer.
  std::chrono::milliseconds timeout{2000};
};

class KeyValue {
 public:
  // Binds to the bucket `options.name`, creating it with `options` if it does not exist yet (an
  // existing bucket keeps its own configuration). The connection must outlive the KeyValue.
  static Result<KeyValue> open(Connection& connection, const BucketOptions& options);

  KeyValue(KeyValue&&) noexcept;
  KeyValue& operator=(KeyValue&&) noexcept;
  ~KeyValue();

  const std::string& bucket() const;

  // The key's latest value; not_found when it has none or was deleted.
  Result<Entry> get(std::string_view key);
  // Writes the key, whatever it held: the new revision.
  Result<std::uint64_t> put(std::string_view key, std::string_view value);
  // Writes the key only if it has no value (never written, or deleted): the new revision, or
  // conflict.
  Result<std::uint64_t> create(std::string_view key, std::string_view value);
  // Writes the key only if its latest revision is `last_revision`: the new revision, or conflict.
  Result<std::uint64_t> update(std::string_view key, std::string_view value,
                               std::uint64_t last_revision);
  // Deletes the key's value (a delete marker, which watchers see as Operation::erase).
  Status erase(std::string_view key);

  // Watches `keys` (a key, or a pattern with `*` and `>`; ">" is every key), handing events to
  // `callback` on the watcher's thread, or into `queue`, which must outlive the Watcher. The
  // KeyValue and its connection must outlive the Watcher too.
  Result<std::unique_ptr<Watcher>> watch(std::string_view keys, Watcher::Callback callback);
  Result<std::unique_ptr<Watcher>> watch(std::string_view keys, WatchQueue& queue);
  // Watches `keys` from revision `revision` on: every write the bucket still holds from it (up
  // to `history` a key, the oldest dropped past that), each once and in revision order, then
  // every change as it is written; no InitialValuesDone. How a watch that stopped goes on from
  // the last revision it delivered, missing none of the writes made meanwhile.
  Result<std::unique_ptr<Watcher>> watch_from(std::uint64_t revision, std::string_view keys,
                                              WatchQueue& queue);

 private:
  struct State;
  explicit KeyValue(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace improv::net
