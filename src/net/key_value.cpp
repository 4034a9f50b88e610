#include "net/key_value.h"

#include <nats/nats.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>

#include "net/connection_state.h"
#include "net/entry_of.h"
#include "net/nats_error.h"

namespace improv::net {
namespace {

// JetStream's headers on a key's write (ADR-8, the key-value design).
constexpr const char* kExpectedRevision = "Nats-Expected-Last-Subject-Sequence";
constexpr const char* kOperation = "KV-Operation";
// JetStream's error code for a write whose expected revision is not the latest.
constexpr int kWrongLastSequence = 10071;

// A key as nats.c accepts one: `-/_=.A-Za-z0-9`, neither starting nor ending with a dot.
bool valid_key(std::string_view key) {
  if (key.empty() || key.front() == '.' || key.back() == '.') return false;
  for (char c : key) {
    bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!letter && std::string_view("-/_=.").find(c) == std::string_view::npos) return false;
  }
  return true;
}

// The revision in JetStream's acknowledgement of a write (`{"stream":…,"seq":N}`), or its error
// (`{"error":{"code":400,"err_code":10071,"description":"wrong last sequence: 3"}}`).
Result<std::uint64_t> revision_of(const std::string& ack, const std::string& context) {
  auto json = nlohmann::json::parse(ack, nullptr, false);
  if (json.is_discarded() || !json.is_object()) {
    return Error{ErrorKind::other, 0, context + ": JetStream answered `" + ack + "`"};
  }
  if (auto error = json.find("error"); error != json.end() && error->is_object()) {
    int code = error->value("err_code", 0);
    std::string words = error->value("description", std::string("unknown error"));
    return Error{code == kWrongLastSequence ? ErrorKind::conflict : ErrorKind::other, 0,
                 context + ": " + words};
  }
  std::uint64_t revision = json.value("seq", std::uint64_t{0});
  if (revision == 0) return Error{ErrorKind::other, 0, context + ": no revision in `" + ack + "`"};
  return revision;
}

}  // namespace

struct KeyValue::State {
  ConnectionState* connection = nullptr;
  jsCtx* jet_stream = nullptr;
  kvStore* store = nullptr;
  std::string bucket;
  std::string domain;  // the JetStream domain, "" for the server's own
  std::chrono::milliseconds timeout{0};

  ~State() {
    if (store != nullptr) kvStore_Destroy(store);
    if (jet_stream != nullptr) jsCtx_Destroy(jet_stream);
  }

  // The subject a write of `key` goes to: through the domain's API across a leaf link.
  std::string subject(std::string_view key) const {
    const std::string kv = "$KV." + bucket + "." + std::string(key);
    return domain.empty() ? kv : "$JS." + domain + ".API." + kv;
  }
  std::string context(std::string_view what, std::string_view key) const {
    return std::string(what) + " " + std::string(key) + " in " + bucket;
  }

  // The error of a nats.c call about `key` that returned `status`. JetStream's answer to a
  // refused request never comes, so the call ends in a time-out: when the server refused the
  // key's subject meanwhile, that refusal is the error.
  Error error(natsStatus status, std::string_view what, std::string_view key,
              std::uint64_t since) const {
    Error error = error_from(status, context(what, key));
    if (error.kind == ErrorKind::timeout) {
      if (auto refused = connection->publish_refused_since(since, subject(key))) return *refused;
    }
    return error;
  }

  // Publishes a write of `key` as a request, JetStream's acknowledgement its reply: the new
  // revision. Through the Connection's requests rather than nats.c's, so that a refusal ends the
  // wait at once.
  Result<std::uint64_t> write(std::string_view what, std::string_view key, std::string_view value,
                              const Headers& headers) {
    if (!valid_key(key)) {
      return Error{ErrorKind::invalid, 0, context(what, key) + ": not a valid key"};
    }
    auto ack = connection->request(subject(key), headers, value, timeout);
    if (!ack) {
      Error error = ack.error();
      error.text = context(what, key) + ": " + error.text;
      return error;
    }
    return revision_of(*ack, context(what, key));
  }

  // nats.c's watch of `keys`.
  Result<kvWatcher*> watch(std::string_view keys) {
    std::string pattern(keys);
    kvWatcher* watch = nullptr;
    natsStatus status = kvStore_Watch(&watch, store, pattern.c_str(), nullptr);
    if (status != NATS_OK) return error_from(status, "cannot watch " + pattern + " in " + bucket);
    return watch;
  }

