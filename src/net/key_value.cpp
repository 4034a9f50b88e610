#include "net/key_value.h"

#include <nats/nats.h>

#include <atomic>
#include <string>
#include <thread>
#include <utility>

#include "net/connection_state.h"
#include "net/nats_error.h"

namespace improv::net {
namespace {

Entry entry_of(kvEntry* entry) {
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

}  // namespace

// --- Watcher ---------------------------------------------------------------------------------

struct Watcher::State {
  kvWatcher* watcher = nullptr;
  Callback callback;
  std::atomic<bool> stopping{false};
  std::thread thread;

  void run() {
    bool initial_done = false;
    while (!stopping) {
      kvEntry* entry = nullptr;
      // kvWatcher_Stop wakes this at once; the bound only keeps a lost wake-up from mattering.
      natsStatus status = kvWatcher_Next(&entry, watcher, 1000);
      if (stopping) {
        if (entry != nullptr) kvEntry_Destroy(entry);
        break;
      }
      if (status == NATS_TIMEOUT) continue;
      if (status != NATS_OK) {
        callback(WatchEnded{error_from(status, "the key-value watch stopped")});
        break;
      }
      if (entry == nullptr) {
        // nats.c's marker after the initial values (first of all for an empty bucket).
        if (!initial_done) {
          initial_done = true;
          callback(InitialValuesDone{});
        }
        continue;
      }
      Entry update = entry_of(entry);
      kvEntry_Destroy(entry);
      callback(std::move(update));
    }
  }

  ~State() {
    stopping = true;
    if (watcher != nullptr) kvWatcher_Stop(watcher);
    if (thread.joinable()) thread.join();
    if (watcher != nullptr) kvWatcher_Destroy(watcher);
  }
};

Watcher::Watcher(std::unique_ptr<State> state) : state_(std::move(state)) {}
Watcher::~Watcher() = default;

// --- KeyValue --------------------------------------------------------------------------------

struct KeyValue::State {
  ConnectionState* connection = nullptr;
  jsCtx* jet_stream = nullptr;
  kvStore* store = nullptr;
  std::string bucket;
  std::chrono::milliseconds timeout{0};

  ~State() {
    if (store != nullptr) kvStore_Destroy(store);
    if (jet_stream != nullptr) jsCtx_Destroy(jet_stream);
  }

  // The error of a call about `key` that returned `status`. JetStream's answer to a refused
  // write never comes, so the call ends in a time-out: when the server refused the key's subject
  // meanwhile, that refusal is the error.
  Error error(natsStatus status, std::string_view what, std::string_view key,
              std::uint64_t since) const {
    Error error = error_from(status, std::string(what) + " " + std::string(key) + " in " + bucket);
    if (error.kind == ErrorKind::timeout) {
      if (auto refused = connection->publish_refused_since(since, subject(key))) return *refused;
    }
    return error;
  }

