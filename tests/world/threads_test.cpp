// A stage on several threads gives the trace of one thread, byte for byte (docs/ARCHITECTURE.md,
// "Threads"): every bundled example, a scene that does everything a mind can do in a step at
// once on many actors, and the 10,000-actor crowd of BM_StageStep.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "crowd_scene.h"
#include "io/motion_files.h"
#include "lang/loader.h"
#include "leg_walk.h"
#include "world/directives.h"
#include "world/stage.h"
#include "world/step_log.h"
#include "world/trace.h"

namespace improv::world {
namespace {

namespace fs = std::filesystem;

constexpr int kThreads[] = {1, 2, 8};
constexpr std::uint64_t kSeeds[] = {0, 1, 7, 42};

// Says each text in a time that depends on what was asked (its text, voice, pitch and rate),
// with a mouth that moves, and keeps the order asked: the trace shows both.
class EchoSpeaker final : public Speaker {
 public:
  std::vector<SpeechRequest> asked;
  std::size_t collected = 0;
  void ask(SpeechRequest request) override { asked.push_back(std::move(request)); }
  Speech collect(double) override {
    const SpeechRequest& r = asked.at(collected++);
    Speech speech;
    speech.seconds = 0.5 + static_cast<double>(r.text.size()) / 20 + r.pitch / 100.0 +
                     r.words_per_minute / 1000.0 + static_cast<double>(r.voice.size()) / 10;
    speech.mouth = {{0, 0.7f}, {speech.seconds / 3, 0.1f}, {speech.seconds / 2, 1.0f}};
    if (r.voice != "en-us") speech.warning = "no voice " + r.voice;
    return speech;
  }
};

// What a run wrote: its trace with every pose (as `improv run --dofs` writes it), and what its
// speaker was asked, in order.
struct Run {
  std::string trace;
  std::vector<std::string> asked;
};

Run run(const lang::Scene& scene, StageOptions options, double seconds,
        const std::vector<Directive>& directives = {}, bool poses = true) {
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* out = open_memstream(&buffer, &size);
  EchoSpeaker speaker;
  {
    Stage stage(scene, options);
    Trace trace(out, poses);
    stage.observe(&trace);
    stage.speak_with(&speaker);
    for (const Directive& d : directives) stage.direct(d);
    stage.start();
    while (stage.time() + 1e-9 < seconds) stage.step();
    EXPECT_EQ(stage.threads(), options.threads) << "the stage runs on the threads asked for";
    trace.flush();
  }
  std::fclose(out);
  Run ran{std::string(buffer, size), {}};
  std::free(buffer);
  for (const SpeechRequest& r : speaker.asked) {
    ran.asked.push_back(std::to_string(r.actor) + " " + r.text + " " + r.voice + " " +
                        std::to_string(r.pitch) + " " + std::to_string(r.words_per_minute));
  }
  return ran;
}

// The same run on 1, 2 and 8 threads; `grain` 1 hands out even the smallest cast in pieces.
void expect_the_same_on_any_threads(const lang::Scene& scene, std::uint64_t seed, double seconds,
                                    const std::vector<Directive>& directives = {},
                                    std::uint32_t grain = 1) {
  std::optional<Run> one;
  for (int threads : kThreads) {
    SCOPED_TRACE("seed " + std::to_string(seed) + ", " + std::to_string(threads) + " threads");
    StageOptions options{60, seed, true};
    options.threads = threads;
    options.grain = grain;
    Run ran = run(scene, options, seconds, directives);
    if (!one) {
      one = std::move(ran);
      EXPECT_EQ(one->trace.empty(), scene.actors.empty());
      continue;
    }
    EXPECT_TRUE(ran.trace == one->trace)
        << "the traces differ (" << ran.trace.size() << " and " << one->trace.size() << " bytes)";
    EXPECT_EQ(ran.asked, one->asked);
  }
}

TEST(Threads, EveryExampleGivesTheSameTraceOnAnyNumberOfThreads) {
  int examples = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(IMPROV_SOURCE_DIR) / "examples")) {
    if (entry.path().extension() != ".improv") continue;
    SCOPED_TRACE(entry.path().filename().string());
    ++examples;
    SourceSet sources;
    Diagnostics diagnostics;
    io::MotionFiles motion(sources);  // what the examples import
    auto scene = lang::load_scene({entry.path().string()}, sources, diagnostics, nullptr, &motion);
    ASSERT_TRUE(scene) << diagnostics.render(sources);
    for (std::uint64_t seed : kSeeds) expect_the_same_on_any_threads(*scene, seed, 20);
  }
  EXPECT_GE(examples, 8);
}

