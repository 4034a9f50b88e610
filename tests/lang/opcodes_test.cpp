// The instruction set in one table (lang/opcodes.h): every Op has its row, the resolver emits
// what the rows say (where an instruction may run, what its index refers to, how many values it
// takes), and both interpreters compute every operator with the one kernel.

#include "lang/opcodes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "base/overloaded.h"
#include "lang/loader.h"
#include "mind/evaluator.h"
#include "signal/interpolant.h"
#include "world/stage.h"

namespace improv::lang {
namespace {

TEST(Opcodes, EveryOpHasOneRowUnderItsOwnName) {
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < kOpCount; ++i) {
    const Op op = static_cast<Op>(i);
    EXPECT_EQ(info(op).op, op);
    EXPECT_FALSE(info(op).name.empty());
    EXPECT_TRUE(names.insert(info(op).name).second) << info(op).name;
    EXPECT_TRUE(info(op).in_value || info(op).in_interpolant) << info(op).name;
  }
  EXPECT_EQ(info(Op::native).arity, kNativeArity);
}

TEST(Opcodes, TheFunctionsAreTheCallsWithTheirArities) {
  const std::pair<std::string_view, int> functions[] = {{"sin", 1}, {"cos", 1}, {"abs", 1},
                                                        {"min", 2}, {"max", 2}, {"clamp", 3}};
  for (auto [name, arity] : functions) {
    const OpInfo* f = function_named(name);
    ASSERT_NE(f, nullptr) << name;
    EXPECT_EQ(f->name, name);
    EXPECT_EQ(f->arity, arity) << name;
  }
  int calls = 0;
  for (const OpInfo& row : kOpcodes) calls += row.call;
  EXPECT_EQ(calls, 6);
  for (std::string_view other : {"pi", "add", "negate", "noise", "native", "Sin", ""}) {
    EXPECT_EQ(function_named(other), nullptr) << other;
  }
}

// A native signal for the scene below: the sum of its two arguments.
double sum(const void*, const double* arguments, std::size_t) {
  return arguments[0] + arguments[1];
}

// Every instruction, in the context it may run in.
constexpr const char* kEveryOp = R"(
define PLACE "center" at 0 0 0
define ACTION "Every op"
{
  R_HAND.x 0:1 { clamp(-N0 + my "x" * t / 2 - 1, min(sin(t), cos(t)), max(abs(N1), sum(N2, t))) }
}
define ACTOR "Otto" { "x" is .5 "mood" is "calm" }
define SCRIPT "Every value"
{
  { set my "y" to clamp(-my "x" + 1 * 2 / 3 - 4, min(sin(1), cos(2)), max(abs(-3), 5)) }
  { wait until { my location equals center } }
  { wait until { my "mood" equals "calm" } }
  { wait until { "Otto" equals (choose from { "Otto" }) } }
}
)";

struct Loaded {
  SourceSet sources;
  Diagnostics diagnostics;
  Natives natives;
  std::optional<Scene> scene;

  explicit Loaded(const std::string& text) {
    natives.signals.push_back({"sum", 2, &sum, nullptr});
    scene = load_scene_text({{"ops.improv", text}}, sources, diagnostics, &natives);
  }
};

// Every program of `scene`, and whether it is an interpolant.
std::vector<std::pair<const Program*, bool>> programs_of(const Scene& scene) {
  std::vector<std::pair<const Program*, bool>> out;
  for (const Action& action : scene.actions) {
    for (const Channel& channel : action.channels) out.push_back({&channel.interpolant, true});
    if (action.moves_to) out.push_back({&*action.moves_to, false});
    if (action.turns_toward) out.push_back({&*action.turns_toward, false});
  }
  const auto add = [&](std::initializer_list<const Program*> programs) {
    for (const Program* p : programs) out.push_back({p, false});
  };
  for (const Condition& c : scene.conditions) {
    std::visit(Overloaded{
                   [&](const Condition::Plain& plain) { add({&plain.value}); },
                   [&](const Condition::Compare& compare) {
                     add({&compare.left, &compare.right, &compare.right_high, &compare.spread_below,
                          &compare.spread_above});
                   },
                   [&](const Condition::Tag& tag) { add({&tag.subject}); },
                   [](const auto&) {},
               },
               c.what);
  }
  for (const Command& c : scene.commands) {
    std::visit(Overloaded{
                   [&](const Command::Run& r) {
                     add({&r.target, &r.duration.seconds, &r.duration.seconds_high});
                   },
                   [&](const Command::Choose& r) {
                     add({&r.target, &r.duration.seconds, &r.duration.seconds_high});
                   },
                   [&](const Command::HoldFor& h) {
                     add({&h.duration.seconds, &h.duration.seconds_high});
                   },
                   [&](const Command::Set& set) { add({&set.value}); },
                   [&](const Command::Cue& cue) { add({&cue.target}); },
                   [&](const Command::Native& native) { add({&native.target}); },
                   [&](const Command::Show& show) {
                     if (const auto* slider = std::get_if<SliderWidget>(&show.widget)) {
                       add({&slider->low, &slider->high});
                     }
                   },
                   [](const auto&) {},
               },
               c.what);
  }
  return out;
}

