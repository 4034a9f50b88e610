#pragma once
// What a key-value bucket's Watcher reports: an entry, the end of the initial values, or the end
// of the watch.

#include <cstdint>
#include <string>
#include <variant>

#include "net/status.h"

namespace improv::net {

// What a write did to a key.
enum class Operation { put, erase, purge };

// One key's value at one revision. A deleted or purged key has an empty value.
struct Entry {
  std::string key;
  std::string value;           // any bytes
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

}  // namespace improv::net
