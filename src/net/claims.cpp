#include "net/claims.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <random>
#include <variant>

#include "base/overloaded.h"
#include "net/stage_keys.h"

namespace improv::net {
namespace {

constexpr std::string_view kClaimPrefix = "claim.";
constexpr std::string_view kNodePrefix = "node.";

std::int64_t unix_ns(std::chrono::system_clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

// The string field `field` of JSON object `text`, or "".
std::string text_field(std::string_view text, const char* field) {
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (!doc.is_object()) return {};
  auto at = doc.find(field);
  return at != doc.end() && at->is_string() ? at->get<std::string>() : std::string();
}

}  // namespace

std::string Claims::new_node_name() {
  std::random_device device;  // the kernel's random source
  const std::uint64_t bits = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  return fmt::format("{:016x}", bits);
}

Claims::Claims(world::LiveStage& live, KeyValue& bucket, std::string node, std::vector<bool> wanted,
               Timing timing)
    : live_(live),
      bucket_(bucket),
      node_(std::move(node)),
      wanted_(std::move(wanted)),
      timing_(timing),
      node_key_(std::string(kNodePrefix) + node_),
      claim_queue_(4096),
      lease_queue_(1024) {
  const lang::Scene& scene = live.scene();
  wanted_.resize(scene.actors.size(), false);
  std::vector<std::string> names;
  for (const lang::Actor& actor : scene.actors) names.push_back(scene.names.text(actor.name));
  name_cast(std::move(names));
  claims_.resize(scene.actors.size());
  held_.assign(scene.actors.size(), false);
  elsewhere_.assign(scene.actors.size(), 0);
  told_.assign(scene.actors.size(), 0);
}

Result<std::unique_ptr<Claims>> Claims::start(world::LiveStage& live, KeyValue& bucket,
                                              std::string node, std::vector<bool> wanted,
                                              Timing timing) {
  std::unique_ptr<Claims> claims(
      new Claims(live, bucket, std::move(node), std::move(wanted), timing));
  Claims& c = *claims;
  Result<std::unique_ptr<Watcher>> watch = bucket.watch("claim.>", c.claim_queue_);
  if (!watch) return watch.error();
  c.claim_watch_ = std::move(*watch);
  watch = bucket.watch("node.>", c.lease_queue_);
  if (!watch) return watch.error();
  c.lease_watch_ = std::move(*watch);
  // The bucket's claims and leases as they are, before claiming anything.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!c.drain()) {
    if (std::chrono::steady_clock::now() >= deadline) {
      return Error{ErrorKind::timeout, 0,
                   fmt::format("the claims of bucket {} did not arrive", bucket.bucket())};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  c.renew();
  c.resume_at_start_.assign(c.held_.size(), false);
  c.claim_all(true);
  c.held_at_start_ = c.held_;
  for (std::size_t a = 0; a < c.held_.size(); ++a) {
    c.elsewhere_[a] = c.told_[a] = !c.held_[a] && c.live_node(c.claims_[a].node);
  }
  live.plug(claims.get());
  c.thread_ = std::thread([&c] { c.run(); });
  return claims;
}

Claims::~Claims() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  claim_watch_.reset();
  lease_watch_.reset();
}

bool Claims::drain() {
  auto take = [&](WatchQueue& queue, bool& caught_up, auto&& on_entry) {
    while (std::optional<WatchEvent> event = queue.pop()) {
      std::visit(Overloaded{
                     [&](Entry& entry) { on_entry(entry); },
                     [&](InitialValuesDone&) { caught_up = true; },
                     [&](WatchEnded&) {},
                 },
                 *event);
    }
  };
  take(claim_queue_, claims_caught_up_, [&](Entry& entry) {
    const std::string_view key = entry.key;
    const std::optional<std::string> name = decode_name(key.substr(kClaimPrefix.size()));
    if (!name) return;
    const auto actor = actor_ids_.find(*name);
    Claim& claim = actor != actor_ids_.end() ? claims_[actor->second] : others_[*name];
    claim.revision = entry.revision;
    claim.written = true;
    claim.node = entry.operation == Operation::put ? text_field(entry.value, "node") : "";
  });
  take(lease_queue_, leases_caught_up_, [&](Entry& entry) {
    std::string node = entry.key.substr(kNodePrefix.size());
    if (entry.operation != Operation::put) {
      leases_.erase(node);
      return;
    }
    const nlohmann::json doc = nlohmann::json::parse(entry.value, nullptr, false);
    auto until = doc.is_object() ? doc.find("until") : doc.end();
    if (until != doc.end() && until->is_number_integer())
      leases_[node] = until->get<std::int64_t>();
  });
  return claims_caught_up_ && leases_caught_up_;
}

void Claims::renew() {
  const auto until = std::chrono::system_clock::now() + timing_.lease;
  const auto now = std::chrono::steady_clock::now();
  if (bucket_.put(node_key_, nlohmann::json{{"until", unix_ns(until)}}.dump())) {
    leases_[node_] = unix_ns(until);
    // Back after the server or the link was lost: every other node's lease may have run out
    // meanwhile, for no fault of theirs. Give them a lease's time to renew before taking theirs.
    if (lost_) quiet_until_ = now + timing_.lease + timing_.renew;
    lost_ = false;
  } else {
    lost_ = true;
  }
  next_renew_ = now + timing_.renew;
}

bool Claims::live_node(const std::string& node) const {
  if (node.empty()) return false;
  auto lease = leases_.find(node);
  return lease != leases_.end() && lease->second > unix_ns(std::chrono::system_clock::now());
}

std::string Claims::claim_value() const { return nlohmann::json{{"node", node_}}.dump(); }

void Claims::claim_all(bool starting) {
  for (lang::Id a = 0; a < wanted_.size(); ++a) {
    Claim& claim = claims_[a];
    if (held_[a]) {
      if (claim.node == node_ || claim.node.empty()) continue;
      // Another node took it (this one's lease ran out while the server could not hear it).
      held_[a] = false;
      told_[a] = 1;
      post([this, a] {
        live_.stage().give_up_mind(a);
        elsewhere_[a] = 1;
      });
      continue;
    }
    if (const std::uint8_t there = live_node(claim.node) ? 1 : 0; !starting && there != told_[a]) {
      told_[a] = there;  // the stage's thread is told only of a change
      post([this, a, there] { elsewhere_[a] = there; });
    }
    if (!wanted_[a] || claim.node == node_ || live_node(claim.node)) continue;
    if (!claim.node.empty() && std::chrono::steady_clock::now() < quiet_until_) continue;
    Result<std::uint64_t> won = claim.node.empty() && !claim.written
                                    ? bucket_.create(claim_keys_[a], claim_value())
                                    : bucket_.update(claim_keys_[a], claim_value(), claim.revision);
    if (!won && claim.node.empty() && claim.written) {
      // An erased key is written again with a create (a delete marker's revision may not be
      // the one an update expects).
      won = bucket_.create(claim_keys_[a], claim_value());
    }
    if (!won) continue;  // another node was quicker: the watch will say who
    const bool resume = claim.written;
    claim = {node_, *won, true};
    held_[a] = true;
    told_[a] = 0;
    if (starting) {
      resume_at_start_[a] = resume;
    } else {
      post([this, a, resume] {
        elsewhere_[a] = 0;
        live_.stage().take_mind(a, resume);
      });
    }
  }
}

void Claims::run() {
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, timing_.poll, [&] { return stopping_; })) {
    std::optional<Recast> cast = std::exchange(recast_, std::nullopt);
    lock.unlock();
    if (cast) recast(std::move(*cast));
    drain();
    if (std::chrono::steady_clock::now() >= next_renew_) renew();
    claim_all(false);
    lock.lock();
  }
  lock.unlock();
  // Stopping: the minds held here are free for other nodes at once.
  for (lang::Id a = 0; a < held_.size(); ++a) {
    if (held_[a]) (void)bucket_.erase(claim_keys_[a]);
  }
  (void)bucket_.erase(node_key_);
}

