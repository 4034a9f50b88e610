// speech::Synthesizer: eSpeak NG's sound of a text and the mouth's shapes saying it.

#include "speech/synthesizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace improv::speech {
namespace {

class Speaking : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string error;
    synthesizer_ = Synthesizer::open(&error).release();
    ASSERT_NE(synthesizer_, nullptr) << error;
  }
  static void TearDownTestSuite() {
    delete synthesizer_;
    synthesizer_ = nullptr;
  }
  static Utterance say(const std::string& text, const Voice& voice = {}) {
    std::string error;
    std::optional<Utterance> said = synthesizer_->say(text, voice, &error);
    EXPECT_TRUE(said) << error;
    return said.value_or(Utterance{});
  }
  static Synthesizer* synthesizer_;
};
Synthesizer* Speaking::synthesizer_ = nullptr;

TEST_F(Speaking, ASentenceTakesAboutAsLongAsItsWordsAtTheVoicesSpeed) {
  const Utterance u = say("Did you hear the one about the fish and the bicycle?");
  EXPECT_EQ(u.sample_rate, 22050);
  // Eleven words at 175 a minute: some 3.8 s; eSpeak adds pauses and shortens short words.
  EXPECT_GT(u.seconds(), 2.0);
  EXPECT_LT(u.seconds(), 5.5);
  // Sound, not silence.
  const auto loudest = std::max_element(u.samples.begin(), u.samples.end(),
                                        [](int a, int b) { return std::abs(a) < std::abs(b); });
  EXPECT_GT(std::abs(*loudest), 1000);
}

// eSpeak NG carries a little state from one utterance to the next (where its voice's last
// pitch period ended), so the same text in the same voice may take a few milliseconds more or
// less after other texts: the same within 2 %, its mouth's shapes the same ones at nearly the
// same times. (A run says its texts in stage order on one synthesizer, so the same run from a
// fresh process takes the same times.)
TEST_F(Speaking, TheSameTextInTheSameVoiceTakesNearlyTheSameTimeAndMouthShapes) {
  const Utterance a = say("No soap, radio.", {"en-us+f3", 160, 60});
  say("Hello there, friend.");
  const Utterance b = say("No soap, radio.", {"en-us+f3", 160, 60});
  EXPECT_NEAR(a.seconds(), b.seconds(), 0.02 * a.seconds());
  ASSERT_EQ(a.mouth.size(), b.mouth.size());
  for (std::size_t i = 0; i < a.mouth.size(); ++i) {
    EXPECT_NEAR(a.mouth[i].t, b.mouth[i].t, 0.03) << i;
    EXPECT_EQ(a.mouth[i].open, b.mouth[i].open) << i;
  }
  const Utterance c = say("No soap, radio.", {"en-us", 250, 50});
  EXPECT_LT(c.seconds(), 0.9 * a.seconds()) << "another voice and speed, another length";
}

TEST_F(Speaking, AFasterVoiceSaysItSoonerAndAnotherPitchSoundsOtherwise) {
  const std::string text = "The elephant walked slowly across the stage.";
  const Utterance slow = say(text, {"en-us", 120, 50}), fast = say(text, {"en-us", 300, 50});
  EXPECT_LT(fast.seconds(), slow.seconds() * 0.7);
  const Utterance high = say(text, {"en-us", 175, 90}), low = say(text, {"en-us", 175, 10});
  EXPECT_NE(high.samples, low.samples);
}

TEST_F(Speaking, TheMouthOpensOnVowelsAndClosesOnTheLipsAndAtTheEnd) {
  const Utterance u = say("Mama, open the window.");
  ASSERT_GT(u.mouth.size(), 8u);
  EXPECT_TRUE(std::is_sorted(u.mouth.begin(), u.mouth.end(),
                             [](const MouthShape& a, const MouthShape& b) { return a.t < b.t; }));
  EXPECT_TRUE(std::any_of(u.mouth.begin(), u.mouth.end(), [](const MouthShape& s) {
    return s.open >= 0.9f;
  })) << "an open 'a'";
  EXPECT_TRUE(std::any_of(u.mouth.begin(), u.mouth.end(), [](const MouthShape& s) {
    return s.open == 0 && s.t > 0;
  })) << "closed lips on 'm'";
  for (const MouthShape& s : u.mouth) {
    EXPECT_GE(s.open, 0);
    EXPECT_LE(s.open, 1);
    EXPECT_LE(s.t, u.seconds() + 0.05);
  }
  EXPECT_EQ(u.mouth.back().open, 0);  // shut once it is said
  EXPECT_EQ(u.open_at(-1), 0);
  EXPECT_EQ(u.open_at(u.seconds() + 1), 0);
}

TEST_F(Speaking, PhonemesShapeTheMouth) {
  EXPECT_EQ(mouth_open_for("a"), 1.0f);
  EXPECT_EQ(mouth_open_for("aI"), 1.0f);
  EXPECT_EQ(mouth_open_for("m"), 0);
  EXPECT_EQ(mouth_open_for("_:"), 0);
  EXPECT_EQ(mouth_open_for(""), 0);
  EXPECT_GT(mouth_open_for("@"), mouth_open_for("f"));
}

TEST_F(Speaking, AnUnknownVoiceOrTooLongATextIsAnErrorThatSaysWhy) {
  std::string error;
  EXPECT_FALSE(synthesizer_->say("hello", {"no-such-voice", 175, 50}, &error));
  EXPECT_NE(error.find("no-such-voice"), std::string::npos) << error;
  EXPECT_FALSE(synthesizer_->say(std::string(Synthesizer::kMaxText + 1, 'a'), {}, &error));
  EXPECT_NE(error.find("16 KB"), std::string::npos) << error;
  // Nothing to say, or bytes that are not words, still say (nothing much) without failing.
  EXPECT_TRUE(synthesizer_->say("", {}, &error)) << error;
  EXPECT_TRUE(synthesizer_->say("\x01\x02 <b>&amp; \xff", {}, &error)) << error;
  // A second synthesizer in the process is refused: eSpeak NG is one.
  EXPECT_EQ(Synthesizer::open(&error), nullptr);
  EXPECT_NE(error.find("in use"), std::string::npos) << error;
}

}  // namespace
}  // namespace improv::speech