// An imported walk's root travel carries its actors (docs/LANGUAGE.md §4.6), and scripts read
// where it has brought them: the same on any number of threads.
TEST(Threads, AnImportedWalksTravelGivesTheSameTraceOnAnyNumberOfThreads) {
  const fs::path folder = fs::temp_directory_path() / "improv-threads-travel";
  fs::create_directories(folder);
  std::string walk = test_stage::leg_walk_hierarchy();
  for (int f = 0; f <= 30; ++f) {
    walk += "0 " + std::to_string(95 + (f % 15) / 5.0) + " " + std::to_string(f * 100.0 / 30) +
            " 0 0 0 " + std::to_string(f < 15 ? f : 30 - f) + " 0 0  0 0 0  0 0 0\n";
  }
  std::ofstream(folder / "walk.bvh") << walk;
  std::string text = R"(
define PLACE "door" at 0 0 3
define GROUP "Stances" of actions { "Stand" "Walk" }
define ACTION "Stand" { }
define ACTION "Walk" from "walk.bvh" { transition .3 seconds }
define SCRIPT "Pace"
{
  { "Walk" }
  { wait between 1 and 3 seconds }
  { "Stand" }
  { wait until { my location equals door to within 4 } }
  { set my "near" to 1 }
  { "Turn" toward door }
  { wait 1 second }
  { repeat }
}
define ACTION "Turn" { turns toward it }
)";
  for (int i = 0; i < 40; ++i) {
    text += "define ACTOR \"A" + std::to_string(i) + "\" { at " + std::to_string(i % 5) + " 0 " +
            std::to_string(-i / 5) + " starts with { \"Pace\" } }\n";
  }
  std::ofstream(folder / "scene.improv") << text;
  SourceSet sources;
  Diagnostics diagnostics;
  io::MotionFiles motion(sources);
  auto scene = lang::load_scene({(folder / "scene.improv").string()}, sources, diagnostics, nullptr,
                                &motion);
  fs::remove_all(folder);
  ASSERT_TRUE(scene) << diagnostics.render(sources);
  for (std::uint64_t seed : kSeeds) expect_the_same_on_any_threads(*scene, seed, 12);
}

// Everything a mind can do in a step, on many actors at once: properties written and read back
// in the same clause, choices, says (their voices from properties just set, some out of range),
// divisions by zero in a script and in a body, steering, takes of one tray by everyone, drops
// (and drops of what is not held), widgets, actions done; and among them actors that cue the
// others, before and after them in the cast, and directives.
std::string busy_scene(int actors) {
  std::string text = R"(
define PLACE "pass" at 0 0 0
define GROUP "Hands" of actions { "Hands down" "Reach" "Wave" "Shrug" }
define ACTION "Hands down" { }
define ACTION "Reach" { R_UP_ARM 40:60 0 0 { N0 0 0 } lasts 1 second }
define ACTION "Wave" { R_UP_ARM 0 0 -20:20 { 0 0 N1 } }
define ACTION "Shrug" { L_UP_ARM 0 20:30 0 { 0 1 / (t - t) 0 } lasts 1.5 seconds }
define GROUP "Life" of scripts { "Live" "Listen" }
define SCRIPT "Live"
{
  { set my "n" to my "n" + 1  set my "pitch" to my "n" * 30  set my "rate" to 100 + my "n" * 40 }
  { choose from { "Reach" "Wave" "Shrug" } }
  { say "hello there" }
  { set my "x" to 1 / my "zero" }
  { steer forward  show button "Hi" to "Wave" }
  { wait between .2 and 1 seconds }
  { steer left }
  { take "Tray" otherwise { "Shrug" } }
  { wait until { my "steering speed" does not equal 0 } }
  { steer stop  steer straight  hide "Hi" }
  { wait between .5 and 2 seconds }
  { drop "Tray" }
  { "Reach" }
  { wait until { "Reach" is done } }
  { repeat }
}
define SCRIPT "Listen" { { "Wave" } { wait between 1 and 2 seconds } { do "Live" } }
define GROUP "Lead" of scripts { "Idle" "Call" }
define SCRIPT "Idle" { { wait between 5 and 10 seconds } { do "Call" } }
define SCRIPT "Call" { { cue { others } to "Listen" } { set my "called" to my "called" + 1 } }
define PROP "Tray" { at pass }
)";
  for (int i = 0; i < actors; ++i) {
    const bool leads = i % 9 == 4;  // a few actors that cue, spread through the cast
    text += "define ACTOR \"A" + std::to_string(i) + "\" { at " + std::to_string(i % 7) + " 0 " +
            std::to_string(i / 7) + " uses { \"Hands\" \"Life\"" + (leads ? " \"Lead\"" : "") +
            " } \"n\" is 0 \"zero\" is 0" + (i % 5 == 0 ? " \"voice\" is \"de\"" : "") + " }\n";
  }
  return text;
}

