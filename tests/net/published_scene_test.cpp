// The `scene` key (src/net/published_scene.h, docs/NETWORK.md): the files of a reloaded scene
// as a mind node publishes them, read back by every node and loaded from their text alone —
// never from disk, whatever another node sends.

#include "net/published_scene.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../io/gltf_builder.h"
#include "base/base64.h"
#include "io/motion_files.h"
#include "lang/loader.h"
#include "net/stage_record.h"

namespace improv::net {
namespace {

namespace fs = std::filesystem;

class NetPublishedScene : public ::testing::Test {
 protected:
  void SetUp() override {
    folder = fs::temp_directory_path() / ("improv-published-" + std::to_string(getpid()));
    fs::remove_all(folder);
    fs::create_directories(folder / "parts");
  }
  void TearDown() override { fs::remove_all(folder); }
  void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

  fs::path folder;
};

// Loads a published scene into `folder` from its value alone, as another node does.
std::optional<lang::Scene> load_published(const PublishedScene& published, const fs::path& folder,
                                          SourceSet& sources, Diagnostics& diagnostics) {
  const lang::FileOverlay files = published.overlay(folder.string());
  io::MotionFiles motion(sources, files);
  return lang::load_scene_from(published.paths(folder.string()), files, sources, diagnostics,
                               nullptr, &motion);
}

constexpr const char* kMain = R"(include "parts/arms.improv"
define GROUP "Life" of scripts { "Go" }
define SCRIPT "Go" { { "Raise" } }
define ACTOR "Otto" { }
)";
constexpr const char* kArms = R"(define GROUP "Arms" of actions { "Rest" "Raise" }
define ACTION "Rest" { }
define ACTION "Raise" { R_UP_ARM 30 0 0 { 0 0 0 } }
)";

TEST_F(NetPublishedScene, ASceneWithItsIncludesLoadsAgainFromItsTextAloneInAnotherFolder) {
  write(folder / "scene.improv", kMain);
  write(folder / "parts" / "arms.improv", kArms);
  SourceSet sources;
  Diagnostics diagnostics;
  const std::string first = (folder / "scene.improv").string();
  ASSERT_TRUE(lang::load_scene({first}, sources, diagnostics));
  Result<PublishedScene> published = PublishedScene::of(sources, {first});
  ASSERT_TRUE(published) << published.error().text;
  EXPECT_EQ(published->scene, scene_digest(sources));
  EXPECT_EQ(published->load, std::vector<std::string>{"scene.improv"});
  ASSERT_EQ(published->files.size(), 2u);
  EXPECT_EQ(published->files[0].path, "scene.improv");
  EXPECT_EQ(published->files[1].path, "parts/arms.improv");

  std::optional<PublishedScene> back = PublishedScene::parse(published->to_json());
  ASSERT_TRUE(back);
  EXPECT_EQ(back->scene, published->scene);
  EXPECT_EQ(back->load, published->load);
  // Another node's folder, where its own copies say something else: the published text wins.
  const fs::path other = folder / "other";
  fs::create_directories(other / "parts");
  write(other / "scene.improv", "define ACTOR \"Elli\" { }\n");
  SourceSet again;
  Diagnostics errors;
  auto scene = load_published(*back, other, again, errors);
  ASSERT_TRUE(scene) << errors.render(again);
  EXPECT_NE(scene->actor_named("Otto"), lang::kNoId);
  EXPECT_EQ(scene->actor_named("Elli"), lang::kNoId);
  EXPECT_EQ(scene_digest(again), published->scene);
}

TEST_F(NetPublishedScene, ABinaryModelGoesAsBase64AndLoadsAgainWithItsMeshAndAnimation) {
  testing::GltfBuilder arm;
  const int hips = arm.node("Hips", {0, 1, 0});
  const int head = arm.node("Head", {0, 0.6, 0}, hips);
  arm.mesh(hips);
  arm.animation("Nod", {{head, "rotation", {0, 1}, {0, 0, 0, 1, 0.5f, 0, 0, 0.8660254f}}});
  const std::string glb = arm.glb();
  write(folder / "scene.improv", R"(define MODEL "arm" from "arm.glb"
define ACTION "Nod" from "arm.glb"
define ACTOR "Robo" { model "arm" }
)");
  std::ofstream(folder / "arm.glb", std::ios::binary) << glb;
  SourceSet sources;
  Diagnostics diagnostics;
  const std::string first = (folder / "scene.improv").string();
  io::MotionFiles read(sources);
  ASSERT_TRUE(lang::load_scene({first}, sources, diagnostics, nullptr, &read))
      << diagnostics.render(sources);
  Result<PublishedScene> published = PublishedScene::of(sources, {first});
  ASSERT_TRUE(published) << published.error().text;
  const nlohmann::json value = nlohmann::json::parse(published->to_json());
  ASSERT_EQ(value["files"].size(), 2u);
  EXPECT_EQ(value["files"][1]["path"], "arm.glb");
  EXPECT_FALSE(value["files"][1].contains("text"));
  EXPECT_EQ(base64::decode(value["files"][1]["base64"].get<std::string>()), glb);

  std::optional<PublishedScene> back = PublishedScene::parse(published->to_json());
  ASSERT_TRUE(back);
  const fs::path other = folder / "other";  // where no copy of the model is
  fs::create_directories(other);
  SourceSet again;
  Diagnostics errors;
  auto scene = load_published(*back, other, again, errors);
  ASSERT_TRUE(scene) << errors.render(again);
  const lang::Model& model = scene->models[scene->actors[scene->actor_named("Robo")].model];
  ASSERT_EQ(model.body.parts.size(), 2u);
  ASSERT_TRUE(model.body.mesh);
  EXPECT_EQ(model.body.mesh->files.front().bytes, glb);
  EXPECT_EQ(scene_digest(again), published->scene);

  // Base64 that is not, or a file with both text and base64, is refused.
  nlohmann::json broken = value;
  broken["files"][1]["base64"] = "not base64!";
  EXPECT_FALSE(PublishedScene::parse(broken.dump()));
  broken = value;
  broken["files"][1]["text"] = "x";
  EXPECT_FALSE(PublishedScene::parse(broken.dump()));
}