  // An ordered consumer of the bucket's stream, delivering the writes of `keys` from sequence
  // `revision` on.
  Result<natsSubscription*> subscribe_from(std::uint64_t revision, std::string_view keys) {
    const std::string stream = "KV_" + bucket, filter = "$KV." + bucket + "." + std::string(keys);
    jsSubOptions options;
    jsSubOptions_Init(&options);
    options.Stream = stream.c_str();
    options.Ordered = true;
    options.Config.DeliverPolicy = js_DeliverByStartSequence;
    options.Config.OptStartSeq = std::max<std::uint64_t>(revision, 1);
    natsSubscription* subscription = nullptr;
    natsStatus status =
        js_SubscribeSync(&subscription, jet_stream, filter.c_str(), nullptr, &options, nullptr);
    if (status != NATS_OK) {
      return error_from(status,
                        "cannot watch " + filter + " from revision " + std::to_string(revision));
    }
    return subscription;
  }

  // The revision of the key's delete or purge marker, when that is its latest write.
  std::optional<std::uint64_t> erased_revision(std::string_view key) {
    natsMsg* last = nullptr;
    std::string stream = "KV_" + bucket;
    if (js_GetLastMsg(&last, jet_stream, stream.c_str(), subject(key).c_str(), nullptr, nullptr) !=
        NATS_OK) {
      return std::nullopt;
    }
    const char* operation = nullptr;
    std::optional<std::uint64_t> revision;
    if (natsMsgHeader_Get(last, kOperation, &operation) == NATS_OK && operation != nullptr &&
        (std::string_view(operation) == "DEL" || std::string_view(operation) == "PURGE")) {
      revision = natsMsg_GetSequence(last);
    }
    natsMsg_Destroy(last);
    return revision;
  }
};

Result<KeyValue> KeyValue::open(Connection& connection, const BucketOptions& options) {
  auto state = std::make_unique<State>();
  state->connection = connection.state_.get();
  state->bucket = options.name;
  state->timeout = options.timeout;
  state->domain = options.domain;

  jsOptions js_options;
  jsOptions_Init(&js_options);
  js_options.Wait = options.timeout.count();
  if (!state->domain.empty()) js_options.Domain = state->domain.c_str();
  natsStatus status =
      natsConnection_JetStream(&state->jet_stream, state->connection->connection, &js_options);
  if (status != NATS_OK) return error_from(status, "cannot use JetStream");

  std::uint64_t since = state->connection->error_count();
  status = js_KeyValue(&state->store, state->jet_stream, options.name.c_str());
  if (status == NATS_OK) return KeyValue(std::move(state));
  Error bind_error = error_from(status, "cannot bind to the bucket " + options.name);
  if (bind_error.kind == ErrorKind::timeout) {
    // Refused to this user (by its permissions, or for want of the domain's): no answer comes.
    const std::string info = "$JS." + (state->domain.empty() ? "" : state->domain + ".") +
                             "API.STREAM.INFO.KV_" + options.name;
    if (auto refused = state->connection->publish_refused_since(since, info)) {
      bind_error = *refused;
      bind_error.text = "cannot bind to the bucket " + options.name + ": " + refused->text;
    }
  }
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
  return state_->write("cannot put", key, value, {});
}

Result<std::uint64_t> KeyValue::create(std::string_view key, std::string_view value) {
  auto created = state_->write("cannot create", key, value, {{kExpectedRevision, "0"}});
  if (created || created.error().kind != ErrorKind::conflict) return created;
  // A deleted key has no value either, though its delete marker is its latest revision.
  if (auto erased = state_->erased_revision(key)) {
    return state_->write("cannot create", key, value,
                         {{kExpectedRevision, std::to_string(*erased)}});
  }
  return created;
}

Result<std::uint64_t> KeyValue::update(std::string_view key, std::string_view value,
                                       std::uint64_t last_revision) {
  return state_->write("cannot update", key, value,
                       {{kExpectedRevision, std::to_string(last_revision)}});
}

Status KeyValue::erase(std::string_view key) {
  return state_->write("cannot delete", key, {}, {{kOperation, "DEL"}}).status();
}

Result<std::unique_ptr<Watcher>> KeyValue::watch(std::string_view keys,
                                                 Watcher::Callback callback) {
  auto watch = state_->watch(keys);
  if (!watch) return watch.error();
  return std::unique_ptr<Watcher>(new Watcher(*watch, std::move(callback), nullptr));
}

Result<std::unique_ptr<Watcher>> KeyValue::watch(std::string_view keys, WatchQueue& queue) {
  auto watch = state_->watch(keys);
  if (!watch) return watch.error();
  return std::unique_ptr<Watcher>(new Watcher(*watch, nullptr, &queue));
}

Result<std::unique_ptr<Watcher>> KeyValue::watch_from(std::uint64_t revision, std::string_view keys,
                                                      WatchQueue& queue) {
  auto subscription = state_->subscribe_from(revision, keys);
  if (!subscription) return subscription.error();
  return std::unique_ptr<Watcher>(
      new Watcher(*subscription, "$KV." + state_->bucket + ".", nullptr, &queue));
}

}  // namespace improv::net
