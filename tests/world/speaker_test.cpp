// The stage's speech rule (world/speaker.h, docs/ARCHITECTURE.md "Speech") with a speaker of the
// test's own, so that each length is known: a say asked in step n is collected at the start of
// step n + 1 and starts then; its clause holds for the speaker's length; the voice is the actor's
// properties as they are when it speaks.

#include "world/speaker.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lang/renaming.h"
#include "test_stage.h"

namespace improv::world {
namespace {

// Says everything in `seconds`, and remembers what it was asked and when it was collected.
class TestSpeaker final : public Speaker {
 public:
  explicit TestSpeaker(double seconds) : seconds_(seconds) {}
  std::vector<SpeechRequest> asked;
  std::vector<double> collected_at;
  std::size_t pending = 0;
  void ask(SpeechRequest request) override {
    asked.push_back(std::move(request));
    ++pending;
  }
  Speech collect(double now) override {
    EXPECT_GT(pending, 0u) << "collected more than was asked";
    --pending;
    collected_at.push_back(now);
    Speech speech;
    speech.seconds = seconds_;
    speech.mouth = {{0, 0.8f}, {seconds_ / 2, 0.0f}};
    return speech;
  }

 private:
  double seconds_;
};

struct Spoken {
  std::unique_ptr<test_stage::StagedScene> s = std::make_unique<test_stage::StagedScene>();
  TestSpeaker speaker{2.5};
};

std::unique_ptr<Spoken> speak(const std::string& text) {
  auto spoken = std::make_unique<Spoken>();
  test_stage::StagedScene& s = *spoken->s;
  s.scene = lang::load_scene_text({{"scene.improv", text}}, s.sources, s.diagnostics);
  if (!s.scene) return spoken;
  s.stage.emplace(*s.scene, StageOptions{60, 0, true});
  s.stage->observe(&s.trace);
  s.stage->speak_with(&spoken->speaker);
  s.stage->start();
  return spoken;
}

const char* kScene = R"(
define ACTOR "Ann" { "voice" is "en-gb+m3" "pitch" is 30 "rate" is 120 starts with { "Talking" } }
define GROUP "Talk" of scripts { "Quiet" "Talking" }
define SCRIPT "Quiet" { }
define SCRIPT "Talking"
{
  "completed" is false
  { say "One two three." }
  { set my "pitch" to 90 say "Four." }
}
define ACTOR "Bob" { }
)";

TEST(StageSpeaking, ASayIsCollectedAtTheNextStepAndHoldsForTheSpeakersLength) {
  auto spoken = speak(kScene);
  test_stage::StagedScene& s = *spoken->s;
  ASSERT_TRUE(s.scene) << s.errors();
  ASSERT_EQ(spoken->speaker.asked.size(), 1u);  // asked at time 0, in the clause's step
  EXPECT_TRUE(s.find({"\"say\""}).empty());     // heard of only at the next step
  EXPECT_TRUE(spoken->speaker.collected_at.empty());
  s.stage->step();
  ASSERT_EQ(spoken->speaker.collected_at.size(), 1u);
  EXPECT_DOUBLE_EQ(spoken->speaker.collected_at[0], 1.0 / 60);
  ASSERT_EQ(s.find({"\"say\""}).size(), 1u);
  EXPECT_EQ(s.find({"\"say\""})[0],
            R"({"t":0.016666666666666666,"actor":"Ann","event":"say","text":"One two three.",)"
            R"("seconds":2.5})");
  // The clause holds until 1/60 + 2.5 s; "completed" is committed then, and the next clause
  // goes on a step later.
  s.run_until(2.5);
  EXPECT_EQ(spoken->speaker.asked.size(), 1u);
  s.run_until(2.5 + 3.0 / 60);
  ASSERT_EQ(spoken->speaker.asked.size(), 2u);
  const std::vector<std::string> says = s.find({"\"say\""});
  ASSERT_EQ(says.size(), 2u);
  const double second = test_stage::time_of(says[1]);
  EXPECT_GE(second, 1.0 / 60 + 2.5);
  EXPECT_LE(second, 1.0 / 60 + 2.5 + 3.0 / 60);
  EXPECT_EQ(spoken->speaker.pending, 0u);
}

TEST(StageSpeaking, TheVoiceIsTheActorsPropertiesWhenItSpeaks) {
  auto spoken = speak(kScene);
  test_stage::StagedScene& s = *spoken->s;
  ASSERT_TRUE(s.scene) << s.errors();
  s.run_until(3);
  ASSERT_EQ(spoken->speaker.asked.size(), 2u);
  const SpeechRequest& first = spoken->speaker.asked[0];
  EXPECT_EQ(first.actor, s.actor("Ann"));
  EXPECT_EQ(first.text, "One two three.");
  EXPECT_EQ(first.voice, "en-gb+m3");
  EXPECT_EQ(first.pitch, 30);
  EXPECT_EQ(first.words_per_minute, 120);
  // Set in the same clause, before the say: the actor's own write is read at once.
  EXPECT_EQ(spoken->speaker.asked[1].pitch, 90);
}

TEST(StageSpeaking, TheMouthFollowsTheUtteranceAndShutsAfterIt) {
  auto spoken = speak(kScene);
  test_stage::StagedScene& s = *spoken->s;
  ASSERT_TRUE(s.scene) << s.errors();
  const anim::Body* body = s.stage->body(s.actor("Ann"));
  ASSERT_NE(body, nullptr);
  std::size_t mouth = body->dof_count();
  for (std::size_t d = 0; d < body->dof_count(); ++d) {
    if (body->dof_name(d) == "MOUTH") mouth = d;
  }
  ASSERT_LT(mouth, body->dof_count());
  EXPECT_EQ(body->dof(mouth), 0);  // silent before the say is heard
  s.stage->step();                 // heard from 1/60: 0.8 for the first 1.25 s, then shut
  EXPECT_FLOAT_EQ(body->dof(mouth), 0.8f);
  s.run_until(1.0);
  EXPECT_FLOAT_EQ(body->dof(mouth), 0.8f);
  s.run_until(2.0);
  EXPECT_EQ(body->dof(mouth), 0);
  // Bob says nothing: his mouth is never driven.
  const anim::Body* bob = s.stage->body(s.actor("Bob"));
  ASSERT_NE(bob, nullptr);
  EXPECT_FALSE(bob->dof_driven(mouth));
}

// A live reload between a say and its hearing (docs/ARCHITECTURE.md, "Live reload"): the new
// stage hears it, once, and the clause that said it holds for its length as before.
TEST(StageSpeaking, AReloadBetweenASayAndItsHearingLosesNothing) {
  auto spoken = speak(kScene);
  test_stage::StagedScene& s = *spoken->s;
  ASSERT_TRUE(s.scene) << s.errors();
  ASSERT_EQ(spoken->speaker.asked.size(), 1u);
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene =
      lang::load_scene_text({{"scene.improv", kScene}}, sources, diagnostics);
  ASSERT_TRUE(scene) << diagnostics.render(sources);
  Stage stage(*scene, StageOptions{60, 0, true});
  stage.take_over(*s.stage, lang::Renaming(*s.scene, *scene));
  stage.step();
  EXPECT_EQ(spoken->speaker.collected_at.size(), 1u);
  ASSERT_EQ(s.find({"\"say\""}).size(), 1u);  // the observers moved to the new stage
  EXPECT_NE(s.find({"\"say\""})[0].find(R"("text":"One two three.","seconds":2.5)"),
            std::string::npos);
  while (stage.time() < 2.5 + 3.0 / 60) stage.step();
  EXPECT_EQ(spoken->speaker.asked.size(), 2u);  // the next clause went on after 2.5 s
  EXPECT_EQ(s.find({"\"say\""}).size(), 2u);
  EXPECT_EQ(spoken->speaker.pending, 0u);
}

}  // namespace
}  // namespace improv::world