TEST_F(NetPublishedScene, AnIncludeOrAMotionFileItLacksIsAnErrorAndNoFileIsRead) {
  // The node's folder holds a file the published text names but does not carry.
  write(folder / "secret.improv", "define ACTOR \"TopSecretName\" { }\n");
  write(folder / "walk.bvh", "HIERARCHY\n");
  PublishedScene published;
  published.load = {"scene.improv"};
  published.files = {{"scene.improv",
                      "include \"secret.improv\"\n"
                      "define ACTION \"Walk\" from \"walk.bvh\"\n"
                      "define ACTOR \"Otto\" { }\n"}};
  std::optional<PublishedScene> back = PublishedScene::parse(published.to_json());
  ASSERT_TRUE(back);
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = load_published(*back, folder, sources, diagnostics);
  EXPECT_FALSE(scene);
  const std::string report = diagnostics.render(sources);
  EXPECT_NE(report.find("secret.improv is not one of the scene's files"), std::string::npos)
      << report;
  EXPECT_NE(report.find("walk.bvh is not one of the scene's files"), std::string::npos) << report;
  EXPECT_EQ(report.find("TopSecretName"), std::string::npos) << report;
  for (std::uint32_t i = 0; i < sources.size(); ++i) {
    EXPECT_EQ(sources.file(i).text().find("TopSecretName"), std::string::npos);
    EXPECT_EQ(sources.file(i).text().find("HIERARCHY"), std::string::npos);
  }
}

TEST_F(NetPublishedScene, AFileOutsideTheFirstFilesFolderIsNotPublished) {
  write(folder / "parts" / "scene.improv", "include \"../shared.improv\"\n");
  write(folder / "shared.improv", "define ACTOR \"Otto\" { }\n");
  SourceSet sources;
  Diagnostics diagnostics;
  const std::string first = (folder / "parts" / "scene.improv").string();
  ASSERT_TRUE(lang::load_scene({first}, sources, diagnostics));
  Result<PublishedScene> published = PublishedScene::of(sources, {first});
  ASSERT_FALSE(published);
  EXPECT_NE(published.error().text.find("shared.improv is outside"), std::string::npos)
      << published.error().text;
}

TEST_F(NetPublishedScene, TooLargeAScenePublishesNothing) {
  write(folder / "scene.improv",
        "define ACTOR \"Otto\" { }\n-- " + std::string(PublishedScene::kMaxBytes, 'x') + "\n");
  SourceSet sources;
  Diagnostics diagnostics;
  const std::string first = (folder / "scene.improv").string();
  ASSERT_TRUE(lang::load_scene({first}, sources, diagnostics)) << diagnostics.render(sources);
  Result<PublishedScene> published = PublishedScene::of(sources, {first});
  ASSERT_FALSE(published);
  EXPECT_NE(published.error().text.find("more than the"), std::string::npos);
}

TEST(NetPublishedSceneValue, AValueThatNamesAPathOutsideItsFolderOrIsMalformedIsRefused) {
  auto value = [](const std::string& path, const std::string& load) {
    return nlohmann::json{{"scene", "0123456789abcdef"},
                          {"load", {load}},
                          {"files", {{{"path", path}, {"text", "x"}}}}}
        .dump();
  };
  EXPECT_TRUE(PublishedScene::parse(value("a.improv", "a.improv")));
  EXPECT_TRUE(PublishedScene::parse(value("sub/a.improv", "sub/a.improv")));
  for (const char* path : {"/etc/passwd", "../a.improv", "sub/../../a.improv", "./a.improv",
                           "sub//a.improv", "", "sub/", ".."}) {
    EXPECT_FALSE(PublishedScene::parse(value(path, path))) << path;
  }
  EXPECT_FALSE(PublishedScene::parse(value("a.improv", "b.improv")));  // loads what it lacks
  EXPECT_FALSE(PublishedScene::parse(value(std::string("a\0b", 3), "a")));
  EXPECT_FALSE(PublishedScene::parse("not json"));
  EXPECT_FALSE(PublishedScene::parse(R"({"scene":"x","load":[],"files":[]})"));
  EXPECT_FALSE(PublishedScene::parse(R"({"scene":1,"load":["a"],"files":[]})"));
  EXPECT_FALSE(PublishedScene::parse(R"({"scene":"x","load":["a"],"files":[{"path":"a"}]})"));
  nlohmann::json many = {{"scene", "x"}, {"load", {"f0"}}, {"files", nlohmann::json::array()}};
  for (std::size_t i = 0; i <= PublishedScene::kMaxFiles; ++i) {
    many["files"].push_back({{"path", "f" + std::to_string(i)}, {"text", ""}});
  }
  EXPECT_FALSE(PublishedScene::parse(many.dump()));
  EXPECT_FALSE(PublishedScene::parse(value("a.improv", "a.improv") +
                                     std::string(PublishedScene::kMaxBytes, ' ')));
}

}  // namespace
}  // namespace improv::net
