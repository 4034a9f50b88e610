// The names of a stage on NATS (net/stage_keys.h, docs/NETWORK.md), without a server.

#include "net/stage_keys.h"

#include <gtest/gtest.h>

#include "base/diagnostics.h"
#include "lang/loader.h"
#include "net/stage_record.h"

namespace improv::net {
namespace {

TEST(NetKeys, NamesAreEncodedSoThatAnyNameFitsAKey) {
  EXPECT_EQ(encode_name("Otto"), "Otto");
  EXPECT_EQ(encode_name("Walk To Door"), "Walk=20To=20Door");
  EXPECT_EQ(encode_name("mood.level"), "mood=2Elevel");
  EXPECT_EQ(encode_name("Caf\xC3\xA9"), "Caf=C3=A9");
  EXPECT_EQ(encode_name(""), "=");
  for (std::string name : {"Otto", "Walk To Door", "a=b", "", "x.y>z*", "\xC3\xA9 _-"}) {
    EXPECT_EQ(decode_name(encode_name(name)), name) << name;
  }
}

TEST(NetKeys, ATokenThatIsNoEncodingIsRefused) {
  for (std::string bad : {"", "a b", "=2", "=zz", "=20=2", "=41", "=2e", "a.b"}) {
    EXPECT_FALSE(decode_name(bad).has_value()) << bad;
  }
}

TEST(NetKeys, StageNamesAreKeyAndSubjectSafe) {
  EXPECT_TRUE(valid_stage_name("joke_2-b"));
  EXPECT_FALSE(valid_stage_name(""));
  EXPECT_FALSE(valid_stage_name("a.b"));
  EXPECT_FALSE(valid_stage_name("a b"));
  EXPECT_FALSE(valid_stage_name(std::string(65, 'a')));
  EXPECT_EQ(bucket_name("joke"), "improv_joke");
  EXPECT_EQ(direct_subject("joke"), "improv.joke.direct");
  // An actor's events: every byte outside A-Z a-z 0-9 _ - is `_` (the issue's contract); a
  // directive or cue to one actor names it one to one, as keys do.
  EXPECT_EQ(events_subject("joke", "Walk Er"), "improv.joke.events.Walk_Er");
  EXPECT_EQ(events_subject("joke", "Café"), "improv.joke.events.Caf__");
  EXPECT_EQ(events_subject("joke", ""), "improv.joke.events.=");
  EXPECT_EQ(direct_subject("joke", "Walk Er"), "improv.joke.direct.Walk=20Er");
  EXPECT_EQ(cue_subject("joke", "Walk Er"), "improv.joke.cue.Walk=20Er");
  EXPECT_EQ(subject_token("my scene.v2"), "my_scene_v2");
  EXPECT_TRUE(valid_stage_name(subject_token("my scene.v2")));
}

TEST(NetKeys, TheStageRecordReadsBackAsWritten) {
  StageRecord record;
  record.epoch = std::chrono::system_clock::time_point(std::chrono::seconds(1717171717));
  record.rate = 30;
  record.seed = 18446744073709551615ull;
  record.scene = "0123456789abcdef";
  std::optional<StageRecord> back = StageRecord::parse(record.to_json());
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->epoch, record.epoch);
  EXPECT_EQ(back->rate, 30);
  EXPECT_EQ(back->seed, record.seed);
  EXPECT_EQ(back->scene, record.scene);
  EXPECT_EQ(back->reloaded, 0u);
  EXPECT_EQ(record.to_json().find("reloaded"), std::string::npos);  // a stage never reloaded
  record.reloaded = 4321;
  back = StageRecord::parse(record.to_json());
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->reloaded, 4321u);
  EXPECT_FALSE(StageRecord::parse(R"({"epoch":1,"rate":60,"seed":"1","scene":"","reloaded":-1})"));
  EXPECT_FALSE(StageRecord::parse(R"({"epoch":1,"rate":0,"seed":"1","scene":""})"));
  EXPECT_FALSE(StageRecord::parse(R"({"epoch":1,"rate":60,"seed":1,"scene":""})"));
  EXPECT_FALSE(StageRecord::parse("not json"));
}

