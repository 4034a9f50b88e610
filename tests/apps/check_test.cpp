// `improv check` as an author and an editor see it: exit codes, the summary line, and errors
// as FILE:LINE:COL: error: MESSAGE with the source line and a caret.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "crowd_scene.h"

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out;  // stdout and stderr together
};

// `improv ARGUMENTS` with standard error captured, then `redirect` (like " >&-"); killed after
// 30 seconds, so that a command that would run for ever fails instead.
Result run(const std::string& arguments, const std::string& redirect = "") {
  std::string command =
      "timeout -k 5 30 " + std::string(IMPROV_BINARY) + " " + arguments + " 2>&1" + redirect;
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

// The walk-styles example (its imported walks, their `weighted by`) checks without a warning.
TEST(Check, TheWalkStylesExampleHasNoWarnings) {
  Result r = run("check " + (fs::path(IMPROV_SOURCE_DIR) / "examples/walk-styles.improv").string());
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
}

// A body is sampled once a step: N9 (about 512 swings a second) at 60 steps a second shows as
// jitter, which check says at the channel's line, with the octave and the rate that would show
// it; a noise with a tempo runs that much faster, and a weight's noise is checked the same.
TEST(Check, NoiseFasterThanHalfTheStepRateIsAWarning) {
  fs::path scene = write("fast.improv",
                         "define ACTION \"Shiver\" { R_UP_ARM 0:10 0 0 { N9 0 0 } }\n"
                         "define ACTION \"Sway\" { CHEST 0:4 0 0 { N4 0 0 } }\n"
                         "define ACTION \"Drum\" { tempo 4 HEAD 0:4 0 0 { N3 0 0 } }\n"
                         "define ACTION \"Flicker\" { CHEST 4 0 0 { 0 0 0 } weighted by { N8 } }\n"
                         "define ACTOR \"Otto\" { }\n");
  Result r = run("check " + scene.string());
  EXPECT_EQ(r.exit_code, 0) << r.out;  // a warning, not an error
  EXPECT_NE(r.out.find("fast.improv:1:26: warning: N9 swings about 512 times a second, more than "
                       "half the step rate (30 at 60 steps a second), so it shows as jitter; use "
                       "N4 or lower, or a step rate of 1024 or more"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("fast.improv:2:"), std::string::npos) << r.out;  // N4: 16 a second shows
  EXPECT_NE(r.out.find("fast.improv:3:"), std::string::npos) << r.out;  // N3 at tempo 4: 32
  // A weight's noise, at its action (N8: 256 a second).
  EXPECT_NE(r.out.find("warning: in its weight, N8 swings about 256 times a second"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("fast.improv:4:"), std::string::npos) << r.out;
  Result faster = run("check --rate 1024 " + scene.string());
  EXPECT_EQ(faster.out.find("warning"), std::string::npos) << faster.out;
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

// `--threads N` steps the minds and bodies on N threads, with the trace of one (BM_StageStep's
// crowd of 300 actors: enough for the stage to hand out pieces).
TEST(Run, TheTraceIsTheSameOnAnyNumberOfThreads) {
  fs::path scene = write("crowd-300.improv", improv::bench::crowd_scene(300, IMPROV_SOURCE_DIR));
  Result one = run("run " + scene.string() + " --seconds 4 --seed 7 --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.out.substr(0, 300);
  EXPECT_GT(std::count(one.out.begin(), one.out.end(), '\n'), 1000);
  for (const char* threads : {"2", "8", "0"}) {
    Result many = run("run " + scene.string() + " --seconds 4 --seed 7 --threads " + threads);
    EXPECT_EQ(many.exit_code, 0);
    EXPECT_TRUE(many.out == one.out) << threads << " threads";
  }
  // `improv serve` too: with nobody directing, its trace is run's.
  const fs::path served = fs::temp_directory_path() / "improv-check-test" / "served-300.jsonl";
  Result serve = run("serve " + scene.string() + " --no-page --seconds 4 --seed 7 --threads 2 " +
                         "--trace " + served.string(),
                     " >/dev/null");
  EXPECT_EQ(serve.exit_code, 0) << serve.out;
  std::ifstream in(served);
  const std::string trace{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_TRUE(trace == one.out) << "serve --threads 2 wrote another trace";
  for (const char* bad : {"-1", "1.5", "257", "many"}) {
    for (const char* command : {"run", "serve"}) {
      Result r = run(std::string(command) + " " + scene.string() + " --threads " + bad);
      EXPECT_NE(r.exit_code, 0) << command << " --threads " << bad;
      EXPECT_NE(r.out.find("--threads: must be"), std::string::npos) << r.out;
    }
  }
}

TEST(Run, ABrokenSceneExitsOneWithTheDiagnostics) {
  fs::path scene = write("broken-run.improv", "define SCRIPT \"s\" { { \"nope\" } }");
  Result r = run("run " + scene.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(":1:23: error: unknown action or script \"nope\""), std::string::npos)
      << r.out;
}

}  // namespace

// Issue 9: nothing an author or a stranger sends may make the command read without end, run
// without end, print without bound or report success when it failed.
namespace {

std::string joke() { return (fs::path(IMPROV_SOURCE_DIR) / "examples/joke.improv").string(); }

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST(Check, ALongLineOfBadCharactersIsOneShortError) {
  fs::path scene = write("at.improv", std::string(30000, '@') + "\n");
  Result r = run("check " + scene.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_LT(r.out.size(), 1000u) << r.out.substr(0, 1000);
  EXPECT_NE(r.out.find(":1:1: error: unexpected characters '@@@@@@@@…' (30000 of them)"),
            std::string::npos)
      << r.out.substr(0, 1000);
  EXPECT_NE(r.out.find("\n1 error\n"), std::string::npos);
}

TEST(Check, ShowsTwentyErrorsAFileAndCountsThemAll) {
  std::string text;
  for (int i = 0; i < 100; ++i)
    text += "define SCRIPT \"s" + std::to_string(i) + "\" { { nope } }\n";
  fs::path scene = write("many.improv", text);
  Result r = run("check " + scene.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(count(r.out, ": error: "), 20u) << r.out;
  EXPECT_NE(r.out.find(scene.string() +
                       ": too many errors (80 more not shown); --max-errors N shows more\n"
                       "100 errors\n"),
            std::string::npos)
      << r.out;
  Result five = run("check --max-errors 5 " + scene.string());
  EXPECT_EQ(count(five.out, ": error: "), 5u);
  EXPECT_NE(five.out.find("(95 more not shown)"), std::string::npos);
  Result all = run("check --max-errors 0 " + scene.string());
  EXPECT_EQ(count(all.out, ": error: "), 100u);
  EXPECT_EQ(all.out.find("too many errors"), std::string::npos);
  for (const char* bad : {"-1", "x", "1.5"}) {
    Result r = run(std::string("check --max-errors ") + bad + " " + scene.string());
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("--max-errors"), std::string::npos) << r.out;
  }
}

TEST(Check, EveryErrorAfterANulIsPrintedAndTheNulIsOne) {
  using namespace std::string_literals;
  fs::path scene =
      write("nul.improv", "define ACTION \"a\" { }\0 @\ndefine SCRIPT \"s\" { { nope } }\n"s);
  Result r = run("check " + scene.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(":1:22: error: unexpected control character (code 0)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(":1:24: error: unexpected character '@'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(":2:23: error: unknown action or script \"nope\""), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\n3 errors\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('\0'), std::string::npos);
}

TEST(Check, ANameThatIsNotUtf8IsAnErrorAtItsByte) {
  fs::path scene = write("latin1.improv", "define ACTOR \"Zo\xEB\" { }\n");
  Result r = run("check " + scene.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(":1:17: error: a quoted name or text must be UTF-8, and byte 0xeb here "
                       "is not"),
            std::string::npos)
      << r.out;
}

TEST(Check, AnIncludeOfADeviceOrAFolderIsAnError) {
  fs::path scene = write("include-device.improv", "include \"/dev/zero\"\ninclude \"/tmp\"\n");
  Result r = run("check " + scene.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("cannot read /dev/zero: it is not a regular file"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("cannot read /tmp: it is a folder"), std::string::npos) << r.out;
}

TEST(Run, NumbersOutOfRangeAreErrorsNamingTheOption) {
  const std::pair<const char*, const char*> kBad[] = {
      {"--seconds", "nan"},
      {"--seconds", "inf"},
      {"--seconds", "1e300"},
      {"--seconds", "-1"},
      {"--seconds", "1e7"},
      {"--rate", "nan"},
      {"--rate", "0"},
      {"--rate", "-inf"},
      {"--rate", "100000"},
      {"--seed", "-1"},
      {"--seed", "99999999999999999999999"},
      {"--seed", "1.5"},
  };
  for (const auto& [option, value] : kBad) {
    for (const char* command : {"run", "plot"}) {
      Result r = run(std::string(command) + " " + joke() + " " + option + " " + value);
      EXPECT_NE(r.exit_code, 0) << command << " " << option << " " << value;
      EXPECT_NE(r.out.find(std::string(option) + ": must be"), std::string::npos)
          << command << " " << option << " " << value << ": " << r.out;
    }
  }
  Result r = run("serve " + joke() + " --rate nan");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.out.find("--rate: must be"), std::string::npos) << r.out;
}

TEST(Run, TheNumbersAtTheBoundsAreAccepted) {
  Result r = run("run " + joke() + " --seconds 0 --rate 10000 --seed 18446744073709551615");
  EXPECT_EQ(r.exit_code, 0) << r.out;
}

TEST(Run, DirectivesAreReadOnlyFromARegularFile) {
  Result device = run("run " + joke() + " --directives /dev/zero");
  EXPECT_EQ(device.exit_code, 1);
  EXPECT_NE(device.out.find("error: cannot read /dev/zero: it is not a regular file"),
            std::string::npos)
      << device.out;
  Result folder = run("run " + joke() + " --directives /tmp");
  EXPECT_EQ(folder.exit_code, 1);
  EXPECT_NE(folder.out.find("error: cannot read /tmp: it is a folder"), std::string::npos)
      << folder.out;
  Result plot = run("plot " + joke() + " --dof HEAD.pitch --out /dev/null --directives /dev/zero");
  EXPECT_EQ(plot.exit_code, 1);
  EXPECT_NE(plot.out.find("it is not a regular file"), std::string::npos) << plot.out;
}

TEST(Run, ATraceThatCannotBeWrittenIsAFailure) {
  Result full = run("run " + joke() + " --seconds 2 --trace /dev/full");
  EXPECT_EQ(full.exit_code, 1);
  EXPECT_NE(full.out.find("error: cannot write the trace to /dev/full: No space left on device"),
            std::string::npos)
      << full.out;
  Result closed = run("run " + joke() + " --seconds 2", " >&-");
  EXPECT_EQ(closed.exit_code, 1);
  EXPECT_NE(closed.out.find("error: cannot write the trace to standard output"), std::string::npos)
      << closed.out;
  Result summary = run("check " + joke(), " >/dev/full");
  EXPECT_EQ(summary.exit_code, 1);
  EXPECT_NE(summary.out.find("error: cannot write to standard output"), std::string::npos)
      << summary.out;
}

TEST(Plot, AnSvgThatCannotBeWrittenIsAFailure) {
  Result r = run("plot " + joke() + " --dof HEAD.pitch --seconds 1 --out /dev/full");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("error: cannot write /dev/full: No space left on device"), std::string::npos)
      << r.out;
}

TEST(Run, DirectivesWithBytesThatAreNotUtf8AreAnErrorAndTheTraceStaysJson) {
  fs::path bad = write("latin1.txt", "0 Izzy say \"ol\xE9\"\n");
  Result r = run("run " + joke() + " --seconds 1 --directives " + bad.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("must be UTF-8, and byte 0xe9 here is not"), std::string::npos) << r.out;
  fs::path good = write("utf8.txt", "0.5 Izzy say \"¡olé! 😀\"\n");
  fs::path trace = fs::temp_directory_path() / "improv-check-test" / "utf8.jsonl";
  Result ok = run("run " + joke() + " --seconds 2 --directives " + good.string() + " --trace " +
                  trace.string());
  ASSERT_EQ(ok.exit_code, 0) << ok.out;
  std::ifstream in(trace);
  std::string line;
  bool said = false;
  while (std::getline(in, line)) {
    nlohmann::json event = nlohmann::json::parse(line);  // throws if not JSON
    said = said || (event["event"] == "say" && event["text"] == "¡olé! 😀");
  }
  EXPECT_TRUE(said);
}

TEST(Serve, ABrokenSceneShowsAtMostMaxErrorsAndExits) {
  std::string text;
  for (int i = 0; i < 30; ++i)
    text += "define SCRIPT \"s" + std::to_string(i) + "\" { { nope } }\n";
  fs::path scene = write("many-serve.improv", text);
  Result r = run("serve --port 0 --max-errors 2 " + scene.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(count(r.out, ": error: "), 2u) << r.out;
  EXPECT_NE(r.out.find("(28 more not shown)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("30 errors"), std::string::npos) << r.out;
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A headless serve is the stage a page would see, stepped in real time: its trace for S seconds
// is `improv run --seconds S`'s, event for event and pose for pose.
TEST(Serve, WithoutAPageForSomeSecondsItWritesTheTraceRunWrites) {
  const std::string scene = (fs::path(IMPROV_SOURCE_DIR) / "examples/wander.improv").string();
  fs::path dir = fs::temp_directory_path() / "improv-check-test";
  fs::create_directories(dir);
  Result served = run("serve " + scene + " --no-page --seconds 1.5 --seed 7 --dofs --trace " +
                      (dir / "served.jsonl").string());
  EXPECT_EQ(served.exit_code, 0) << served.out;
  EXPECT_NE(served.out.find("without a page"), std::string::npos) << served.out;
  EXPECT_NE(served.out.find("stopped\n"), std::string::npos) << served.out;
  Result ran = run("run " + scene + " --seconds 1.5 --seed 7 --dofs --trace " +
                   (dir / "ran.jsonl").string());
  EXPECT_EQ(ran.exit_code, 0) << ran.out;
  const std::string trace = read(dir / "ran.jsonl");
  EXPECT_GT(std::count(trace.begin(), trace.end(), '\n'), 90) << trace.substr(0, 300);
  EXPECT_EQ(read(dir / "served.jsonl"), trace);
}

TEST(Serve, ATraceToStandardOutputKeepsTheServersWordsOnStandardError) {
  const std::string scene = (fs::path(IMPROV_SOURCE_DIR) / "examples/joke.improv").string();
  Result r = run("serve " + scene + " --port 0 --seconds 0.5 --seed 3 --trace -", " 2>/dev/null");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(r.out.starts_with("{\"t\":0,\"actor\":\"Izzy\",\"event\":\"script.start\""))
      << r.out.substr(0, 200);
  EXPECT_EQ(r.out.find("http://"), std::string::npos) << r.out.substr(0, 300);
}

TEST(Serve, DofsWithoutATraceIsAUsageError) {
  Result r = run("serve --no-page --dofs " +
                 (fs::path(IMPROV_SOURCE_DIR) / "examples/joke.improv").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.out.find("--dofs requires --trace"), std::string::npos) << r.out;
}

}  // namespace

namespace {

// A BVH file whose forearm bends 90° (about y, from out to the side to ahead) from its second
// frame on, with a toe joint that moves no part of the humanoid.
constexpr const char* kBendFile = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 95 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftArm
  {
    OFFSET 20 45 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftForeArm
    {
      OFFSET 30 0 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 27 0 0
      }
    }
  }
  JOINT LeftToeBase
  {
    OFFSET 10 -95 10
    End Site
    {
      OFFSET 0 0 5
    }
  }
}
MOTION
Frames: 3
Frame Time: 0.5
0 95 0 0 0 0 0 0 0 0 0 0
0 95 0 0 0 0 0 0 0 0 0 -90
0 95 0 0 0 0 0 0 0 0 0 -90
)";

TEST(Check, UnmappedJointsOfAnImportedFileAreAWarningListingThem) {
  write("bend.bvh", kBendFile);
  fs::path scene = write("import.improv",
                         "define ACTION \"Bend\" from \"bend.bvh\"\ndefine ACTOR \"Otto\" { }\n");
  Result r = run("check " + scene.string());
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("import.improv:1:27: warning: 1 of the 4 joints of bend.bvh move no part: "
                       "LeftToeBase"),
            std::string::npos)
      << r.out;
}

TEST(Check, AnImportedElbowBendShowsAsNinetyDegreesInTheDofsTrace) {
  write("bend.bvh", kBendFile);
  fs::path scene = write("import-run.improv",
                         "define ACTION \"Bend\" from \"bend.bvh\" { transition .1 seconds }\n"
                         "define ACTOR \"Otto\" { starts with { \"Bend\" } }\n");
  Result r = run("run --dofs --seconds 0.75 " + scene.string(), " 2>/dev/null");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  // The last pose of the trace, at 0.75 s: between the file's second and third frames.
  std::string last;
  std::size_t start = 0;
  for (std::size_t end; (end = r.out.find('\n', start)) != std::string::npos; start = end + 1) {
    std::string line = r.out.substr(start, end - start);
    if (line.find("\"pose\"") != std::string::npos) last = line;
  }
  ASSERT_FALSE(last.empty()) << r.out.substr(0, 2000);
  auto pose = nlohmann::json::parse(last);
  ASSERT_TRUE(pose.contains("dofs")) << last;
  EXPECT_NEAR(pose["dofs"]["L_LO_ARM.pitch"].get<double>(), 90, 0.01) << last;
  EXPECT_NEAR(pose["dofs"]["L_UP_ARM.pitch"].get<double>(), 0, 0.01) << last;
}

TEST(Import, PrintsTheJointsFramesAndTheDefineLineToPaste) {
  fs::path file = write("bend.bvh", kBendFile);
  Result r = run("import " + file.string());
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find(file.string() + ": 4 joints, 3 frames at 2 a second, 1 seconds\n"
                                       "  Hips → PELVIS\n"
                                       "    LeftArm → L_UP_ARM\n"
                                       "      LeftForeArm → L_LO_ARM\n"
                                       "    LeftToeBase (moves no part)\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("define ACTION \"bend\" from \"" + file.string() +
                       "\"\n{\n  -- joint \"LeftToeBase\" is PART\n}\n"),
            std::string::npos)
      << r.out;
  fs::path broken = write("broken.bvh", "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 1\n");
  r = run("import " + broken.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(
      r.out.find("broken.bvh:5:1: error: the file ends where three numbers (x y z) should be"),
      std::string::npos)
      << r.out;
}

TEST(Import, PrintsAGltfFilesModelItsAnimationsAndTheirDefineLines) {
  const std::string file = std::string(IMPROV_SOURCE_DIR) + "/examples/models/robot.gltf";
  Result r = run("import " + file);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find(file + ": a model of 16 parts with a mesh, 1 animation\n"
                              "  Hips → PELVIS\n"
                              "    Spine → CHEST\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("  animation \"Wave\": 46 frames at 30 a second, 1.5 seconds\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("define MODEL \"robot\" from \"" + file + "\"\n" +
                       "define ACTION \"Wave\" from \"" + file + "\" { clip \"Wave\" }\n"),
            std::string::npos)
      << r.out;
  fs::path broken = write("broken.glb", "glTF");
  r = run("import " + broken.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(
      r.out.find("cannot import " + broken.string() + ": it is too short for a binary glTF (.glb)"),
      std::string::npos)
      << r.out;
}

}  // namespace
