// No heap allocation in a steady-state stage step: minds, blackboard commit and bodies. This
// file replaces the global allocator to count, so it is an executable of its own.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

#include "crowd_scene.h"
#include "lang/loader.h"
#include "world/stage.h"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace improv::world {
namespace {

TEST(Stage, ASteadyStateStepAllocatesNothing) {
  namespace fs = std::filesystem;
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = lang::load_scene({(fs::path(IMPROV_SOURCE_DIR) / "examples/joke.improv").string()},
                                sources, diagnostics);
  ASSERT_TRUE(scene) << diagnostics.render(sources);
  Stage stage(*scene, {60, 4, true});
  stage.start();
  // Warm up: every script has run, every buffer has grown to its size.
  for (int i = 0; i < 60 * 60; ++i) stage.step();
  long before = allocations.load();
  ASSERT_GT(before, 0) << "the counting allocator is not in use";
  for (int i = 0; i < 60 * 30; ++i) stage.step();
  EXPECT_EQ(allocations.load() - before, 0) << "allocations in 30 s of steps";
}

// Says everything in two seconds, with a mouth that opens and shuts.
class TestSpeaker final : public Speaker {
 public:
  int asked = 0;
  void ask(SpeechRequest) override { ++asked; }
  Speech collect(double) override {
    Speech speech;
    speech.seconds = 2;
    speech.mouth = {{0, 0.5f}, {1, 0.0f}, {1.5, 1.0f}};
    return speech;
  }
};

// With a speaker, too: a say allocates (its text, its mouth shapes), the steps between says
// nothing. The joke is told at 0, 40 and 80 seconds.
TEST(Stage, ASteadyStateStepWithASpeakerAllocatesNothing) {
  namespace fs = std::filesystem;
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = lang::load_scene({(fs::path(IMPROV_SOURCE_DIR) / "examples/joke.improv").string()},
                                sources, diagnostics);
  ASSERT_TRUE(scene) << diagnostics.render(sources);
  TestSpeaker speaker;
  Stage stage(*scene, {60, 4, true});
  stage.speak_with(&speaker);
  stage.start();
  for (int i = 0; i < 60 * 45; ++i) stage.step();
  ASSERT_EQ(speaker.asked, 2);  // at 0 and 40 s: the mouth's buffer has grown
  long before = allocations.load();
  for (int i = 0; i < 60 * 30; ++i) stage.step();
  EXPECT_EQ(speaker.asked, 2);  // no say in these steps
  EXPECT_EQ(allocations.load() - before, 0) << "allocations in 30 s of steps";
}

// On threads too: the minds and bodies of a crowd stepped on a pool (docs/ARCHITECTURE.md,
// "Threads"), each thread's log of what its piece did grown to its size in the warm-up, the
// pool's tasks recycled. The crowd of BM_StageStep (bench/crowd_scene.h), 1,000 actors in
// pieces of 16 or more; on one thread first, as a reference.
TEST(Stage, ASteadyStateStepOnThreadsAllocatesNothing) {
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = lang::load_scene_text(
      {{"crowd.improv", bench::crowd_scene(1000, IMPROV_SOURCE_DIR)}}, sources, diagnostics);
  ASSERT_TRUE(scene) << diagnostics.render(sources);
  for (int threads : {1, 2, 8}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    StageOptions options{60, 4, true};
    options.threads = threads;
    options.grain = 16;
    Stage stage(*scene, options);
    stage.start();
    for (int i = 0; i < 60 * 30; ++i) stage.step();
    long before = allocations.load();
    for (int i = 0; i < 60 * 30; ++i) stage.step();
    EXPECT_EQ(allocations.load() - before, 0) << "allocations in 30 s of steps";
  }
}

}  // namespace
}  // namespace improv::world