class NetKeysOfAScene : public ::testing::Test {
 protected:
  void SetUp() override {
    scene = lang::load_scene({IMPROV_SOURCE_DIR "/examples/joke.improv"}, sources, diagnostics);
    ASSERT_TRUE(scene.has_value());
    keys.emplace(*scene);
  }
  lang::Id action(std::string_view name) const {
    for (lang::Id i = 0; i < scene->actions.size(); ++i) {
      if (scene->names.text(scene->actions[i].name) == name) return i;
    }
    return lang::kNoId;
  }

  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;
  std::optional<StageKeys> keys;
};

TEST_F(NetKeysOfAScene, EveryChangeReadsBackAsTheChangeWritten) {
  const lang::Id otto = scene->actor_named("Otto"), izzy = scene->actor_named("Izzy");
  const lang::Id wave = action("Wave_left");
  ASSERT_NE(otto, lang::kNoId);
  ASSERT_NE(wave, lang::kNoId);
  const lang::Id group = scene->actions[wave].group;

  anim::SelectionEvent selection{wave, 3.5, true, {1, 0, -2.25}, false};
  anim::InstanceRecord instance{2.0, 7, 9};
  const std::string key = keys->selection_key(otto, group);
  EXPECT_EQ(key, "actor.Otto.selection.Waving");
  auto change = keys->decode(key, keys->selection_value(selection, instance));
  ASSERT_TRUE(change.has_value());
  const auto& back = std::get<world::SelectionChange>(*change);
  EXPECT_EQ(back.actor, otto);
  EXPECT_EQ(back.group, group);
  EXPECT_EQ(back.selection.action, wave);
  EXPECT_EQ(back.selection.time, 3.5);
  EXPECT_TRUE(back.selection.has_target);
  EXPECT_EQ(back.selection.target, (lang::Vec3{1, 0, -2.25}));
  ASSERT_TRUE(back.instance.has_value());
  EXPECT_EQ(back.instance->number, 7u);
  EXPECT_EQ(back.instance->begun, 9u);
  EXPECT_EQ(back.instance->start, 2.0);

  anim::SteeringEvent steering{1.5, 1.2, 0.5};
  change = keys->decode(keys->steering_key(otto), keys->steering_value(steering));
  ASSERT_TRUE(change.has_value());
  const auto& steer = std::get<world::SteeringChange>(*change);
  EXPECT_EQ(steer.actor, otto);
  EXPECT_NEAR(steer.steering.turn_rate, 0.5, 1e-12);
  EXPECT_EQ(steer.steering.speed, 1.2);

  // An utterance: its start, length and mouth shapes, as they were.
  world::SpeechChange speech{
      otto, 4.25, 1.5,
      std::make_shared<const std::vector<anim::MouthShape>>(
          std::vector<anim::MouthShape>{{0, 0.25f}, {0.125, 0.875f}, {1.5, 0}})};
  EXPECT_EQ(keys->speech_key(otto), "actor.Otto.speech");
  change = keys->decode(keys->speech_key(otto), keys->speech_value(speech));
  ASSERT_TRUE(change.has_value());
  const auto& said = std::get<world::SpeechChange>(*change);
  EXPECT_EQ(said.actor, otto);
  EXPECT_EQ(said.start, 4.25);
  EXPECT_EQ(said.seconds, 1.5);
  ASSERT_EQ(said.mouth->size(), 3u);
  EXPECT_EQ((*said.mouth)[1].t, 0.125);
  EXPECT_EQ((*said.mouth)[1].open, 0.875f);

  // A property with an argument, holding an object; then one holding a text no one had written.
  mind::PropertyKey sympathy{{lang::ObjectKind::actor, otto},
                             scene->names.intern("sympathy toward"),
                             {lang::ObjectKind::actor, izzy}};
  EXPECT_EQ(keys->property_key(sympathy), "actor.Otto.property.sympathy=20toward.actor.Izzy");
  change = keys->decode(
      keys->property_key(sympathy),
      keys->property_value(mind::Value::of(lang::ObjectRef{lang::ObjectKind::actor, izzy})));
  ASSERT_TRUE(change.has_value());
  const auto& property = std::get<world::PropertyChange>(*change);
  EXPECT_EQ(property.key, sympathy);
  EXPECT_EQ(property.value, mind::Value::of(lang::ObjectRef{lang::ObjectKind::actor, izzy}));
  change = keys->decode("actor.Otto.property.mood", R"({"value":"gr\u00e4mlich"})");
  ASSERT_TRUE(change.has_value());
  EXPECT_EQ(scene->names.text(std::get<world::PropertyChange>(*change).value.text()),
            "gr\xC3\xA4mlich");
}

