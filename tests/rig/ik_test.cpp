// Inverse kinematics (ik.h): positional DOFs reach their targets and keep the chain connected.

#include "rig/ik.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lang/loader.h"

namespace improv::rig {
namespace {

constexpr float kMillimetre = 1e-3f;

struct Rig {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;
  Skeleton skeleton;
  std::vector<Mat3> local;
  std::vector<Transform> placed;

  explicit Rig(const std::string& text, const char* model = "humanoid") {
    scene = lang::load_scene_text({{"t.improv", text}}, sources, diagnostics);
    if (!scene) return;
    for (const lang::Model& m : scene->models) {
      if (scene->names.text(m.name) == model) skeleton = Skeleton(*scene, m);
    }
    local.assign(skeleton.part_count(), Mat3{});
    placed.assign(skeleton.part_count(), Transform{});
    forward_kinematics(skeleton, local, skeleton.rest_offset(0), placed);
  }
  std::uint32_t part(const char* name) const { return skeleton.find_part(scene->names.find(name)); }
  float bone(std::uint32_t from, std::uint32_t to) const {
    return length(placed[to].translation - placed[from].translation);
  }
  // Forward kinematics again from the local rotations alone: the chain is connected when it
  // agrees with the solver's own transforms.
  void expect_consistent() {
    std::vector<Transform> again(skeleton.part_count());
    forward_kinematics(skeleton, local, placed[0].translation, again);
    for (std::size_t p = 0; p < again.size(); ++p) {
      EXPECT_LT(length(again[p].translation - placed[p].translation), 1e-5f) << "part " << p;
    }
  }
};

constexpr const char* kTentacle = R"(
define MODEL "tentacle"
{
  part BASE at 0 0 0 size .2 .1 .2
  part S1 on BASE at 0 .1 0
  part S2 on S1 at 0 .2 0
  part S3 on S2 at 0 .2 0
  part S4 on S3 at 0 .2 0
  part TIP on S4 at 0 .2 0
}
)";

TEST(IkChain, IsTheLimbAboveThePart) {
  Rig human("");
  ASSERT_TRUE(human.scene);
  IkChain hand = make_chain(human.skeleton, human.part("R_HAND"));
  ASSERT_EQ(hand.joint_count, 2u);
  EXPECT_EQ(hand.joints[0], human.part("R_UP_ARM"));
  EXPECT_EQ(hand.joints[1], human.part("R_LO_ARM"));
  IkChain head = make_chain(human.skeleton, human.part("HEAD"));
  ASSERT_EQ(head.joint_count, 2u);
  EXPECT_EQ(head.joints[0], human.part("CHEST"));
  Rig squid(kTentacle, "tentacle");
  ASSERT_TRUE(squid.scene);
  EXPECT_EQ(make_chain(squid.skeleton, squid.part("TIP")).joint_count, 4u);
}

TEST(TwoBoneIk, MeetsAReachableTargetAndKeepsTheBones) {
  Rig rig("");
  ASSERT_TRUE(rig.scene);
  std::uint32_t upper = rig.part("R_UP_ARM"), lower = rig.part("R_LO_ARM"),
                hand = rig.part("R_HAND");
  IkChain chain = make_chain(rig.skeleton, hand);
  for (Vec3f target : {Vec3f{-0.35f, 1.2f, 0.35f}, Vec3f{-0.1f, 1.5f, 0.3f},
                       Vec3f{-0.5f, 1.0f, -0.1f}, Vec3f{-0.21f, 0.85f, 0.0f}}) {
    solve_ik(rig.skeleton, chain, target, rig.local, rig.placed);
    EXPECT_LT(length(rig.placed[hand].translation - target), kMillimetre);
    EXPECT_NEAR(rig.bone(upper, lower), 0.30f, 1e-5f);
    EXPECT_NEAR(rig.bone(lower, hand), 0.27f, 1e-5f);
    rig.expect_consistent();
  }
  // Out of reach: as far as the straight arm goes, towards the target.
  Vec3f shoulder = rig.placed[upper].translation;
  solve_ik(rig.skeleton, chain, Vec3f{-2, 1.39f, 0}, rig.local, rig.placed);
  EXPECT_NEAR(length(rig.placed[hand].translation - shoulder), 0.57f, 1e-3f);
  EXPECT_LT(rig.placed[hand].translation.x, shoulder.x - 0.56f);
}

TEST(Fabrik, MeetsAReachableTargetWithinItsJointLimits) {
  Rig rig(kTentacle, "tentacle");
  ASSERT_TRUE(rig.scene);
  std::uint32_t tip = rig.part("TIP");
  IkChain chain = make_chain(rig.skeleton, tip);
  FabrikOptions options;
  options.max_bend_degrees = 60;
  for (Vec3f target :
       {Vec3f{0.3f, 0.5f, 0.2f}, Vec3f{-0.4f, 0.3f, 0.1f}, Vec3f{0.1f, 0.8f, -0.2f}}) {
    solve_ik(rig.skeleton, chain, target, rig.local, rig.placed, options);
    EXPECT_LT(length(rig.placed[tip].translation - target), kMillimetre);
    for (std::uint32_t i = 0; i < chain.joint_count; ++i) {
      std::uint32_t end = i + 1 < chain.joint_count ? chain.joints[i + 1] : tip;
      EXPECT_NEAR(rig.bone(chain.joints[i], end), 0.2f, 1e-5f);
      if (i > 0) {  // no joint bends past its limit
        Vec3f before = normalize(rig.placed[chain.joints[i]].translation -
                                 rig.placed[chain.joints[i - 1]].translation);
        Vec3f after =
            normalize(rig.placed[end].translation - rig.placed[chain.joints[i]].translation);
        EXPECT_LE(std::acos(std::fmin(1.0f, dot(before, after))) * 180 / 3.14159265f, 60.5f);
      }
    }
    rig.expect_consistent();
  }
}

}  // namespace
}  // namespace improv::rig
