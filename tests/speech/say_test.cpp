// `say` on a stage with eSpeak NG (docs/ARCHITECTURE.md, "Speech"), as `improv run` gives it:
// each say lasts as long as eSpeak NG's audio of its text in the actor's voice, "completed"
// turns true when the words end, and the trace is the same on every run.
//
// Every stage here runs in an `improv run` of its own, and every expected length comes from a
// child process that says the same texts in the same order with a Synthesizer of its own: eSpeak
// NG carries a little state from one utterance to the next, so only the same utterances in the
// same order from a fresh process give the same samples (synthesizer.h).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "speech/synthesizer.h"

namespace improv::speech {
namespace {

namespace fs = std::filesystem;

constexpr double kStep = 1.0 / 60;

struct Result {
  int exit_code = -1;
  std::string out;  // standard output (the trace)
  std::string err;  // standard error
};

Result improv(const std::string& arguments) {
  const fs::path err = fs::temp_directory_path() / ("improv-say-err-" + std::to_string(getpid()));
  const std::string command =
      "timeout -k 5 60 " + std::string(IMPROV_BINARY) + " " + arguments + " 2>" + err.string();
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) {
    result.out.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  result.err.assign(std::istreambuf_iterator<char>(in), {});
  fs::remove(err);
  return result;
}

fs::path write_scene(const std::string& name, const std::string& text) {
  fs::path dir = fs::temp_directory_path() / "improv-say-test";
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::vector<nlohmann::json> events(const std::string& trace, const std::string& kind) {
  std::vector<nlohmann::json> out;
  std::size_t at = 0;
  while (at < trace.size()) {
    std::size_t end = trace.find('\n', at);
    if (end == std::string::npos) end = trace.size();
    nlohmann::json line = nlohmann::json::parse(trace.substr(at, end - at));
    if (line["event"] == kind) out.push_back(std::move(line));
    at = end + 1;
  }
  return out;
}

struct Said {
  std::string text;
  Voice voice;
};

// The lengths eSpeak NG gives `said`, in order, from a fresh process (a child of this one, which
// never opens eSpeak NG itself).
std::vector<double> lengths_from_a_fresh_process(const std::vector<Said>& said) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    std::string error;
    auto synthesizer = Synthesizer::open(&error);
    for (const Said& s : said) {
      double seconds = -1;
      if (synthesizer) {
        if (auto u = synthesizer->say(s.text, s.voice, &error)) seconds = u->seconds();
      }
      if (::write(fds[1], &seconds, sizeof seconds) != sizeof seconds) break;
    }
    _exit(0);  // not exit(): no destructors of the parent's, no eSpeak NG teardown
  }
  close(fds[1]);
  std::vector<double> lengths;
  double seconds;
  while (read(fds[0], &seconds, sizeof seconds) == sizeof seconds) lengths.push_back(seconds);
  close(fds[0]);
  waitpid(child, nullptr, 0);
  return lengths;
}

// The samples eSpeak NG gives `said`, in order, from a fresh process (as above).
std::vector<std::vector<std::int16_t>> samples_from_a_fresh_process(const std::vector<Said>& said) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    std::string error;
    auto synthesizer = Synthesizer::open(&error);
    for (const Said& s : said) {
      std::vector<std::int16_t> samples;
      if (synthesizer) {
        if (auto u = synthesizer->say(s.text, s.voice, &error)) samples = u->samples;
      }
      const std::uint64_t count = samples.size();
      if (::write(fds[1], &count, sizeof count) != sizeof count) break;
      const auto bytes = static_cast<ssize_t>(count * sizeof(std::int16_t));
      if (count > 0 && ::write(fds[1], samples.data(), bytes) != bytes) break;
    }
    _exit(0);
  }
  close(fds[1]);
  std::vector<std::vector<std::int16_t>> all;
  std::uint64_t count;
  while (read(fds[0], &count, sizeof count) == sizeof count) {
    std::vector<std::int16_t> samples(count);
    auto* at = reinterpret_cast<char*>(samples.data());
    std::size_t left = count * sizeof(std::int16_t);
    while (left > 0) {
      const ssize_t n = read(fds[0], at, left);
      if (n <= 0) break;
      at += n;
      left -= static_cast<std::size_t>(n);
    }
    all.push_back(std::move(samples));
  }
  close(fds[0]);
  waitpid(child, nullptr, 0);
  return all;
}

const char* kConversation = R"(
define ACTOR "Ann" { "voice" is "en-us+f3" "pitch" is 70 "rate" is 200
                     starts with { "Start" } }