// Whether `in`'s index refers to what its row says it does.
bool index_in_range(const Program& program, const Instruction& in) {
  switch (info(in.op).operand) {
    case OpOperand::none:
      return in.index == 0;
    case OpOperand::constant:
      return in.index < program.constants.size();
    case OpOperand::text:
      return in.index < program.texts.size();
    case OpOperand::subject:
      return in.index < program.subjects.size();
    case OpOperand::property:
      return in.index < program.properties.size();
    case OpOperand::octave:
      return in.index < 10;
    case OpOperand::choice:
      return in.index < program.choices.size();
    case OpOperand::place:
      return in.index < program.places.size();
    case OpOperand::native:
      return in.index < program.natives.size();
  }
  return false;
}

TEST(Opcodes, TheResolverEmitsWhatTheTableSays) {
  Loaded l(kEveryOp);
  ASSERT_TRUE(l.scene) << l.diagnostics.render(l.sources);
  std::set<Op> seen;
  for (auto [program, interpolant] : programs_of(*l.scene)) {
    std::int64_t depth = 0, deepest = 0;
    for (const Instruction& in : program->code) {
      SCOPED_TRACE(std::string(info(in.op).name));
      seen.insert(in.op);
      EXPECT_TRUE(interpolant ? info(in.op).in_interpolant : info(in.op).in_value);
      EXPECT_TRUE(index_in_range(*program, in));
      // Its operands are on the stack: what it takes is what the program put there.
      const auto arity = static_cast<std::int64_t>(arity_of(*program, in));
      EXPECT_GE(depth, arity);
      depth += 1 - arity;
      deepest = std::max(deepest, depth);
    }
    EXPECT_EQ(depth, program->empty() ? 0 : 1);  // one value left: the program's
    EXPECT_EQ(program->max_stack, deepest);
  }
  EXPECT_EQ(seen.size(), kOpCount);  // every Op, so every row was checked
}

TEST(Opcodes, ACallOfTheWrongArityIsReportedWithTheTablesArity) {
  for (const OpInfo& row : kOpcodes) {
    if (!row.call) continue;
    Loaded l(std::string("define ACTION \"a\" { R_HAND.x 0:1 { ") + std::string(row.name) +
             "(1, 2, 3, 4) } }");
    EXPECT_FALSE(l.scene);
    EXPECT_NE(l.diagnostics.render(l.sources).find(
                  std::string(row.name) + " takes " + std::to_string(row.arity) +
                  (row.arity == 1 ? " argument," : " arguments,") + " not 4"),
              std::string::npos)
        << l.diagnostics.render(l.sources);
  }
}

TEST(Kernel, ComputesEachOperatorAndFunction) {
  const double one[] = {-2}, two[] = {6, 4}, three[] = {5, 3, 1}, by_zero[] = {1, 0};
  EXPECT_EQ(compute<Op::negate>(one), 2);
  EXPECT_EQ(compute<Op::add>(two), 10);
  EXPECT_EQ(compute<Op::subtract>(two), 2);
  EXPECT_EQ(compute<Op::multiply>(two), 24);
  EXPECT_EQ(compute<Op::divide>(two), 1.5);
  EXPECT_EQ(compute<Op::divide>(by_zero), 0);  // not infinity: a limb is not flung
  EXPECT_EQ(compute<Op::sin>(one), std::sin(-2.0));
  EXPECT_EQ(compute<Op::cos>(one), std::cos(-2.0));
  EXPECT_EQ(compute<Op::abs>(one), 2);
  EXPECT_EQ(compute<Op::min>(two), 4);
  EXPECT_EQ(compute<Op::max>(two), 6);
  EXPECT_EQ(compute<Op::clamp>(three), 3);  // the bounds in either order
  double stack[] = {7, 5, 3, 1};
  EXPECT_EQ(apply<Op::clamp>(stack, 3), 1);  // takes three, puts one back where the first was
  EXPECT_EQ(stack[0], 7);
  EXPECT_EQ(stack[1], 3);
}

// The same expression as an interpolant and as a value gives the same number to the bit.
TEST(Kernel, BothInterpretersComputeAlike) {
  const char* expressions[] = {
      "-1.5 + 2 * 3 - 4 / 8",
      "1 / 0",
      "sin(2) * cos(3)",
      "abs(-0.25) - min(1, 2)",
      "max(-1, -2) + clamp(5, 3, 1)",
      "clamp(-7, 2, 4)",
      "0.1 + 0.2",
      "-(2 - 3) / 7",
  };
  for (const char* e : expressions) {
    SCOPED_TRACE(e);
    Loaded l(std::string("define ACTION \"a\" { R_HAND.x 0:1 { ") + e +
             " } }\ndefine ACTOR \"Otto\" { }\ndefine SCRIPT \"s\" { { set my \"v\" to " + e +
             " } }");
    ASSERT_TRUE(l.scene) << l.diagnostics.render(l.sources);
    double as_interpolant =
        signal::evaluate_interpolant(l.scene->actions[0].channels[0].interpolant, {});
    world::Stage stage(*l.scene, world::StageOptions{60, 1, false});
    Random random(1);
    mind::Scratch scratch;
    mind::Context context{stage, 0, {}, random, scratch};
    mind::Value as_value =
        mind::evaluate(std::get<Command::Set>(l.scene->commands.back().what).value, context);
    ASSERT_EQ(as_value.kind, mind::Value::Kind::number);
    EXPECT_EQ(as_value.number, as_interpolant);
  }
}

}  // namespace
}  // namespace improv::lang
