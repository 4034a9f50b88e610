// Deformation DOFs (deformation.h): targets keep only moved vertices; weights interpolate and
// extrapolate linearly, so SMILE −1 frowns.

#include "rig/deformation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "../anim/test_scene.h"

namespace improv::rig {
namespace {

constexpr float kTolerance = 1e-6f;

TEST(DeformationTarget, StoresOnlyTheVerticesThatMoved) {
  Mesh base{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {0, 1, 2, 2, 1, 3}};
  std::vector<Vec3f> moved = base.vertices;
  moved[2].y += 0.5f;
  moved[3].z -= 0.25f;
  DeformationTarget target = make_target(base, moved);
  ASSERT_EQ(target.vertices.size(), 2u);
  EXPECT_EQ(target.vertices[0], 2u);
  EXPECT_EQ(target.vertices[1], 3u);
  EXPECT_FLOAT_EQ(target.displacements[0].y, 0.5f);
  EXPECT_FLOAT_EQ(target.displacements[1].z, -0.25f);
}

TEST(Face, HasASmileAndABlinkThatMoveFewVertices) {
  Face face = make_face({0.2f, 0.24f, 0.22f});
  EXPECT_GT(face.mesh.vertices.size(), 300u);
  EXPECT_GT(face.smile.vertices.size(), 0u);
  EXPECT_LT(face.smile.vertices.size(), face.mesh.vertices.size() / 10);
  EXPECT_GT(face.blink.vertices.size(), 0u);
  EXPECT_LT(face.blink.vertices.size(), face.mesh.vertices.size() / 10);
}

TEST(Deformation, SmileInterpolatesAndExtrapolatesLinearlyAndMinusOneFrowns) {
  Face face = make_face({0.2f, 0.24f, 0.22f});
  const DeformationTarget targets[] = {face.smile, face.blink};
  std::vector<Vec3f> out(face.mesh.vertices.size());
  auto corner_lift = [&](float smile) {
    const float weights[] = {smile, 0};
    deform(face.mesh, targets, weights, out);
    return out[face.mouth_corner_left].y - face.mesh.vertices[face.mouth_corner_left].y;
  };
  const float full = corner_lift(1);
  EXPECT_GT(full, 0.005f);                                  // a smile lifts the mouth corners
  EXPECT_NEAR(corner_lift(0), 0, kTolerance);               // neutral
  EXPECT_NEAR(corner_lift(0.5f), full / 2, kTolerance);     // half a smile
  EXPECT_NEAR(corner_lift(-1), -full, kTolerance);          // a frown: the corners go down as far
  EXPECT_NEAR(corner_lift(1.5f), 1.5f * full, kTolerance);  // and past a full smile
  // Every vertex is linear in the weight, not only the corner.
  const float minus_one[] = {-1, 0};
  deform(face.mesh, targets, minus_one, out);
  for (std::size_t i = 0; i < face.smile.vertices.size(); ++i) {
    std::uint32_t v = face.smile.vertices[i];
    EXPECT_NEAR(out[v].y, face.mesh.vertices[v].y - face.smile.displacements[i].y, kTolerance);
  }
  // Vertices no target moves stay put.
  const float both[] = {1, 1};
  deform(face.mesh, targets, both, out);
  EXPECT_FLOAT_EQ(out[0].y, face.mesh.vertices[0].y);
}

TEST(Deformation, SmileIsADofActionsDriveBelowZero) {
  auto scene = anim::testing::load(R"(
define ACTION "Get Upset" { SMILE -1 { 0 } }
define ACTION "Grin" { SMILE 0:1 { 1.5 } }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene);
  anim::Body body = scene->body();
  body.apply(anim::testing::select(scene->action("Get Upset"), 0));
  body.step(1, {});
  EXPECT_FLOAT_EQ(anim::testing::dof(body, "SMILE"), -1);
  body.apply(anim::testing::select(scene->action("Grin"), 1));
  body.step(2, {});
  EXPECT_FLOAT_EQ(anim::testing::dof(body, "SMILE"), 1.5f);  // extrapolated past 1
}

}  // namespace
}  // namespace improv::rig
