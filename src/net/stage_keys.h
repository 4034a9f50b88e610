#pragma once
// The names of a stage on NATS (docs/NETWORK.md): the bucket, the subjects, and the bucket's keys
// and JSON values for every kind of blackboard change, both ways — a change to its key and value
// (a node that runs minds writes them) and a key and value back to a change (a node that shows
// them reads them). Knows nothing of NATS itself, so it is tested without a server.
//
// A StageKeys is made once for a scene: every name's encoding and every encoded name's id is
// worked out then, so writing a change looks up no string, and reading one looks up each of its
// names once.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "lang/scene.h"
#include "world/blackboard.h"
#include "world/stage.h"

namespace improv::net {

// docs/NETWORK.md, "Names": 1 to 64 bytes of A-Z a-z 0-9 _ -.
bool valid_stage_name(std::string_view stage);
std::string bucket_name(std::string_view stage);     // improv_<stage>
std::string direct_subject(std::string_view stage);  // improv.<stage>.direct
// improv.<stage>.direct.<encoded actor>: directives for that actor only, as a player gives them
std::string direct_subject(std::string_view stage, std::string_view actor);
// improv.<stage>.cue.<encoded actor>: cues to that actor's mind from minds on other nodes
std::string cue_subject(std::string_view stage, std::string_view actor);
// improv.<stage>.events.<the actor's subject token>
std::string events_subject(std::string_view stage, std::string_view actor);

// A name as a subject token the way (docs/NETWORK.md, "Names"): bytes A-Z a-z 0-9 _ - as
// they are, every other byte `_`; "" is "=" (events about no actor). Many to one: for subjects
// that may gather several names (an actor's events), and for a stage's name.
std::string subject_token(std::string_view name);

// Bytes A-Z a-z 0-9 _ - as they are, every other byte =XX (uppercase hexadecimal); "" is "=".
std::string encode_name(std::string_view name);
// The name `encoded` stands for, or nothing when it is not an encoding (a stray "=", a byte
// outside the kept set, lowercase hex).
std::optional<std::string> decode_name(std::string_view encoded);

class StageKeys {
 public:
  // `scene` must outlive this; names interned later (a text a remote mind set) are added to it
  // by decode().
  explicit StageKeys(lang::Scene& scene);

  // The node these keys are written by (docs/NETWORK.md, "node"): a property's or a holder's
  // value names it,
  // so that the node knows its own writes when its watch brings them back. "" names none.
  void set_node(std::string node) { node_ = std::move(node); }

  // --- writing: one key and value for a piece of committed state ---------------------------
  std::string selection_key(lang::Id actor, lang::Id group) const;
  std::string script_key(lang::Id actor, lang::Id group) const;
  std::string steering_key(lang::Id actor) const;
  std::string speech_key(lang::Id actor) const;
  std::string finished_key(lang::Id actor, lang::Id script) const;
  std::string property_key(const mind::PropertyKey& key) const;
  std::string holder_key(lang::Id prop) const;  // holder.<P>
  // `instance`: the selected action's instance as the actor's body began it (nothing without a
  // body).
  std::string selection_value(const anim::SelectionEvent& selection,
                              const std::optional<anim::InstanceRecord>& instance) const;
  std::string script_value(lang::Id script) const;
  std::string steering_value(const anim::SteeringEvent& steering) const;
  // {"t":3.5,"seconds":1.2,"mouth":[[0,0.4],[0.08,0.9],…]}: an utterance's start, length and
  // mouth shapes (seconds into it, how open).
  std::string speech_value(const world::SpeechChange& speech) const;
  std::string finished_value(double time) const;
  std::string property_value(const mind::Value& value) const;
  // {"holder":"Otto","t":2.5,"node":N}, or {"holder":null,…} when nobody holds the prop.
  std::string holder_value(lang::Id holder, double time) const;

  // A cue to another node's mind: {"what":{"script":"Listen To Joke"},"it":{"actor":"Izzy"},
  // "by":"Izzy"} (`it` null when none, `by` null for a directive's).
  std::string cue_value(const world::RemoteCue& cue) const;

  // --- reading ------------------------------------------------------------------------------
  // The cue to `actor` that `value` stands for, or nothing when it is malformed or names what
  // the scene lacks.
  std::optional<world::RemoteCue> decode_cue(lang::Id actor, std::string_view value) const;
  // The change that `key` holding `value` stands for, or nothing when the key is not one of
  // docs/NETWORK.md's (the `stage` key among them), names something the scene lacks, or its value
  // is malformed. May intern a new name in the scene (a property's, a text's). `here`, when
  // given, is set to whether this node (set_node) wrote the value.
  std::optional<world::Change> decode(std::string_view key, std::string_view value,
                                      bool* here = nullptr);

  const std::string& encoded_actor(lang::Id actor) const { return actors_[actor]; }

 private:
  const std::string& encoded_symbol(Symbol name) const;
  std::string object_segment(lang::ObjectRef object) const;  // "actor.Otto"
  lang::Id lookup(lang::ObjectKind kind, const std::string& name) const;

  lang::Scene& scene_;
  std::string node_;
  // [id]: the encoded name of each actor, group, script, action, place.
  std::vector<std::string> actors_, groups_, scripts_, actions_, places_;
  // By plain name: the id of each.
  std::unordered_map<std::string, lang::Id> actor_ids_, group_ids_, script_ids_, action_ids_,
      place_ids_;
  mutable std::unordered_map<std::uint32_t, std::string> symbols_;  // property names, encoded
};

}  // namespace improv::net
