// Decision rules: candidates judged per second by "appropriate listening gestures" (the
// Extended Example's rule: a subset, two fuzzy factors) over 50 actions, beside the same rule
// written in Lua 5.4 in the same run.

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <lua.hpp>

#include "lang/loader.h"
#include "mind/decision.h"
#include "world/stage.h"

namespace {

constexpr int kActions = 50;

std::string listening_scene() {
  std::string text =
      "define DECISION_RULE \"appropriate listening gestures\"\n{\n  subset \"Listening?\" scale "
      "1\n"
      "  factor { my \"confidence\" is greater than its \"confidence\" to within 0.3 } influence "
      ".5\n"
      "  factor { my \"self control\" is less than its \"self control\" to within 0.3 } influence "
      ".5\n}\n"
      "define SUBSET \"Listening?\" { it is \"reactive\" and \"conversational\" or \"generic\" }\n"
      "define ACTOR \"Elli\" { \"confidence\" is .6 \"self control\" is .5 }\n";
  for (int i = 0; i < kActions; ++i) {
    const char* tags = i % 3 == 0   ? "is \"generic\""
                       : i % 3 == 1 ? "is \"reactive\" and \"conversational\""
                                    : "is \"reactive\"";
    text += fmt::format(
        "define ACTION \"Gesture {}\" {{ {} \"confidence\" is .{} \"self control\" is .{} }}\n", i,
        tags, (i * 7) % 10, (i * 3) % 10);
  }
  return text;
}

// Improv judges a choice's candidates together (mind::rule_weights, as mind::choose does);
// `one_by_one` calls mind::rule_weight for each candidate instead.
void rule_improv(benchmark::State& state, bool one_by_one) {
  improv::SourceSet sources;
  improv::Diagnostics diagnostics;
  auto scene =
      improv::lang::load_scene_text({{"bench.improv", listening_scene()}}, sources, diagnostics);
  if (!scene) {
    state.SkipWithError("scene did not load");
    return;
  }
  improv::world::Stage stage(*scene, {60, 1, false});
  improv::Random random(1);
  improv::mind::Scratch scratch;
  improv::mind::Context context{stage, 0, {}, random, scratch};
  const improv::lang::Rule& rule = scene->rules[0];
  std::vector<improv::lang::ObjectRef> candidates;
  for (improv::lang::Id a = 0; a < kActions; ++a) {
    candidates.push_back({improv::lang::ObjectKind::action, a});
  }
  std::vector<double> weights(kActions);
  double total = 0;
  for (auto _ : state) {
    if (one_by_one) {
      for (const improv::lang::ObjectRef& candidate : candidates) {
        total += improv::mind::rule_weight(rule, candidate, context);
      }
    } else {
      improv::mind::rule_weights(rule, candidates, weights, context);
      for (double w : weights) total += w;
    }
  }
  benchmark::DoNotOptimize(total);
  state.SetItemsProcessed(state.iterations() * kActions);
}

void BM_RuleImprov(benchmark::State& state) { rule_improv(state, false); }
BENCHMARK(BM_RuleImprov);

void BM_RuleImprovOneByOne(benchmark::State& state) { rule_improv(state, true); }
BENCHMARK(BM_RuleImprovOneByOne);

// The same rule as a Lua author would write it: properties in tables, looked up by name.
constexpr const char* kLuaRule = R"lua(
local pi, cos = math.pi, math.cos
local function w(x) if x <= -1 or x >= 1 then return 0 end return (1 + cos(pi * x)) / 2 end
local function greater(input, target, low)
  if input >= target then return 1 end
  return w((target - input) / low)
end
local function less(input, target, high)
  if input <= target then return 1 end
  return w((input - target) / high)
end
local function listening(it) return (it.reactive and it.conversational) or it.generic end
function weigh(me, candidates)
  local total = 0
  for i = 1, #candidates do
    local it = candidates[i]
    local weight = 0
    if listening(it) then
      weight = 1 * (greater(me["confidence"], it["confidence"], 0.3) * 0.5 +
                    less(me["self control"], it["self control"], 0.3) * 0.5)
    end
    total = total + weight
  end
  return total
end
)lua";

void BM_RuleLua(benchmark::State& state) {
  lua_State* L = luaL_newstate();
  luaL_openlibs(L);
  if (luaL_dostring(L, kLuaRule) != LUA_OK) {
    state.SkipWithError(lua_tostring(L, -1));
    lua_close(L);
    return;
  }
  std::string setup = "me = { confidence = .6, [\"self control\"] = .5 }\ncandidates = {\n";
  for (int i = 0; i < kActions; ++i) {
    const char* tags = i % 3 == 0   ? "generic = true"
                       : i % 3 == 1 ? "reactive = true, conversational = true"
                                    : "reactive = true";
    setup += fmt::format("  {{ {}, confidence = .{}, [\"self control\"] = .{} }},\n", tags,
                         (i * 7) % 10, (i * 3) % 10);
  }
  setup += "}\n";
  luaL_dostring(L, setup.c_str());
  double total = 0;
  for (auto _ : state) {
    lua_getglobal(L, "weigh");
    lua_getglobal(L, "me");
    lua_getglobal(L, "candidates");
    lua_call(L, 2, 1);
    total += lua_tonumber(L, -1);
    lua_pop(L, 1);
  }
  benchmark::DoNotOptimize(total);
  state.SetItemsProcessed(state.iterations() * kActions);
  lua_close(L);
}
BENCHMARK(BM_RuleLua);

}  // namespace
