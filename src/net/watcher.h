#pragma once
// Follows the keys of a key-value bucket (KeyValue::watch makes one): first the latest value of
// each key that has one, then InitialValuesDone once, then every change as it is written, in
// revision order. One that KeyValue::watch_from makes delivers instead every write the bucket
// still holds from a revision on, in revision order, then goes on with every change. A value
// overwritten before the watch has delivered it may be skipped when the bucket keeps no history
// (BucketOptions::history 1): the server has dropped it, but the latest value of every key always
// comes. nats.c's watch can only be pulled (kvWatcher_Next), so a Watcher runs one thread of its
// own that pulls and hands each event to a callback (called on that thread, one event at a time) or
// to a WatchQueue (which another thread drains without a lock). After the server comes back from a
// restart, the watch goes on from where it was.
//
// The destructor stops the watch and joins the thread; after it returns the callback is not
// running and will not run again. Never destroy a Watcher from its own callback.

#include <functional>
#include <memory>
#include <string>

#include "net/watch_event.h"
#include "net/watch_queue.h"

// nats.c's handle types, declared as nats.h declares them, so this header needs no nats.h.
typedef struct __kvWatcher kvWatcher;
typedef struct __natsSubscription natsSubscription;

namespace improv::net {

class Watcher {
 public:
  using Callback = std::function<void(WatchEvent)>;
  ~Watcher();
  Watcher(const Watcher&) = delete;
  Watcher& operator=(const Watcher&) = delete;

 private:
  friend class KeyValue;
  struct State;
  // Pulls from `watch` (owned from now on) on a new thread, handing events to `callback`, or to
  // `queue` when the callback is empty.
  Watcher(kvWatcher* watch, Callback callback, WatchQueue* queue);
  // The same, pulling the writes that `subscription` (owned from now on: an ordered consumer of
  // the bucket's stream) delivers; `prefix` is what their subjects hold before the key.
  Watcher(natsSubscription* subscription, std::string prefix, Callback callback, WatchQueue* queue);
  void start(Callback callback, WatchQueue* queue);  // the thread that pulls
  std::unique_ptr<State> state_;
};

}  // namespace improv::net
