#pragma once
// A JetStream key-value bucket (nats.c underneath, never seen here): get, put, create, update
// (compare-and-set on the revision), erase, and a Watcher that follows every change.
//
// Threads. A KeyValue may be used from any thread. Its calls block for a round trip to the
// server (at most BucketOptions::timeout). A Watcher runs one thread of its own and calls its
// callback there, one event at a time, in revision order; whoever needs the events on another
// thread (the stage, on its step) hands them over itself.
//
// Errors. Expected failures are values (net/status.h): not_found for an absent or deleted key,
// conflict for a create that finds the key or an update whose revision is not the latest,
// timeout, connection. JetStream answers a write with an acknowledgement the client waits for;
// when the server refuses the key's subject to this user the wait ends only at the time-out, and
// the error is then not_permitted with the server's words (recorded by the Connection), not a
// time-out.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <variant>

#include "net/connection.h"
#include "net/status.h"

namespace improv::net {

enum class Storage { file, memory };

struct BucketOptions {
  std::string name;  // A-Z a-z 0-9 _ - only; the stream is KV_<name>
  std::chrono::milliseconds ttl{0};  // how long a value lives after its last write; 0: for ever
  Storage storage = Storage::file;
  int history = 1;   // values kept per key (1–64); 1: the latest only
  int replicas = 1;  // copies in a cluster (1–5)
  // How long each call waits for JetStream's answer.
  std::chrono::milliseconds timeout{2000};
};

// What a write did to a key.
enum class Operation { put, erase, purge };

// One key's value at one revision. A deleted or purged key has an empty value.
struct Entry {
  std::string key;
  std::string value;          // any bytes
  std::uint64_t revision = 0;  // the bucket's sequence number of this write (from 1)
  Operation operation = Operation::put;
};

// The watch has delivered every value the bucket held when it started (none, for an empty
// bucket); what follows are live changes.
struct InitialValuesDone {};
// The watch failed and has stopped (its connection closed for good, say); no event follows.
struct WatchEnded {
  Error error;
};
using WatchEvent = std::variant<Entry, InitialValuesDone, WatchEnded>;

// Follows the keys of a bucket: first the latest value of each key that has one, then
// InitialValuesDone once, then every change as it is written. Runs one thread, which calls the
// callback; the destructor stops the watch and joins the thread, and after it returns the
// callback is not running and will not run again. Never destroy a Watcher from its own callback.
class Watcher {
 public:
  using Callback = std::function<void(WatchEvent)>;
  ~Watcher();
  Watcher(const Watcher&) = delete;
  Watcher& operator=(const Watcher&) = delete;

 private:
  friend class KeyValue;
  struct State;
  explicit Watcher(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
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

  // Watches `keys` (a key, or a pattern with `*` and `>`; ">" is every key). The KeyValue and its
  // connection must outlive the Watcher.
  Result<std::unique_ptr<Watcher>> watch(std::string_view keys, Watcher::Callback callback);

 private:
  struct State;
  explicit KeyValue(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace improv::net
