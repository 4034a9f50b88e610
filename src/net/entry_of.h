#pragma once
// Private to the net layer: a nats.c key-value entry as an Entry.

#include <nats/nats.h>

#include "net/watch_event.h"

namespace improv::net {

inline Entry entry_of(kvEntry* entry) {
  Entry out;
  const char* key = kvEntry_Key(entry);
  out.key = key != nullptr ? key : "";
  const void* value = kvEntry_Value(entry);
  int length = kvEntry_ValueLen(entry);
  if (value != nullptr && length > 0) {
    out.value.assign(static_cast<const char*>(value), static_cast<std::size_t>(length));
  }
  out.revision = kvEntry_Revision(entry);
  switch (kvEntry_Operation(entry)) {
    case kvOp_Delete:
      out.operation = Operation::erase;
      break;
    case kvOp_Purge:
      out.operation = Operation::purge;
      break;
    default:
      out.operation = Operation::put;
      break;
  }
  return out;
}

}  // namespace improv::net
