// `improv check` as an author and an editor see it: exit codes, the summary line, and errors
// as FILE:LINE:COL: error: MESSAGE with the source line and a caret.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out;  // stdout and stderr together
};

Result run(const std::string& arguments) {
  std::string command = std::string(IMPROV_BINARY) + " " + arguments + " 2>&1";
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe))
    result.out.append(buffer.data(), n);
  int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

fs::path write(const std::string& name, const std::string& text) {
  fs::path dir = fs::temp_directory_path() / "improv-check-test";
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

TEST(Check, AGoodSceneExitsZeroWithAOneLineSummary) {
  fs::path scene = write(
      "good.improv",
      "define ACTOR \"Otto\" { }\ndefine ACTION \"Wave\" { R_UP_ARM -150:-120 0 0 { N0 0 0 } }\n"
      "define GROUP \"Gestures\" of actions { \"Wave\" }\ndefine SCRIPT \"s\" { { \"Wave\" } }");
  Result r = run("check " + scene.string());
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out,
            "1 actor, 0 props, 1 action in 1 group, 1 script in 0 groups, 0 decision rules, 0 "
            "subsets, 0 places, 0 models\n");
}

TEST(Check, EveryErrorOfEveryFileComesInOnePassTheWayCompilersPrintThem) {
  fs::path a = write(
      "a.improv",
      "define ACTION \"Talk Gesture1\" { }\ndefine SCRIPT \"s\" { { \"Talk Gesture 1\" } }\n");
  fs::path b = write("b.improv", "define PLACE \"p\" at 1 2\n");
  Result r = run("check " + a.string() + " " + b.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(
                a.string() +
                ":2:23: error: unknown action \"Talk Gesture 1\"; did you mean \"Talk Gesture1\"?\n"
                "  define SCRIPT \"s\" { { \"Talk Gesture 1\" } }\n"
                "                        ^\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(b.string() + ":2:1: error: expected a coordinate"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("2 errors"), std::string::npos) << r.out;
}

TEST(Check, AMissingFileIsAnError) {
  Result r = run("check /nonexistent.improv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("cannot read /nonexistent.improv"), std::string::npos) << r.out;
}

TEST(Check, TheBundledExamplesAreClean) {
  for (const auto& entry : fs::directory_iterator(fs::path(IMPROV_SOURCE_DIR) / "examples")) {
    if (entry.path().extension() != ".improv") continue;
    Result r = run("check " + entry.path().string());
    EXPECT_EQ(r.exit_code, 0) << entry.path() << "\n" << r.out;
  }
}

TEST(Check, NoArgumentsIsAUsageError) {
  Result r = run("");
  EXPECT_NE(r.exit_code, 0);
  Result c = run("check");
  EXPECT_NE(c.exit_code, 0);
}

}  // namespace

namespace {

TEST(Plot, DrawsTheChosenDofsAndGroupWeightsAsAnSvg) {
  fs::path out = fs::temp_directory_path() / "improv-plot-test.svg";
  fs::remove(out);
  Result r = run("plot " + (fs::path(IMPROV_SOURCE_DIR) / "examples/joke.improv").string() +
                 " --actor Elli --dof HEAD.pitch --dof SMILE --group Stances --seconds 4 --out " +
                 out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::ifstream in(out);
  std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(svg.starts_with("<svg"));
  // One line for each DOF and each action of the group (Stand, Lean back, Lean in, Walk).
  std::size_t lines = 0;
  for (std::size_t at = svg.find("<polyline"); at != std::string::npos;
       at = svg.find("<polyline", at + 1))
    ++lines;
  EXPECT_EQ(lines, 6u);
  EXPECT_NE(svg.find(">HEAD.pitch<"), std::string::npos);
  EXPECT_NE(svg.find(">Lean back<"), std::string::npos);
}

TEST(Plot, AnUnknownDofIsAnError) {
  Result r = run("plot " + (fs::path(IMPROV_SOURCE_DIR) / "examples/joke.improv").string() +
                 " --dof NOSE.pitch");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("no DOF \"NOSE.pitch\""), std::string::npos) << r.out;
}

TEST(Run, WritesTheTraceAndExitsZero) {
  Result r = run("run " + (fs::path(IMPROV_SOURCE_DIR) / "examples/joke.improv").string() +
                 " --seconds 1 --seed 3");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(r.out.starts_with("{\"t\":0,\"actor\":\"Izzy\",\"event\":\"script.start\""))
      << r.out.substr(0, 200);
}

TEST(Run, ABrokenSceneExitsOneWithTheDiagnostics) {
  fs::path scene = write("broken-run.improv", "define SCRIPT \"s\" { { \"nope\" } }");
  Result r = run("run " + scene.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(":1:23: error: unknown action or script \"nope\""), std::string::npos)
      << r.out;
}

}  // namespace
