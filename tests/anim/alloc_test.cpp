// "No heap allocation in a steady-state body step" (issue 3, Speed). This executable replaces the
// global operator new to count allocations, so it is built on its own (tests/anim/CMakeLists.txt).

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "test_scene.h"

// The replacements pair malloc with free; GCC cannot see that every pointer here came from them.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace improv::anim {
namespace {

using testing::load;
using testing::select;
using testing::select_to;

TEST(BodyStep, AllocatesNothingInSteadyState) {
  auto scene = load(R"(
define GROUP "Stances" of actions { "Stand" "Walk" "Walk to" }
define GROUP "Gestures" of actions { "None" "Talk" "Reach" "Sides" "Behind" }
define GROUP "Momentary" of actions { "Nothing" "bow" "Turn" }
define BUFFER "Sides" for "Behind"
define ACTION "Stand" { CHEST -2:2 -2:2 -3:3 { N0 N1 N0 } BLINK 0:1 { max(0, N2 * 4 - 3) } }
define ACTION "Walk" { tempo 1 R_UP_LEG -25:25 0 0 { .5 + .5 * sin(2 * pi * t) 0 0 } }
define ACTION "Walk to" { tempo 1.2 L_UP_LEG -25:25 0 0 { .5 + .5 * sin(2 * pi * t) 0 0 } moves to it }
define ACTION "None" { }
define ACTION "Talk" { R_UP_ARM 25:55 0 -35:65 { N0 0 N0 } R_LO_ARM 55:95 0 0 { N1 0 0 }
  weighted by { clamp(my "mood" + N3, 0, 1) } }
define ACTION "Reach" { R_HAND.x -.14 { 0 } R_HAND.y .38:.48 { N0 } R_HAND.z .35 { 0 } }
define ACTION "Sides" { R_UP_ARM 0 -8 0 { 0 0 0 } }
define ACTION "Behind" { R_UP_ARM 30 -20 0 { 0 0 0 } SMILE -1:1 { my "mood" } }
define ACTION "Nothing" { }
define ACTION "bow" { CHEST 0:45 0 0 { sin(pi * t / 2) 0 0 } lasts 2 seconds }
define ACTION "Turn" { turns toward it }
define ACTOR "Otto" { "mood" is .5 }
)");
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  double mood = 0.3;
  PropertyReader reader{&mood, [](void* context, const lang::PropertyRef&) {
                          return *static_cast<double*>(context);
                        }};
  auto run = [&](double from) {
    body.apply(select(scene->action("Walk"), from));
    body.apply(select(scene->action("Talk"), from + 0.1));
    for (int frame = 0; frame < 600; ++frame) {
      double t = from + frame / 60.0;
      if (frame == 60) body.apply(select(scene->action("Reach"), t));
      if (frame == 120) body.apply(select(scene->action("bow"), t));
      if (frame == 150) body.apply(select(scene->action("Behind"), t));
      if (frame == 200) body.apply(select_to(scene->action("Walk to"), t, {3, 0, 1}));
      if (frame == 260) body.apply(select_to(scene->action("Turn"), t, {-2, 0, 0}));
      if (frame == 300) body.apply(select(scene->action("Talk"), t));
      body.step(t, reader);
    }
  };
  run(0);  // warm up: anything lazily sized is sized now
  counting = true;
  run(10);
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
}

}  // namespace
}  // namespace improv::anim
