// The editor on the page (server/scene_editor.h): it reads, checks and saves the scene's own
// files, in their folder, and nothing else, whatever a page sends; only the director's page may
// use it.

#include "server/scene_editor.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "lang/loader.h"
#include "server/messages.h"
#include "world/directives.h"
#include "world/stage.h"

namespace improv::server {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A scene folder: scene.improv includes part.improv and, through a symlink, a file outside;
// other.improv lies there too, in no scene; secret.improv lies outside the folder.
class SceneEditorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root = fs::temp_directory_path() / ("improv-editor-" + std::to_string(getpid()));
    folder = root / "scene";
    fs::create_directories(folder);
    std::ofstream(folder / "scene.improv")
        << "include \"part.improv\"\ninclude \"linked.improv\"\ndefine ACTOR \"Otto\" { }\n";
    std::ofstream(folder / "part.improv") << "define ACTION \"Wave\" { }\n";
    std::ofstream(folder / "other.improv") << "define ACTOR \"Other\" { }\n";
    std::ofstream(root / "secret.improv") << "define ACTOR \"Secret\" { }\n";
    fs::create_symlink(root / "secret.improv", folder / "linked.improv");
  }
  void TearDown() override { fs::remove_all(root); }

  fs::path root, folder;
};

TEST_F(SceneEditorTest, ListsTheScenesFilesInItsFolderOnly) {
  SceneEditor editor({(folder / "scene.improv").string()});
  const json files = editor.files();
  ASSERT_EQ(files["type"], "files");
  std::vector<std::string> paths;
  for (const json& f : files["files"]) paths.push_back(f["path"]);
  EXPECT_EQ(paths, (std::vector<std::string>{"scene.improv", "part.improv"}));
  EXPECT_EQ(files["files"][1]["text"], "define ACTION \"Wave\" { }\n");
  EXPECT_FALSE(files["keywords"].empty());
}

TEST_F(SceneEditorTest, ChecksTextWithoutSavingIt) {
  SceneEditor editor({(folder / "scene.improv").string()});
  const std::string broken =
      "include \"part.improv\"\ndefine ACTOR \"Otto\" { starts with { \"Wve\" } }\n";
  const json checked = editor.check("scene.improv", broken);
  ASSERT_EQ(checked["type"], "check") << checked;
  ASSERT_FALSE(checked["diagnostics"].empty());
  const json& first = checked["diagnostics"][0];
  EXPECT_EQ(first["path"], "scene.improv");
  EXPECT_EQ(first["line"], 2);
  EXPECT_EQ(first["severity"], "error");
  EXPECT_NE(first["message"].get<std::string>().find("did you mean \"Wave\"?"), std::string::npos);
  bool otto = false;
  for (const json& n : checked["names"])
    otto = otto || (n["name"] == "Otto" && n["kind"] == "actor");
  EXPECT_TRUE(otto) << checked["names"];
  EXPECT_NE(read(folder / "scene.improv").find("linked.improv"), std::string::npos);  // unsaved
}

TEST_F(SceneEditorTest, SavesTheScenesFilesAndNothingElse) {
  SceneEditor editor({(folder / "scene.improv").string()});
  EXPECT_EQ(editor.apply("part.improv", "define ACTION \"Bow\" { }\n")["type"], "applied");
  EXPECT_EQ(read(folder / "part.improv"), "define ACTION \"Bow\" { }\n");
  const std::string secret = read(root / "secret.improv");
  for (const char* path : {"../secret.improv", "linked.improv", "other.improv", "/etc/passwd", "",
                           "scene.improv/..", "./../scene/../secret.improv", "nothing.improv"}) {
    SCOPED_TRACE(path);
    const json reply = editor.apply(path, "define ACTOR \"Evil\" { }\n");
    EXPECT_EQ(reply["type"], "error");
    EXPECT_EQ(editor.check(path, "")["type"], "error");
  }
  EXPECT_EQ(read(root / "secret.improv"), secret);
  EXPECT_EQ(read(folder / "other.improv"), "define ACTOR \"Other\" { }\n");
  EXPECT_FALSE(fs::exists(folder / "nothing.improv"));
  EXPECT_EQ(editor.apply("scene.improv", std::string(SceneEditor::kMaxText + 1, ' '))["type"],
            "error");
  for (const auto& entry : fs::directory_iterator(folder)) {  // no temporary file left
    EXPECT_EQ(entry.path().string().find(".improv-edit-"), std::string::npos);
  }
}

TEST_F(SceneEditorTest, OnlyTheDirectorsPageMayEdit) {
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = lang::load_scene({(folder / "scene.improv").string()}, sources, diagnostics);
  ASSERT_TRUE(scene) << diagnostics.render(sources);
  world::Stage stage(*scene, {60, 0, false});
  world::DirectiveCompiler compiler(*scene);
  Messages messages(stage, *scene, compiler, &sources);
  Client director, viewer;
  director.seat = {Role::director, lang::kNoId};
  EXPECT_NE(messages.handle(director, R"({"type":"files"})").find("start it with --edit"),
            std::string::npos);
  SceneEditor editor({(folder / "scene.improv").string()});
  messages.edit_with(&editor);
  EXPECT_NE(messages.hello(director).find("\"edit\":true"), std::string::npos);
  EXPECT_NE(messages.hello(viewer).find("\"edit\":false"), std::string::npos);
  const json files = json::parse(messages.handle(director, R"({"type":"files","id":7})"));
  EXPECT_EQ(files["type"], "files");
  EXPECT_EQ(files["id"], 7);
  const std::string refused =
      messages.handle(viewer, R"({"type":"apply","path":"part.improv","text":"x"})");
  EXPECT_NE(refused.find("only the director's page"), std::string::npos) << refused;
  EXPECT_EQ(read(folder / "part.improv"), "define ACTION \"Wave\" { }\n");
  EXPECT_NE(messages.handle(director, R"({"type":"check","path":7})").find("\"type\":\"error\""),
            std::string::npos);
}

}  // namespace
}  // namespace improv::server
