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
    : live_(live), bucket_(bucket), node_(std::move(node)) {
  keys_.emplace(live.scene());
  keys_->set_node(node_);
  live.stage().arbitrate_with(this);
  live.plug(this);
}

Holders::~Holders() {
  worker_.reset();  // no take is being settled from here on
  live_.stage().arbitrate_with(nullptr);
}

void Holders::requested(world::Stage& stage, std::span<const world::TakeRequest> requests) {
  for (const world::TakeRequest& request : requests) {
    const lang::Scene& scene = live_.scene();
    // Worked out here: the worker must not read a scene that a reload may replace.
    (void)worker_->submit([this, key = keys_->holder_key(request.prop),
                           value = keys_->holder_value(request.actor, stage.time()),
                           prop = scene.names.text(scene.actors[request.prop].name),
                           holder = scene.names.text(scene.actors[request.actor].name)] {
      settle(key, value, prop, holder);
    });
  }
}

void Holders::reloaded(const lang::Renaming& names) {
  (void)names;  // the takes being settled name their actors by name
  keys_.emplace(live_.scene());
  keys_->set_node(node_);
}

void Holders::settle(const std::string& key, const std::string& value, const std::string& prop,
                     const std::string& holder) {
  const bool granted = take_holder(bucket_, key, value, holder);
  if (!posting_) return;
  // By name: the stage may run a reloaded scene by the time this is taken.
  live_.post([this, prop, holder, granted] {
    const lang::Scene& scene = live_.scene();
    const lang::Id p = scene.actor_named(prop), actor = scene.actor_named(holder);
    if (p != lang::kNoId && actor != lang::kNoId) live_.stage().answer_take(p, actor, granted);
  });
}

}  // namespace improv::net
