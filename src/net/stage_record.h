#pragma once
// The `stage` key of a stage's bucket (docs/NETWORK.md): the epoch, rate, seed and scene that
// every node of the stage shares. The first node that runs minds fixes it with a create-only
// write; every other node reads it.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "net/key_value.h"
#include "net/status.h"

namespace improv::net {

inline constexpr std::string_view kStageKey = "stage";

struct StageRecord {
  std::chrono::system_clock::time_point epoch;  // stage time 0
  double rate = 60;                             // steps per second
  std::uint64_t seed = 0;
  std::string scene;  // scene_digest() of the scene's files
  // The step from which the stage runs `scene`: 0 until a live reload (docs/NETWORK.md), whose
  // files the `scene` key then holds.
  std::uint64_t reloaded = 0;

  std::string to_json() const;
  // Nothing when `text` is not a record of docs/NETWORK.md.
  static std::optional<StageRecord> parse(std::string_view text);
};

// Creates the `stage` key with `proposed` if it has none: `proposed` then. Otherwise the record
// another node wrote (which may differ from `proposed`; the caller decides whether to follow).
Result<StageRecord> claim_stage(KeyValue& bucket, const StageRecord& proposed);

// Makes `scene` (its files published in the `scene` key first) the stage's scene from step
// `step` on: a compare-and-set of the `stage` key, tried again when another node's write came
// between. The record as written.
Result<StageRecord> reload_stage(KeyValue& bucket, const std::string& scene, std::uint64_t step);

// The record of a stage, waiting at most `timeout` for a node to write it.
Result<StageRecord> await_stage(KeyValue& bucket, std::chrono::milliseconds timeout);

}  // namespace improv::net