// Who holds a prop (take, drop): holder.<P>, {"holder":"Otto","t":…} or {"holder":null,…}.
TEST_F(NetKeysOfAScene, AHolderReadsBackAsTheHolderChangeWritten) {
  const lang::Id otto = scene->actor_named("Otto"), izzy = scene->actor_named("Izzy");
  EXPECT_EQ(keys->holder_key(izzy), "holder.Izzy");
  EXPECT_EQ(keys->holder_value(otto, 2.5), R"({"holder":"Otto","t":2.5})");
  EXPECT_EQ(keys->holder_value(lang::kNoId, 3), R"({"holder":null,"t":3.0})");
  auto change = keys->decode(keys->holder_key(izzy), keys->holder_value(otto, 2.5));
  ASSERT_TRUE(change.has_value());
  const auto& held = std::get<world::HolderChange>(*change);
  EXPECT_EQ(held.prop, izzy);
  EXPECT_EQ(held.holder, otto);
  EXPECT_EQ(held.time, 2.5);
  EXPECT_EQ(held.by, lang::kNoId);  // from elsewhere: not to be sent on
  change = keys->decode("holder.Izzy", R"({"holder":null,"t":3})");
  ASSERT_TRUE(change.has_value());
  EXPECT_EQ(std::get<world::HolderChange>(*change).holder, lang::kNoId);
  EXPECT_FALSE(keys->decode("holder.Nobody", R"({"holder":null,"t":3})"));
  EXPECT_FALSE(keys->decode("holder.Izzy", R"({"holder":"Nobody","t":3})"));
  EXPECT_FALSE(keys->decode("holder.Izzy", R"({"holder":1,"t":3})"));
  EXPECT_FALSE(keys->decode("holder.Izzy", R"({"holder":null})"));
  EXPECT_FALSE(keys->decode("holder.Izzy.x", R"({"holder":null,"t":3})"));
}

TEST_F(NetKeysOfAScene, KeysOfOtherScenesOrMalformedValuesAreNotChanges) {
  EXPECT_FALSE(keys->decode("stage", "{}"));
  EXPECT_FALSE(keys->decode("actor.Nobody.steering", R"({"t":1,"speed":0,"turning":0})"));
  EXPECT_FALSE(keys->decode("actor.Otto.steering", R"({"t":1,"speed":"fast","turning":0})"));
  EXPECT_FALSE(keys->decode("actor.Otto.selection.Waving", R"({"t":1,"action":"Stand"})"));
  EXPECT_FALSE(keys->decode("actor.Otto.selection.Waving", "not json"));
  EXPECT_FALSE(keys->decode("actor.Otto.script.BEHAVIOR", R"({"script":"No Such Script"})"));
  // Mouth shapes out of time order, past the utterance's end, wider than open, or malformed.
  for (const char* mouth : {R"([[0.5,0.2],[0.25,0.2]])", R"([[2,0.2]])", R"([[0,1.5]])",
                            R"([[0,-0.1]])", R"([[0]])", R"([["0",0.2]])", R"({"0":0.2})"}) {
    EXPECT_FALSE(keys->decode("actor.Otto.speech",
                              std::string(R"({"t":1,"seconds":1,"mouth":)") + mouth + "}"))
        << mouth;
  }
  EXPECT_FALSE(keys->decode("actor.Otto.speech", R"({"t":1,"seconds":-1,"mouth":[]})"));
  EXPECT_FALSE(keys->decode("actor.Nobody.speech", R"({"t":1,"seconds":1,"mouth":[]})"));
}

}  // namespace
}  // namespace improv::net
