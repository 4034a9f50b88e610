#pragma once
// The node that runs minds (docs/NETWORK.md): an adapter of a live stage that writes the
// behaviour state the minds here commit into the stage's bucket, publishes their trace events
// on improv.<stage>.events.<A>, and answers directives sent to improv.<stage>.direct (a
// director's: any actor, any command) and to improv.<stage>.direct.<A> (a player's: A only, by
// the player's rules of docs/PROTOCOL.md "Roles") for the actors whose minds run here.
//
// Threads. The stage's thread only notes what each step changed (flags and indices: no string,
// no allocation once every key has been seen) and, once a tick, turns what changed into one
// write per key and hands the batch to an Outbox, whose thread talks to the server. A directive
// arrives on a nats.c thread, is checked there (size, UTF-8, one line) and posted to the stage's
// thread, which compiles it with the live stage's DirectiveCompiler; the reply goes out through
// the outbox.

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "net/claims.h"
#include "net/connection.h"
#include "net/key_value.h"
#include "net/outbox.h"
#include "net/stage_keys.h"
#include "net/subscription.h"
#include "world/live_stage.h"

namespace improv::net {

class MindNode final : public world::LiveStage::Adapter, public world::Observer {
 public:
  static constexpr std::size_t kMaxDirectiveBytes = 4096;
  // How long the refusal of a directive to a mind no node runs waits, so that the answer of a
  // node that has just claimed it comes first.
  static constexpr std::chrono::milliseconds kUnclaimedReplyDelay{500};

  // Plugs into `live` and observes its stage (not started yet), and answers directives from
  // now on, writing as node `node` (Claims::node()). `claims` says which minds run on other
  // nodes: a directive to one of those is theirs to answer. `live`, `connection`, `bucket` (the
  // stage's, bucket_name(stage)) and `claims` must outlive it.
  static Result<std::unique_ptr<MindNode>> start(world::LiveStage& live, Connection& connection,
                                                 KeyValue& bucket, std::string stage,
                                                 const Claims& claims);
  ~MindNode() override;

  // --- world::Observer (the stage's thread)
  void on_event(const world::Stage& stage, const mind::Event& event) override;
  void on_step(const world::Stage& stage) override;
  // --- world::LiveStage::Adapter (the stage's thread)
  void stepped() override;
  void stopping() override;
  // Writes every key of the minds here as the new scene has them (rewrite()).
  void reloaded(const lang::Renaming& names) override;

  Outbox& outbox() { return outbox_; }

  // For a stage this node began: writes, with the first tick's changes, every property the
  // scene gives its actors whose minds run here, and its actions and scripts, so that the
  // bucket holds each property a client may read (docs/NETWORK.md), not only those set since.
  void publish_scene_properties();
  // Writes, with the next tick's changes, every key of the minds that run here — their
  // selections, scripts, steering and every property this node has written: after the server
  // or the link was lost, so that the bucket holds what these minds hold.
  void rewrite();

 private:
  MindNode(world::LiveStage& live, Connection& connection, KeyValue& bucket, std::string stage,
           const Claims& claims);
  // A cue from another node's mind received (a nats.c thread).
  void cued(Message message);
  // A directive received (a nats.c thread) on the director's subject (`player` false) or on an
  // actor's.
  void received(Message message, bool player);
  // The reply to directive `text`, compiled and given to the stage (the stage's thread), or
  // nothing when another node runs the actor's mind (that node answers). `unclaimed` is set
  // when no node is known to run it (the reply says so).
  // One sent on actor `player`'s subject (kNoId: the director's) must obey the player's rules.
  std::optional<std::string> direct(const std::string& text, lang::Id player, bool& unclaimed);

  enum class Kind : std::uint8_t {
    selection,
    script,
    steering,
    finished,
    property,
    holder,
    speech
  };
  struct Dirty {
    Kind kind;
    std::uint32_t index;  // into the table of its kind
  };
  void mark(Kind kind, std::uint32_t index, std::vector<std::uint8_t>& flags);
  void mark_property(const mind::PropertyKey& key);

  // The tables of the live stage's scene (again after a reload).
  void index_scene();
  // The subjects of `scene`'s actors (event_subjects_, cue_subjects_).
  void index_subjects(const lang::Scene& scene);

  world::LiveStage& live_;
  const Claims& claims_;
  std::string name_;
  std::optional<StageKeys> keys_;  // the live stage's scene's
  Outbox outbox_;
  Subscription directives_, player_directives_;  // improv.<stage>.direct and .direct.*
  Subscription cues_;                            // improv.<stage>.cue.*
  std::vector<std::string> cue_subjects_;        // [actor]
  const lang::Scene* subjects_of_ = nullptr;     // the scene whose actors they are
  std::size_t groups_ = 0, scripts_ = 0;
  std::vector<std::string> event_subjects_;  // [actor], and the last: events about no actor
  // What the steps since the last tick changed, each piece once.
  std::vector<Dirty> dirty_;
  std::vector<std::uint8_t> selection_dirty_, script_dirty_;  // [actor * groups + group]
  std::vector<std::uint8_t> steering_dirty_;                  // [actor]
  std::vector<std::uint8_t> speech_dirty_;                    // [actor]
  std::vector<world::SpeechChange> speech_;                   // [actor]: its latest utterance
  std::vector<std::uint8_t> finished_dirty_;                  // [actor * scripts + script]
  std::vector<double> finished_time_;                         // [actor * scripts + script]
  std::vector<std::uint8_t> holder_dirty_;                    // [prop]
  std::vector<double> holder_time_;                           // [prop]: its latest change's
  std::unordered_map<mind::PropertyKey, std::uint32_t> property_index_;
  std::vector<mind::PropertyKey> properties_;  // by property_index_
  std::vector<std::uint8_t> property_dirty_;
  std::vector<Outbox::Item> batch_;  // events of this tick, then its writes
};

}  // namespace improv::net