TEST(Threads, AStepThatDoesEverythingAtOnceGivesTheSameTraceOnAnyNumberOfThreads) {
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = lang::load_scene_text({{"busy.improv", busy_scene(40)}}, sources, diagnostics);
  ASSERT_TRUE(scene) << diagnostics.render(sources);
  auto directives =
      parse_directives("directives.txt",
                       "1.5 A3 set my \"n\" to 7\n2 A10 \"Wave\"\n3 A21 take \"Tray\"\n"
                       "4 A4 cue { others } to \"Listen\"\n",
                       *scene, sources, diagnostics);
  ASSERT_TRUE(directives) << diagnostics.render(sources);
  for (std::uint64_t seed : kSeeds) expect_the_same_on_any_threads(*scene, seed, 30, *directives);
}

// The crowd of BM_StageStep (bench/crowd_scene.h), 10,000 actors for 10 stage seconds with the
// stage's own grain: the trace, and a digest of every body's pose each second (a trace of every
// pose of every step would be gigabytes).
class PoseDigest final : public Observer {
 public:
  std::uint64_t digest = 0;
  void on_event(const Stage&, const mind::Event&) override {}
  void on_step(const Stage& stage) override {
    if (stage.steps() % 60 != 0) return;
    for (lang::Id a = 0; a < stage.scene().actors.size(); ++a) {
      const anim::Body* body = stage.body(a);
      if (!body) continue;
      for (std::size_t d = 0; d < body->dof_count(); ++d) {
        float value = body->dof(d);
        std::uint32_t bits;
        std::memcpy(&bits, &value, sizeof bits);
        digest = (digest ^ bits) * 0x100000001b3ull;
      }
    }
  }
};

TEST(Threads, TenThousandActorsGiveTheSameTraceOnAnyNumberOfThreads) {
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = lang::load_scene_text(
      {{"crowd.improv", bench::crowd_scene(10000, IMPROV_SOURCE_DIR)}}, sources, diagnostics);
  ASSERT_TRUE(scene) << diagnostics.render(sources);
  std::optional<std::string> one;
  std::uint64_t one_digest = 0;
  for (int threads : kThreads) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    StageOptions options{60, 42, true};
    options.threads = threads;
    char* buffer = nullptr;
    std::size_t size = 0;
    std::FILE* out = open_memstream(&buffer, &size);
    PoseDigest poses;
    {
      Stage stage(*scene, options);
      Trace trace(out, false);
      stage.observe(&trace);
      stage.observe(&poses);
      stage.start();
      for (int i = 0; i < 600; ++i) stage.step();
      trace.flush();
    }
    std::fclose(out);
    std::string trace(buffer, size);
    std::free(buffer);
    if (!one) {
      one = std::move(trace);
      one_digest = poses.digest;
      EXPECT_GT(std::count(one->begin(), one->end(), '\n'), 10000);
      continue;
    }
    EXPECT_TRUE(trace == *one) << "the traces differ (" << trace.size() << " and " << one->size()
                               << " bytes)";
    EXPECT_EQ(poses.digest, one_digest);
  }
}

// The log keeps its own copies of what an event points at: the event it replays is the one
// recorded, though the spans and texts it was emitted with are gone.
TEST(StepLog, ReplaysEventsWithTheirOwnCopiesOfSpansAndTexts) {
  StepLog log;
  {
    std::vector<lang::ObjectRef> candidates = {{lang::ObjectKind::action, 3},
                                               {lang::ObjectKind::action, 5}};
    std::vector<double> weights = {0.25, 0.75};
    std::string warning = "a warning made for the moment";
    log.event({2, mind::Event::Choice{kNoId, candidates, weights, candidates[1]}});
    log.change(PropertyChange{{{lang::ObjectKind::actor, 2}, Symbol{1}, {}}, Value::of(4.0), 2});
    log.event({2, mind::Event::Warning{warning}});
    candidates.assign(2, {});
    weights.assign(2, -1);
    warning.assign(warning.size(), '?');
  }
  EXPECT_EQ(log.pending({{lang::ObjectKind::actor, 2}, Symbol{1}, {}}, 2)->number, 4.0);
  EXPECT_EQ(log.pending({{lang::ObjectKind::actor, 2}, Symbol{1}, {}}, 3), nullptr);
  std::vector<std::string> seen;
  log.replay([&](const auto& entry) {
    using Entry = std::decay_t<decltype(entry)>;
    if constexpr (std::is_same_v<Entry, StepLog::Emitted>) {
      if (const auto* c = std::get_if<mind::Event::Choice>(&entry.event.what)) {
        ASSERT_EQ(c->candidates.size(), 2u);
        EXPECT_EQ(c->candidates[1].id, 5u);
        EXPECT_EQ(c->weights[0], 0.25);
        seen.push_back("choice");
      } else if (const auto* w = std::get_if<mind::Event::Warning>(&entry.event.what)) {
        EXPECT_EQ(w->text, "a warning made for the moment");
        seen.push_back("warning");
      }
    } else if constexpr (std::is_same_v<Entry, StepLog::Written>) {
      seen.push_back("change");
    }
  });
  EXPECT_EQ(seen, (std::vector<std::string>{"choice", "change", "warning"}));
  log.clear();
  EXPECT_TRUE(log.empty());
}

}  // namespace
}  // namespace improv::world
