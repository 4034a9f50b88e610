#include "net/holders.h"

#include <nlohmann/json.hpp>

namespace improv::net {

bool take_holder(KeyValue& bucket, const std::string& key, const std::string& value,
                 std::string_view holder) {
  // A compare-and-set loops only while others write the key between its read and its write.
  for (int attempt = 0; attempt < 16; ++attempt) {
    Result<Entry> now = bucket.get(key);
    Result<std::uint64_t> written = Error{};
    if (!now) {
      if (now.error().kind != ErrorKind::not_found) return false;  // no bucket: no tray
      written = bucket.create(key, value);
    } else {
      const nlohmann::json doc = nlohmann::json::parse(now->value, nullptr, false);
      auto held = doc.is_object() ? doc.find("holder") : doc.end();
      if (held != doc.end() && held->is_string())
        return held->get_ref<const std::string&>() == holder;
      written = bucket.update(key, value, now->revision);
    }
    if (written) return true;
    if (written.error().kind != ErrorKind::conflict) return false;
  }
  return false;
}

Holders::Holders(world::LiveStage& live, KeyValue& bucket, std::string node)
    : live_(live), bucket_(bucket), keys_(live.scene()) {
  keys_.set_node(std::move(node));
  live.stage().arbitrate_with(this);
  live.plug(this);
  thread_ = std::thread([this] { run(); });
}

Holders::~Holders() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
  live_.stage().arbitrate_with(nullptr);
}

void Holders::requested(world::Stage& stage, std::span<const world::TakeRequest> requests) {
  {
    std::lock_guard lock(mutex_);
    for (const world::TakeRequest& request : requests) waiting_.push_back({request, stage.time()});
  }
  wake_.notify_one();
}

void Holders::stopping() {
  std::lock_guard lock(mutex_);
  posting_ = false;
}

void Holders::run() {
  const lang::Scene& scene = live_.scene();
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return stopping_ || !waiting_.empty(); });
    if (stopping_) return;
    const Take take = waiting_.front();
    waiting_.pop_front();
    lock.unlock();
    const auto [actor, prop] = take.request;
    const bool granted =
        take_holder(bucket_, keys_.holder_key(prop), keys_.holder_value(actor, take.time),
                    scene.names.text(scene.actors[actor].name));
    lock.lock();
    if (posting_) {
      live_.post([this, prop, actor, granted] { live_.stage().answer_take(prop, actor, granted); });
    }
  }
}

}  // namespace improv::net