void Claims::post(std::function<void()> work) {
  if (!posting_) return;
  live_.post([this, work = std::move(work), generation = posted_generation_] {
    if (generation == generation_) work();  // else posted for a cast reloaded since
  });
}

void Claims::reloaded(const lang::Renaming& names) {
  const lang::Scene& scene = live_.scene();
  Recast cast;
  cast.before.assign(scene.actors.size(), lang::kNoId);
  for (lang::Id a = 0; a < elsewhere_.size(); ++a) {
    if (const lang::Id now = names.actor(a); now != lang::kNoId) cast.before[now] = a;
  }
  std::vector<std::uint8_t> elsewhere(scene.actors.size(), 0);
  for (lang::Id a = 0; a < elsewhere.size(); ++a) {
    cast.names.push_back(scene.names.text(scene.actors[a].name));
    if (cast.before[a] != lang::kNoId) elsewhere[a] = elsewhere_[cast.before[a]];
  }
  elsewhere_ = std::move(elsewhere);
  cast.generation = ++generation_;
  {
    std::lock_guard lock(mutex_);
    recast_ = std::move(cast);
  }
  wake_.notify_all();
}

void Claims::name_cast(std::vector<std::string> names) {
  claim_keys_.clear();
  actor_ids_.clear();
  for (lang::Id a = 0; a < names.size(); ++a) {
    claim_keys_.push_back(std::string(kClaimPrefix) + encode_name(names[a]));
    actor_ids_.emplace(names[a], a);
  }
  names_ = std::move(names);
}

