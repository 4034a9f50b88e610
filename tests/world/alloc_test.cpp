// No heap allocation in a steady-state stage step: minds, blackboard commit and bodies. This
// file replaces the global allocator to count, so it is an executable of its own.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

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

}  // namespace
}  // namespace improv::world
