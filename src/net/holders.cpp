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
}

Holders::~Holders() {
  worker_.reset();  // no take is being settled from here on
  live_.stage().arbitrate_with(nullptr);
}

void Holders::requested(world::Stage& stage, std::span<const world::TakeRequest> requests) {
  for (const world::TakeRequest& request : requests) {
    (void)worker_->submit([this, request, time = stage.time()] { settle(request, time); });
  }
}

void Holders::settle(const world::TakeRequest& request, double time) {
  const lang::Scene& scene = live_.scene();
  const auto [actor, prop] = request;
  const bool granted = take_holder(bucket_, keys_.holder_key(prop), keys_.holder_value(actor, time),
                                   scene.names.text(scene.actors[actor].name));
  if (posting_) {
    live_.post([this, prop, actor, granted] { live_.stage().answer_take(prop, actor, granted); });
  }
}

}  // namespace improv::net