  std::string subject(std::string_view key) const {
    return "$KV." + bucket + "." + std::string(key);
  }
};

Result<KeyValue> KeyValue::open(Connection& connection, const BucketOptions& options) {
  auto state = std::make_unique<State>();
  state->connection = connection.state_.get();
  state->bucket = options.name;
  state->timeout = options.timeout;

  jsOptions js_options;
  jsOptions_Init(&js_options);
  js_options.Wait = options.timeout.count();
  natsStatus status =
      natsConnection_JetStream(&state->jet_stream, state->connection->connection, &js_options);
  if (status != NATS_OK) return error_from(status, "cannot use JetStream");

  status = js_KeyValue(&state->store, state->jet_stream, options.name.c_str());
  if (status == NATS_OK) return KeyValue(std::move(state));
  Error bind_error = error_from(status, "cannot bind to the bucket " + options.name);
  if (bind_error.kind == ErrorKind::timeout || bind_error.kind == ErrorKind::connection ||
      bind_error.kind == ErrorKind::not_permitted) {
    return bind_error;
  }

  kvConfig config;
  kvConfig_Init(&config);
  config.Bucket = options.name.c_str();
  config.History = static_cast<uint8_t>(options.history);
  config.TTL = std::chrono::nanoseconds(options.ttl).count();  // the stream's MaxAge, in ns
  config.StorageType = options.storage == Storage::memory ? js_MemoryStorage : js_FileStorage;
  config.Replicas = options.replicas;
  status = js_CreateKeyValue(&state->store, state->jet_stream, &config);
  if (status == NATS_OK) return KeyValue(std::move(state));
  Error create_error = error_from(status, "cannot create the bucket " + options.name);
  // Another node may have created it in between.
  if (js_KeyValue(&state->store, state->jet_stream, options.name.c_str()) == NATS_OK) {
    return KeyValue(std::move(state));
  }
  return create_error;
}

KeyValue::KeyValue(std::unique_ptr<State> state) : state_(std::move(state)) {}
KeyValue::KeyValue(KeyValue&&) noexcept = default;
KeyValue& KeyValue::operator=(KeyValue&&) noexcept = default;
KeyValue::~KeyValue() = default;

const std::string& KeyValue::bucket() const { return state_->bucket; }

Result<Entry> KeyValue::get(std::string_view key) {
  std::string name(key);
  kvEntry* entry = nullptr;
  std::uint64_t since = state_->connection->error_count();
  natsStatus status = kvStore_Get(&entry, state_->store, name.c_str());
  if (status != NATS_OK) return state_->error(status, "cannot get", key, since);
  Entry out = entry_of(entry);
  kvEntry_Destroy(entry);
  return out;
}

Result<std::uint64_t> KeyValue::put(std::string_view key, std::string_view value) {
  std::string name(key);
  std::uint64_t revision = 0;
  std::uint64_t since = state_->connection->error_count();
  natsStatus status = kvStore_Put(&revision, state_->store, name.c_str(), value.data(),
                                  static_cast<int>(value.size()));
  if (status != NATS_OK) return state_->error(status, "cannot put", key, since);
  return revision;
}

Result<std::uint64_t> KeyValue::create(std::string_view key, std::string_view value) {
  std::string name(key);
  std::uint64_t revision = 0;
  std::uint64_t since = state_->connection->error_count();
  natsStatus status = kvStore_Create(&revision, state_->store, name.c_str(), value.data(),
                                     static_cast<int>(value.size()));
  if (status != NATS_OK) return state_->error(status, "cannot create", key, since);
  return revision;
}

Result<std::uint64_t> KeyValue::update(std::string_view key, std::string_view value,
                                       std::uint64_t last_revision) {
  std::string name(key);
  std::uint64_t revision = 0;
  std::uint64_t since = state_->connection->error_count();
  natsStatus status = kvStore_Update(&revision, state_->store, name.c_str(), value.data(),
                                     static_cast<int>(value.size()), last_revision);
  if (status != NATS_OK) return state_->error(status, "cannot update", key, since);
  return revision;
}

Status KeyValue::erase(std::string_view key) {
  std::string name(key);
  std::uint64_t since = state_->connection->error_count();
  natsStatus status = kvStore_Delete(state_->store, name.c_str());
  if (status != NATS_OK) return state_->error(status, "cannot delete", key, since);
  return {};
}

Result<std::unique_ptr<Watcher>> KeyValue::watch(std::string_view keys,
                                                 Watcher::Callback callback) {
  auto state = std::make_unique<Watcher::State>();
  state->callback = std::move(callback);
  std::string pattern(keys);
  natsStatus status = kvStore_Watch(&state->watcher, state_->store, pattern.c_str(), nullptr);
  if (status != NATS_OK) {
    return error_from(status, "cannot watch " + pattern + " in " + state_->bucket);
  }
  Watcher::State* running = state.get();
  state->thread = std::thread([running] { running->run(); });
  return std::unique_ptr<Watcher>(new Watcher(std::move(state)));
}

}  // namespace improv::net