define ACTOR "Bob" { starts with { "Answer" } }
define GROUP "Talk" of scripts { "Quiet" "Greeting" }
define SCRIPT "Quiet" { }
define SCRIPT "Greeting" { { say "Hello Bob, how are you today?" } { say "Lovely weather." } }
define SCRIPT "Start"
{
  { do "Greeting" }
  { wait until { current "Talk" is "completed" } }
  { set my "heard" to true }
}
define SCRIPT "Answer"
{
  { wait 0.5 seconds }
  { say "I am well, thank you, Ann. And you?" }
  { set my "pitch" to 20 set my "rate" to 120 }
  { say "Slowly now." }
}
)";

TEST(SpeakingOnStage, SayLastsAsLongAsESpeakNgSaysItInTheActorsVoice) {
  const fs::path scene = write_scene("conversation.improv", kConversation);
  Result r = improv("run " + scene.string() + " --seconds 12");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  std::vector<nlohmann::json> says = events(r.out, "say");
  ASSERT_EQ(says.size(), 4u) << r.out;
  // In the order the stage said them: the voices as the actors' properties were then.
  std::vector<Said> said;
  for (const nlohmann::json& say : says) {
    Voice voice;
    if (say["actor"] == "Ann") voice = {"en-us+f3", 200, 70};
    if (say["actor"] == "Bob" && say["text"] == "Slowly now.") voice = {"en-us", 120, 20};
    said.push_back({say["text"], voice});
  }
  const std::vector<double> expected = lengths_from_a_fresh_process(said);
  ASSERT_EQ(expected.size(), says.size());
  for (std::size_t i = 0; i < says.size(); ++i) {
    EXPECT_GT(expected[i], 0.3) << said[i].text;
    EXPECT_EQ(says[i]["seconds"].get<double>(), expected[i]) << said[i].text;
  }
  // The slow, low voice is slower than the default one would be for the same words.
  const std::vector<double> default_voice =
      lengths_from_a_fresh_process({{"Slowly now.", Voice{}}});
  ASSERT_EQ(default_voice.size(), 1u);
  EXPECT_GT(expected[3], default_voice[0] + 0.1);
}

