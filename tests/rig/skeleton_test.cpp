// The body's geometry: DOF layout, rotation order and forward kinematics (skeleton.h).

#include "rig/skeleton.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lang/loader.h"

namespace improv::rig {
namespace {

constexpr float kTolerance = 1e-5f;

std::optional<lang::Scene> humanoid_scene() {
  SourceSet sources;
  Diagnostics diagnostics;
  return lang::load_scene_text({{"t.improv", "define ACTOR \"Otto\" { }"}}, sources, diagnostics);
}

TEST(Skeleton, LaysOutSixDofsAPartThenTheDeformations) {
  auto scene = humanoid_scene();
  ASSERT_TRUE(scene);
  Skeleton skeleton(*scene, scene->models[scene->actors[0].model]);
  EXPECT_EQ(skeleton.part_count(), 16u);
  EXPECT_EQ(skeleton.dof_count(), 16u * 6 + 3);
  EXPECT_EQ(skeleton.dof_name(0), "PELVIS.pitch");
  EXPECT_EQ(skeleton.dof_name(5), "PELVIS.z");
  EXPECT_EQ(skeleton.dof_name(96), "SMILE");
  EXPECT_EQ(skeleton.dof_name(97), "BLINK");
  EXPECT_EQ(skeleton.dof_name(98), "MOUTH");
  std::uint32_t hand = skeleton.find_dof(scene->names.find("R_HAND"), lang::DofKind::x);
  EXPECT_EQ(skeleton.dof_name(hand), "R_HAND.x");
  EXPECT_EQ(skeleton.find_dof(scene->names.find("SMILE"), lang::DofKind::deform), 96u);
}

TEST(Skeleton, FindsEveryPartsDofsByTheOneLayout) {
  auto scene = humanoid_scene();
  ASSERT_TRUE(scene);
  const lang::Model& model = scene->models[scene->actors[0].model];
  Skeleton skeleton(*scene, model);
  for (std::size_t p = 0; p < skeleton.part_count(); ++p) {
    for (std::uint32_t axis = 0; axis < kDofsPerPart; ++axis) {
      const std::uint32_t dof = part_dof(p, axis);
      EXPECT_EQ(skeleton.find_dof(scene->names.find(model.body.parts[p].name),
                                  static_cast<lang::DofKind>(axis)),
                dof);
      EXPECT_EQ(part_of_dof(dof), p);
      EXPECT_EQ(axis_of_dof(dof), axis);
      EXPECT_TRUE(skeleton.is_part_dof(dof));
      EXPECT_EQ(skeleton.is_position_dof(dof), axis >= kFirstPositionAxis);
    }
    EXPECT_EQ(skeleton.dof_name(rotation_dof(p)), model.body.parts[p].name + ".pitch");
    EXPECT_EQ(skeleton.dof_name(position_dof(p)), model.body.parts[p].name + ".x");
  }
  EXPECT_EQ(first_deform_dof(skeleton.part_count()), 96u);
  EXPECT_FALSE(skeleton.is_part_dof(96));
  EXPECT_FALSE(skeleton.is_position_dof(96));
}

TEST(Rotation, IsPitchThenRollThenYaw) {
  Mat3 expected = rotation_from_angles(30, 0, 0) * rotation_from_angles(0, 20, 0) *
                  rotation_from_angles(0, 0, 10);
  Mat3 r = rotation_from_angles(30, 20, 10);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(r.m[i], expected.m[i], kTolerance);
  // Right-handed: a positive pitch tips +y towards +z (a bow), a positive roll swings -y
  // towards +x, a positive yaw turns +z towards +x.
  Vec3f bowed = rotation_from_angles(90, 0, 0) * Vec3f{0, 1, 0};
  EXPECT_NEAR(bowed.z, 1, kTolerance);
  Vec3f rolled = rotation_from_angles(0, 90, 0) * Vec3f{0, -1, 0};
  EXPECT_NEAR(rolled.x, 1, kTolerance);
  Vec3f turned = rotation_from_angles(0, 0, 90) * Vec3f{0, 0, 1};
  EXPECT_NEAR(turned.x, 1, kTolerance);
}

TEST(Rotation, AnglesComeBackFromTheMatrix) {
  for (float pitch : {-170.0f, -40.0f, 0.0f, 25.0f, 120.0f}) {
    for (float roll : {-80.0f, 0.0f, 35.0f}) {
      for (float yaw : {-150.0f, 0.0f, 60.0f}) {
        auto angles = angles_from_rotation(rotation_from_angles(pitch, roll, yaw));
        EXPECT_NEAR(angles[0], pitch, 1e-3f);
        EXPECT_NEAR(angles[1], roll, 1e-3f);
        EXPECT_NEAR(angles[2], yaw, 1e-3f);
      }
    }
  }
}

TEST(ForwardKinematics, PlacesEveryJointFromItsParent) {
  auto scene = humanoid_scene();
  ASSERT_TRUE(scene);
  Skeleton skeleton(*scene, scene->models[scene->actors[0].model]);
  std::vector<Mat3> local(skeleton.part_count());
  std::vector<Transform> placed(skeleton.part_count());
  forward_kinematics(skeleton, local, skeleton.rest_offset(0), placed);
  std::uint32_t hand = skeleton.find_part(scene->names.find("R_HAND"));
  // Rest pose: pelvis .95 up, chest +.07, shoulder (-.21, +.37), elbow -.3, wrist -.27.
  EXPECT_NEAR(placed[hand].translation.x, -0.21f, kTolerance);
  EXPECT_NEAR(placed[hand].translation.y, 0.95f + 0.07f + 0.37f - 0.3f - 0.27f, kTolerance);
  // Raise the right upper arm sideways (roll -90): the hand goes out to -x at shoulder height.
  std::uint32_t upper = skeleton.find_part(scene->names.find("R_UP_ARM"));
  local[upper] = rotation_from_angles(0, -90, 0);
  forward_kinematics(skeleton, local, skeleton.rest_offset(0), placed);
  EXPECT_NEAR(placed[hand].translation.x, -0.21f - 0.57f, kTolerance);
  EXPECT_NEAR(placed[hand].translation.y, 0.95f + 0.07f + 0.37f, kTolerance);
}

}  // namespace
}  // namespace improv::rig
