#include "net/stage_record.h"

#include <fmt/format.h>

#include <charconv>
#include <nlohmann/json.hpp>
#include <thread>

namespace improv::net {

std::string StageRecord::to_json() const {
  const auto ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(epoch.time_since_epoch()).count();
  nlohmann::json out = {
      {"epoch", static_cast<std::int64_t>(ns)},
      {"rate", rate},
      {"seed", std::to_string(seed)},
      {"scene", scene},
  };
  if (reloaded > 0) out["reloaded"] = reloaded;
  return out.dump();
}

std::optional<StageRecord> StageRecord::parse(std::string_view text) {
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (!doc.is_object()) return std::nullopt;
  auto epoch = doc.find("epoch"), rate = doc.find("rate"), seed = doc.find("seed"),
       scene = doc.find("scene");
  if (epoch == doc.end() || !epoch->is_number_integer() || rate == doc.end() ||
      !rate->is_number() || seed == doc.end() || !seed->is_string() || scene == doc.end() ||
      !scene->is_string()) {
    return std::nullopt;
  }
  StageRecord record;
  record.epoch = std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(
          std::chrono::nanoseconds(epoch->get<std::int64_t>())));
  record.rate = rate->get<double>();
  if (!(record.rate > 0)) return std::nullopt;
  const std::string& digits = seed->get_ref<const std::string&>();
  auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), record.seed);
  if (error != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
    return std::nullopt;
  }
  record.scene = scene->get<std::string>();
  if (auto reloaded = doc.find("reloaded"); reloaded != doc.end()) {
    if (!reloaded->is_number_unsigned()) return std::nullopt;
    record.reloaded = reloaded->get<std::uint64_t>();
  }
  return record;
}

namespace {

Result<StageRecord> read_record(KeyValue& bucket, std::uint64_t* revision = nullptr) {
  Result<Entry> entry = bucket.get(kStageKey);
  if (!entry) return entry.error();
  std::optional<StageRecord> record = StageRecord::parse(entry->value);
  if (!record) {
    return Error{ErrorKind::invalid, 0,
                 fmt::format("the bucket {}'s key `stage` is not a stage record: {}",
                             bucket.bucket(), entry->value.substr(0, 200))};
  }
  if (revision) *revision = entry->revision;
  return *record;
}

}  // namespace

Result<StageRecord> claim_stage(KeyValue& bucket, const StageRecord& proposed) {
  Result<std::uint64_t> created = bucket.create(kStageKey, proposed.to_json());
  if (created) return proposed;
  if (created.error().kind != ErrorKind::conflict) return created.error();
  return read_record(bucket);
}

Result<StageRecord> reload_stage(KeyValue& bucket, const std::string& scene, std::uint64_t step) {
  for (int tries = 0;; ++tries) {
    std::uint64_t revision = 0;
    Result<StageRecord> record = read_record(bucket, &revision);
    if (!record) return record.error();
    record->scene = scene;
    record->reloaded = step;
    Result<std::uint64_t> written = bucket.update(kStageKey, record->to_json(), revision);
    if (written) return *record;
    if (written.error().kind != ErrorKind::conflict || tries == 4) return written.error();
  }
}

Result<StageRecord> await_stage(KeyValue& bucket, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    Result<StageRecord> record = read_record(bucket);
    if (record || record.error().kind != ErrorKind::not_found) return record;
    if (std::chrono::steady_clock::now() >= deadline) {
      return Error{ErrorKind::timeout, 0,
                   fmt::format("no node has started the stage of bucket {} (its key `stage` is "
                               "still empty)",
                               bucket.bucket())};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

}  // namespace improv::net