void Claims::recast(Recast cast) {
  const std::size_t actors = cast.before.size();
  const bool every = std::find(wanted_.begin(), wanted_.end(), false) == wanted_.end();
  std::vector<Claim> claims(actors);
  std::vector<bool> held(actors, false), wanted(actors, every);
  std::vector<std::uint8_t> told(actors, 0);
  std::vector<bool> kept(claims_.size(), false);
  for (lang::Id a = 0; a < actors; ++a) {
    const lang::Id b = cast.before[a];
    if (b == lang::kNoId) {  // new: as the watch last saw its claim, if it had one
      if (auto seen = others_.find(cast.names[a]); seen != others_.end()) {
        claims[a] = seen->second;
        others_.erase(seen);
      }
      continue;
    }
    kept[b] = true;
    claims[a] = claims_[b];
    held[a] = held_[b];
    wanted[a] = wanted_[b];
    told[a] = told_[b];
  }
  for (lang::Id b = 0; b < claims_.size(); ++b) {
    if (kept[b]) continue;
    // Removed: a claim this node held is given up; the others are remembered by name.
    if (held_[b]) {
      (void)bucket_.erase(claim_keys_[b]);
      claims_[b] = {};
    }
    others_[names_[b]] = claims_[b];
  }
  claims_ = std::move(claims);
  held_ = std::move(held);
  wanted_ = std::move(wanted);
  told_ = std::move(told);
  name_cast(std::move(cast.names));
  posted_generation_ = cast.generation;
  // What was posted for the old cast and not yet run is dropped: post it again.
  for (lang::Id a = 0; a < actors; ++a) {
    const std::uint8_t there = told_[a];
    if (held_[a]) {
      post([this, a] {
        elsewhere_[a] = 0;
        live_.stage().take_mind(a, true);  // no-op if it runs here already
      });
    } else {
      post([this, a, there] { elsewhere_[a] = there; });
    }
  }
}

void Claims::stepped() {
  if (resumed_) return;
  resumed_ = true;
  for (lang::Id a = 0; a < resume_at_start_.size(); ++a) {
    if (resume_at_start_[a]) live_.stage().take_mind(a, true);
  }
}

void Claims::stopping() { posting_ = false; }

}  // namespace improv::net
