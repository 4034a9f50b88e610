#pragma once
// Private to the net layer: a nats.c key-value entry, or a message of a bucket's stream, as an
// Entry.

#include <nats/nats.h>

#include <string_view>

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

// A message of the bucket's stream (a write, as an ordered consumer of the stream delivers it),
// its subject `prefix` and the key: the key is what follows the prefix, the revision is the
// message's sequence in the stream, and a `KV-Operation` header of DEL or PURGE says it erased.
inline Entry entry_of(natsMsg* message, std::string_view prefix) {
  Entry out;
  std::string_view subject = natsMsg_GetSubject(message);
  if (subject.starts_with(prefix)) subject.remove_prefix(prefix.size());
  out.key = subject;
  if (int length = natsMsg_GetDataLength(message); length > 0) {
    out.value.assign(natsMsg_GetData(message), static_cast<std::size_t>(length));
  }
  jsMsgMetaData* meta = nullptr;
  if (natsMsg_GetMetaData(&meta, message) == NATS_OK) {
    out.revision = meta->Sequence.Stream;
    jsMsgMetaData_Destroy(meta);
  }
  const char* operation = nullptr;
  if (natsMsgHeader_Get(message, "KV-Operation", &operation) == NATS_OK && operation != nullptr) {
    if (std::string_view(operation) == "DEL") out.operation = Operation::erase;
    if (std::string_view(operation) == "PURGE") out.operation = Operation::purge;
  }
  return out;
}

}  // namespace improv::net
