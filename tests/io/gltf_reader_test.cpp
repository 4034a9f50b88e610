#include "io/gltf_reader.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "gltf_builder.h"

namespace improv::io {
namespace {

using testing::GltfBuilder;

constexpr double kHalf = 0.70710678118654752;  // sin 45°, cos 45°

// Hips at 1 m; a spine; a left arm whose node is turned 90° about z at rest, so its forearm,
// 0.3 m along the arm's own x, sits 0.3 m above it in the model; a mesh on the hips. The
// animation "Bend" turns the forearm 90° about its own y (the model's -x) over a second.
GltfBuilder arm() {
  GltfBuilder b;
  const int hips = b.node("Hips", {0, 1, 0});
  const int spine = b.node("Spine", {0, 0.3, 0}, hips);
  const int arm = b.node("LeftArm", {0.2, 0.2, 0}, spine, {0, 0, kHalf, kHalf});
  const int fore = b.node("LeftForeArm", {0.3, 0, 0}, arm);
  b.skin({hips, spine, arm, fore});
  b.mesh(hips);
  b.animation("Bend", {{fore, "rotation", {0, 1}, {0, 0, 0, 1, 0, float(kHalf), 0, float(kHalf)}}});
  return b;
}

struct Read {
  Diagnostics diagnostics;
  std::optional<motion::Imported> imported;
  Read(std::string_view name, const std::string& bytes, const GltfLimits& limits = {}) {
    FileReader none = [](const std::string&, std::string& why) -> std::optional<std::string> {
      why = "no such file";
      return std::nullopt;
    };
    imported = read_gltf(name, bytes, none, {}, diagnostics, limits);
  }
  std::string error() const {
    return diagnostics.all().empty() ? "" : diagnostics.all().front().message;
  }
};

void expect_quat(const motion::Quat& q, double w, double x, double y, double z) {
  const double sign = q.w * w + q.x * x + q.y * y + q.z * z < 0 ? -1 : 1;  // q and -q are one turn
  EXPECT_NEAR(sign * q.w, w, 1e-5);
  EXPECT_NEAR(sign * q.x, x, 1e-5);
  EXPECT_NEAR(sign * q.y, y, 1e-5);
  EXPECT_NEAR(sign * q.z, z, 1e-5);
}

TEST(GltfReader, TheSkinsJointsAreTheModelsPartsPlacedByTheirRestPositions) {
  for (bool binary : {false, true}) {
    const GltfBuilder b = arm();
    Read r(binary ? "arm.glb" : "arm.gltf", binary ? b.glb() : b.gltf());
    ASSERT_TRUE(r.imported) << r.error();
    const motion::Model& model = *r.imported->model;
    ASSERT_EQ(model.parts.size(), 4u);
    EXPECT_EQ(model.parts[0].name, "Hips");
    EXPECT_EQ(model.parts[0].parent, motion::kNoPart);
    EXPECT_EQ(model.parts[3].name, "LeftForeArm");
    EXPECT_EQ(model.parts[3].parent, 2u);
    EXPECT_NEAR(model.parts[0].at.y, 1, 1e-9);
    // The forearm is 0.3 m along the arm's turned x: straight up in the model.
    EXPECT_NEAR(model.parts[3].at.x, 0, 1e-9);
    EXPECT_NEAR(model.parts[3].at.y, 0.3, 1e-9);
    ASSERT_TRUE(model.mesh);
    EXPECT_EQ(model.mesh->files.front().uri, binary ? "arm.glb" : "arm.gltf");
    EXPECT_EQ(model.mesh->nodes, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  }
}

TEST(GltfReader, AnAnimationIsAClipOfTurnsFromTheRestPoseKeysAtKeyTimesSlerpBetween) {
  Read r("arm.gltf", arm().gltf());
  ASSERT_TRUE(r.imported) << r.error();
  ASSERT_EQ(r.imported->clips.size(), 1u);
  const motion::Clip& clip = *r.imported->clips[0];
  EXPECT_EQ(clip.name, "Bend");
  ASSERT_EQ(clip.joints.size(), 4u);
  EXPECT_EQ(clip.joints[3].name, "LeftForeArm");
  // Keys at 0 and 1 s lie on 24 frames a second.
  EXPECT_NEAR(clip.frame_time, 1.0 / 24, 1e-12);
  ASSERT_EQ(clip.frame_count, 25u);
  EXPECT_NEAR(clip.duration(), 1, 1e-12);
  expect_quat(clip.rotation(0, 3), 1, 0, 0, 0);
  // 90° about the forearm's own y, which the arm's rest turn makes the model's -x.
  expect_quat(clip.rotation(24, 3), kHalf, -kHalf, 0, 0);
  // Half way: 45° about the same axis.
  expect_quat(clip.rotation(12, 3), std::cos(M_PI / 8), -std::sin(M_PI / 8), 0, 0);
  expect_quat(clip.rotation(12, 2), 1, 0, 0, 0);  // the arm does not move
  EXPECT_NEAR(clip.root_positions[24].y, 1, 1e-9);
}

TEST(GltfReader, StepAndCubicSplineKeysAndTranslationsOfTheRoot) {
  GltfBuilder b;
  const int hips = b.node("Hips", {0, 1, 0});
  b.node("Head", {0, 0.6, 0}, hips);
  b.animation("Hop",
              {{hips, "translation", {0, 0.5, 1}, {0, 1, 0, 0, 1.2f, 0, 0.5f, 1, 0}, "STEP"}});
  // Cubic spline: in-tangent, value, out-tangent a key; flat tangents ease in and out.
  b.animation("Slide", {{hips,
                         "translation",
                         {0, 1},
                         {0, 0, 0, 0, 1, 0, 0, 0, 0,  //
                          0, 0, 0, 2, 1, 0, 0, 0, 0},
                         "CUBICSPLINE"}});
  Read r("hop.gltf", b.gltf());
  ASSERT_TRUE(r.imported) << r.error();
  const motion::Clip& hop = *r.imported->clips[0];
  EXPECT_NEAR(hop.frame_time, 1.0 / 24, 1e-12);
  EXPECT_NEAR(hop.root_positions[11].y, 1, 1e-6);  // the first key held until the second
  EXPECT_NEAR(hop.root_positions[12].y, 1.2, 1e-6);
  EXPECT_NEAR(hop.root_positions[24].x, 0.5, 1e-6);
  const motion::Clip& slide = *r.imported->clips[1];
  EXPECT_NEAR(slide.root_positions[12].x, 1, 1e-6);      // half way by symmetry
  EXPECT_NEAR(slide.root_positions[6].x, 0.3125, 1e-6);  // 2 · (3u² − 2u³) at u = 1/4
}

TEST(GltfReader, WithoutASkinEveryNodeIsAPartAndSeveralRootsHangOnOne) {
  GltfBuilder b;
  b.node("Body", {0, 0.5, 0});
  b.node("Lid", {0, 1, 0});
  b.node("Lid", {0, 1.5, 0});
  Read r("box.gltf", b.gltf());
  ASSERT_TRUE(r.imported) << r.error();
  const motion::Model& model = *r.imported->model;
  ASSERT_EQ(model.parts.size(), 4u);
  EXPECT_EQ(model.parts[0].name, "root");
  EXPECT_EQ(model.parts[2].name, "Lid");
  EXPECT_EQ(model.parts[3].name, "Lid_2");
  EXPECT_EQ(model.parts[3].parent, 0u);
  EXPECT_FALSE(model.mesh);  // no mesh: the page draws the parts
  EXPECT_TRUE(r.imported->clips.empty());
}

TEST(GltfReader, BrokenAndHostileFilesAreOneClearErrorEach) {
  auto error = [](std::string_view name, const std::string& bytes, const GltfLimits& limits = {}) {
    Read r(name, bytes, limits);
    EXPECT_FALSE(r.imported) << name;
    EXPECT_EQ(r.diagnostics.all().size(), 1u) << name;
    return r.error();
  };
  const std::string glb = arm().glb();
  EXPECT_EQ(error("arm.glb", glb.substr(0, glb.size() - 10)),
            fmt::format("cannot import arm.glb: it is truncated: its header says {} bytes, the "
                        "file has {}",
                        glb.size(), glb.size() - 10));
  EXPECT_EQ(error("arm.glb", "glTX" + glb.substr(4)),
            "cannot import arm.glb: it is not a binary glTF: it does not start with glTF");
  EXPECT_EQ(error("arm.glb", "glT"),
            "cannot import arm.glb: it is too short for a binary glTF (.glb)");
  EXPECT_NE(error("arm.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [")
                .find("its JSON is malformed"),
            std::string::npos);
  EXPECT_NE(error("arm.gltf", R"({"asset": {"version": "1.0"}, "nodes": [{}]})")
                .find("it is glTF 1.0; only 2.0 is read"),
            std::string::npos);
  {  // a cycle
    GltfBuilder b = arm();
    b.json()["nodes"][0]["children"] = {1};
    b.json()["nodes"][1]["children"] = {2};
    b.json()["nodes"][2]["children"] = {3};
    b.json()["nodes"][3]["children"] = {0};
    EXPECT_EQ(error("arm.gltf", b.gltf()),
              "cannot import arm.gltf: node 0 is its own ancestor (a cycle)");
  }
  {  // NaN keys
    GltfBuilder b = arm();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    b.animation("Broken", {{3, "rotation", {0, 1}, {0, 0, 0, 1, nan, 0, 0, 1}}});
    EXPECT_EQ(error("arm.gltf", b.gltf()),
              "cannot import arm.gltf: accessor 4 (animation 1's channel 0's values) holds a value "
              "that is not finite");
  }
  {  // keys reaching past the buffer
    GltfBuilder b = arm();
    b.json()["accessors"][1]["count"] = 1000;
    EXPECT_EQ(error("arm.gltf", b.gltf()),
              "cannot import arm.gltf: accessor 1 (animation 0's channel 0's times) reaches past "
              "the end of its buffer");
  }
  {  // scales that multiply up past any stage
    GltfBuilder b = arm();
    for (int n = 0; n < 4; ++n) b.json()["nodes"][n]["scale"] = {1e6, 1e6, 1e6};
    EXPECT_EQ(error("arm.gltf", b.gltf()),
              "cannot import arm.gltf: node 1 lies too far away (more than 10000000 from the "
              "origin, or scaled more than that)");
  }
  {  // a joint the file does not have
    GltfBuilder b = arm();
    b.json()["skins"][0]["joints"].push_back(99);
    EXPECT_EQ(error("arm.gltf", b.gltf()),
              "cannot import arm.gltf: skin 0 names joint node 99, which the file does not have");
  }
  {  // 10⁶ joints, and 200,000
    std::string many = R"({"asset": {"version": "2.0"}, "nodes": [{})";
    for (int i = 1; i < 1000000; ++i) many += ",{}";
    EXPECT_EQ(error("many.gltf", many + "]}"),
              "cannot import many.gltf: its JSON holds more than 1000000 values");
    many.resize(many.size() - 3 * 800000);
    EXPECT_EQ(error("many.gltf", many + "]}"),
              "cannot import many.gltf: it has 200000 nodes; at most 65536 are read");
    GltfLimits small;
    small.max_joints = 3;
    EXPECT_EQ(error("arm.gltf", arm().gltf(), small),
              "cannot import arm.gltf: it has 4 joints; a model has at most 3");
  }
  {  // an animation too long for the limits
    GltfBuilder b = arm();
    b.animation("Long", {{3, "rotation", {0, 3000}, {0, 0, 0, 1, 0, 0, 0, 1}}});
    GltfLimits limits;
    limits.max_frames = 1000;
    EXPECT_EQ(error("arm.gltf", b.gltf(), limits),
              "cannot import arm.gltf: animation 1 is too long: 72001 frames of 4 nodes");
  }
}

TEST(GltfReader, TheFilesItNamesComeThroughTheReaderAndAreKeptForTheViewer) {
  const GltfBuilder b = arm();
  nlohmann::json doc = nlohmann::json::parse(b.gltf());
  doc["buffers"][0]["uri"] = "arm.bin";
  std::vector<std::string> asked;
  FileReader reader = [&](const std::string& uri, std::string& why) -> std::optional<std::string> {
    asked.push_back(uri);
    if (uri == "arm.bin") return b.buffer();
    why = "no such file";
    return std::nullopt;
  };
  Diagnostics diagnostics;
  auto imported = read_gltf("arm.gltf", doc.dump(), reader, {}, diagnostics);
  ASSERT_TRUE(imported) << diagnostics.all().front().message;
  const motion::Mesh& mesh = *imported->model->mesh;
  ASSERT_EQ(mesh.files.size(), 2u);
  EXPECT_EQ(mesh.files[1].uri, "arm.bin");
  EXPECT_EQ(mesh.files[1].bytes, b.buffer());
  EXPECT_EQ(imported->clips.size(), 1u);

  doc["buffers"][0]["uri"] = "missing.bin";
  asked.clear();
  EXPECT_FALSE(read_gltf("arm.gltf", doc.dump(), reader, {}, diagnostics));
  ASSERT_EQ(diagnostics.all().size(), 1u);
  EXPECT_EQ(
      diagnostics.all()[0].message,
      "cannot import arm.gltf: it names a file that cannot be read: missing.bin: no such file");
  for (const std::string& uri : asked) EXPECT_EQ(uri, "missing.bin");
}

}  // namespace
}  // namespace improv::io