TEST(SpeakingOnStage, CompletedTurnsTrueWhenTheWordsEnd) {
  const fs::path scene = write_scene("conversation.improv", kConversation);
  Result r = improv("run " + scene.string() + " --seconds 6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<nlohmann::json> says = events(r.out, "say");
  ASSERT_FALSE(says.empty());
  const nlohmann::json& hello = says.front();
  ASSERT_EQ(hello["text"], "Hello Bob, how are you today?");
  // The say is heard at the step after its clause (the script's start), when its length is
  // known.
  double started = -1;
  for (const nlohmann::json& s : events(r.out, "script.start")) {
    if (s["script"] == "Greeting") started = s["t"];
  }
  EXPECT_NEAR(hello["t"].get<double>(), started + kStep, 1e-9);
  const double end = hello["t"].get<double>() + hello["seconds"].get<double>();
  double heard = -1;
  for (const nlohmann::json& s : events(r.out, "property.set")) {
    if (s["property"] == "heard") heard = s["t"];
  }
  // "completed" is true at the first step at or after the end, and Start sees it then or at the
  // step after.
  EXPECT_GE(heard, end - 1e-9);
  EXPECT_LE(heard, end + 2 * kStep + 1e-9);
  // The second say of Greeting starts once the first is over, not before.
  ASSERT_GE(says.size(), 2u);
  const nlohmann::json* weather = nullptr;
  for (const nlohmann::json& s : says) {
    if (s["text"] == "Lovely weather.") weather = &s;
  }
  ASSERT_NE(weather, nullptr);
  EXPECT_GE((*weather)["t"].get<double>(), end - 1e-9);
  EXPECT_LE((*weather)["t"].get<double>(), end + 3 * kStep + 1e-9);
}

TEST(SpeakingOnStage, TwoRunsOfTheSameSeedGiveTheSameTrace) {
  const fs::path scene = write_scene("conversation.improv", kConversation);
  Result first = improv("run " + scene.string() + " --seconds 8 --seed 7 --dofs");
  Result second = improv("run " + scene.string() + " --seconds 8 --seed 7 --dofs");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(events(first.out, "say").size(), 4u);
  EXPECT_TRUE(first.out == second.out) << "the traces differ";
}

TEST(SpeakingOnStage, AnUnknownVoiceIsWarnedOfAndSaidInTheDefaultOne) {
  const fs::path scene = write_scene("unknown-voice.improv", R"(
define ACTOR "Ann" { "voice" is "qq-nonsense" "pitch" is 500 starts with { "Talk" } }
define SCRIPT "Talk" { { say "Hello there." } }
)");
  Result r = improv("run " + scene.string() + " --seconds 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<nlohmann::json> warnings = events(r.out, "warning");
  std::string all;
  for (const nlohmann::json& w : warnings) all += w["message"].get<std::string>() + "\n";
  // Each names the say, by line and column.
  EXPECT_NE(all.find("the say at line 3, column 26: no such voice \"qq-nonsense\""),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("the say at line 3, column 26: \"pitch\" is a number from 0 to 100"),
            std::string::npos)
      << all;
  std::vector<nlohmann::json> says = events(r.out, "say");
  ASSERT_EQ(says.size(), 1u);
  const std::vector<double> expected = lengths_from_a_fresh_process({{"Hello there.", Voice{}}});
  ASSERT_EQ(expected.size(), 1u);
  EXPECT_EQ(says[0]["seconds"].get<double>(), expected[0]);
}

// The MOUTH of a pose line (`--dofs`), or 0 when no action nor speech has moved it yet.
double mouth(const nlohmann::json& pose) {
  return pose["dofs"].contains("MOUTH") ? pose["dofs"]["MOUTH"].get<double>() : 0.0;
}

// Lip sync: while an actor speaks its MOUTH opens and shuts with the words; silent, it is shut.
TEST(SpeakingOnStage, TheMouthIsOpenWhileTheActorSpeaksAndShutWhenSilent) {
  const fs::path scene = write_scene("conversation.improv", kConversation);
  Result r = improv("run " + scene.string() + " --seconds 9 --dofs");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  struct Window {
    double from, to;
    int open = 0;  // steps with the mouth open
  };
  std::vector<Window> ann;
  for (const nlohmann::json& say : events(r.out, "say")) {
    if (say["actor"] == "Ann") {
      ann.push_back(
          {say["t"].get<double>(), say["t"].get<double>() + say["seconds"].get<double>()});
    }
  }
  ASSERT_EQ(ann.size(), 2u);
  int poses = 0, silent = 0;
  for (const nlohmann::json& pose : events(r.out, "pose")) {
    if (pose["actor"] != "Ann") continue;
    ++poses;
    const double t = pose["t"].get<double>();
    Window* in = nullptr;
    for (Window& w : ann) {
      if (t >= w.from - 1e-9 && t < w.to - 1e-9) in = &w;
    }
    if (in) {
      if (mouth(pose) > 0) ++in->open;
    } else {
      ++silent;
      EXPECT_EQ(mouth(pose), 0) << "at " << t;
    }
  }
  EXPECT_GT(poses, 500);
  EXPECT_GT(silent, 100);
  for (const Window& w : ann) {
    // Most of an utterance's steps show an open mouth (pauses and m, b, p shut it), and it moves.
    const int steps = static_cast<int>((w.to - w.from) / kStep);
    EXPECT_GT(w.open, steps / 2) << "from " << w.from;
  }
}

// Speech is the layer behind every group: an action that moves MOUTH shows over it.
TEST(SpeakingOnStage, AnActionThatMovesTheMouthShowsOverSpeech) {
  const fs::path scene = write_scene("shut.improv", R"(
define GROUP "Lips" of actions { "Free" "Shut" }
define ACTION "Free" { }
define ACTION "Shut" { MOUTH 0:0 { N0 } }
define ACTOR "Ann" { starts with { "Talk" } }
define SCRIPT "Talk" { { say "Hello there, how are you?" } { "Shut" say "Mmm, I am fine." } }
)");
  Result r = improv("run " + scene.string() + " --seconds 6 --dofs");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<nlohmann::json> says = events(r.out, "say");
  ASSERT_EQ(says.size(), 2u);
  int open_free = 0, open_shut = 0;
  for (const nlohmann::json& pose : events(r.out, "pose")) {
    const double t = pose["t"].get<double>();
    const double shut = pose["weights"]["Lips"]["Shut"].get<double>();
    for (const nlohmann::json& say : says) {
      const double from = say["t"].get<double>(), to = from + say["seconds"].get<double>();
      if (t < from || t >= to) continue;
      if (shut == 0 && mouth(pose) > 0) ++open_free;
      if (shut == 1 && mouth(pose) > 0) ++open_shut;
    }
  }
  EXPECT_GT(open_free, 30);  // the first sentence, with nothing over the mouth
  EXPECT_EQ(open_shut, 0);   // the second, with "Shut" fully over it
}

std::uint32_t le32(const std::string& b, std::size_t at) {
  return static_cast<std::uint8_t>(b[at]) | static_cast<std::uint8_t>(b[at + 1]) << 8 |
         static_cast<std::uint8_t>(b[at + 2]) << 16 |
         static_cast<std::uint32_t>(static_cast<std::uint8_t>(b[at + 3])) << 24;
}

// `--audio`: the run's whole length, each utterance at its stage time (mixed where they overlap),
// and silence everywhere else.
TEST(SpeakingOnStage, TheSoundTrackHoldsEveryUtteranceAtItsTimeAndSilenceElsewhere) {
  const fs::path scene = write_scene("conversation.improv", kConversation);
  const fs::path wav = fs::temp_directory_path() / "improv-say-test" / "track.wav";
  fs::remove(wav);
  Result r = improv("run " + scene.string() + " --seconds 7 --audio " + wav.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(wav, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GE(bytes.size(), 44u);
  EXPECT_EQ(bytes.substr(0, 4), "RIFF");
  EXPECT_EQ(bytes.substr(8, 8), "WAVEfmt ");
  EXPECT_EQ(le32(bytes, 20) & 0xffff, 1u);  // PCM
  EXPECT_EQ(le32(bytes, 20) >> 16, 1u);     // mono
  EXPECT_EQ(le32(bytes, 24), 22050u);       // samples a second
  EXPECT_EQ(le32(bytes, 32) >> 16, 16u);    // bits a sample
  EXPECT_EQ(bytes.substr(36, 4), "data");
  const std::size_t count = 7 * 22050;  // the run's length
  ASSERT_EQ(le32(bytes, 40), count * 2);
  ASSERT_EQ(bytes.size(), 44 + count * 2);
  std::vector<std::int16_t> track(count);
  std::memcpy(track.data(), bytes.data() + 44, count * 2);

  // What eSpeak NG says for the same utterances in the same order, placed at the says' times.
  std::vector<nlohmann::json> says = events(r.out, "say");
  ASSERT_EQ(says.size(), 4u);
  std::vector<Said> said;
  for (const nlohmann::json& say : says) {
    Voice voice;
    if (say["actor"] == "Ann") voice = {"en-us+f3", 200, 70};
    if (say["actor"] == "Bob" && say["text"] == "Slowly now.") voice = {"en-us", 120, 20};
    said.push_back({say["text"], voice});
  }
  const std::vector<std::vector<std::int16_t>> sounds = samples_from_a_fresh_process(said);
  ASSERT_EQ(sounds.size(), says.size());
  std::vector<std::int32_t> expected(count, 0);
  std::vector<bool> speaking(count, false);
  for (std::size_t i = 0; i < says.size(); ++i) {
    const auto first = static_cast<std::size_t>(std::llround(says[i]["t"].get<double>() * 22050));
    for (std::size_t j = 0; j < sounds[i].size() && first + j < count; ++j) {
      expected[first + j] += sounds[i][j];
      speaking[first + j] = true;
    }
  }
  std::size_t sounding = 0, differing = 0, noisy_silence = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const std::int32_t clipped = std::clamp<std::int32_t>(expected[k], -32768, 32767);
    if (track[k] != clipped) ++differing;
    if (!speaking[k] && track[k] != 0) ++noisy_silence;
    if (speaking[k] && track[k] != 0) ++sounding;
  }
  EXPECT_EQ(differing, 0u);
  EXPECT_EQ(noisy_silence, 0u);
  EXPECT_GT(sounding, count / 4);  // the voices are heard, not only placed
}

TEST(SpeakingOnStage, ASoundTrackThatCannotBeWrittenIsAClearErrorBeforeTheRun) {
  const fs::path scene = write_scene("conversation.improv", kConversation);
  Result r = improv("run " + scene.string() + " --audio /nonexistent-dir/track.wav");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "error: cannot write the sound track to /nonexistent-dir/track.wav: No such file or "
            "directory\n");
  EXPECT_TRUE(r.out.empty());  // nothing ran
}

// The paper's Extended Example: Izzy laughs at her own joke once "No Soap, Radio" is
// "completed", which is when eSpeak NG's words end.
TEST(SpeakingOnStage, TheJokesTimingFollowsTheSpeech) {
  Result r = improv("run " + std::string(IMPROV_SOURCE_DIR) + "/examples/joke.improv --seconds 20");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<nlohmann::json> says = events(r.out, "say");
  ASSERT_EQ(says.size(), 1u);
  const nlohmann::json& joke = says[0];
  EXPECT_EQ(joke["actor"], "Izzy");
  const std::vector<double> expected = lengths_from_a_fresh_process({{joke["text"], Voice{}}});
  ASSERT_EQ(expected.size(), 1u);
  EXPECT_EQ(joke["seconds"].get<double>(), expected[0]);
  const double end = joke["t"].get<double>() + expected[0];
  double laughed = -1;
  for (const nlohmann::json& s : events(r.out, "action.select")) {
    if (s["actor"] == "Izzy" && s["action"] == "Laugh" && laughed < 0) laughed = s["t"];
  }
  EXPECT_GE(laughed, end - 1e-9);
  EXPECT_LE(laughed, end + 2 * kStep + 1e-9);
}

}  // namespace
}  // namespace improv::speech
