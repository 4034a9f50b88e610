// A stage's NATS permissions (docs/NETWORK.md, "Security"): the generator of net/permissions.h
// alone, then the account `improv creds` writes, loaded by a real nats-server, with each role's
// credentials: what each may do works, and each refusal is a permission error the client sees
// at once, not a time-out.

#include "net/permissions.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "collector.h"
#include "improv_process.h"
#include "nats_server.h"
#include "net/connection.h"
#include "net/key_value.h"
#include "net/stage_keys.h"

namespace improv::net {
namespace {

using namespace std::chrono_literals;
using testing::NatsServer;
using Improv = testing::ImprovProcess;

const std::string kScene = IMPROV_SOURCE_DIR "/examples/joke.improv";  // Otto, Izzy, Elli

bool has(const std::vector<std::string>& subjects, const std::string& subject) {
  return std::find(subjects.begin(), subjects.end(), subject) != subjects.end();
}

// --- the generator ---------------------------------------------------------------------------

TEST(NetPermissions, EveryRoleGetsAUserOfTheStagesAccount) {
  Grants grants{{"Otto", "Mr. Blue"}, {{"left", {"Izzy", "Otto"}}}};
  auto users = stage_users("joke", {"Otto", "Izzy", "Mr. Blue"}, grants);
  ASSERT_TRUE(users) << users.error().text;
  std::vector<std::string> names;
  for (const StageUser& user : *users) names.push_back(user.user);
  EXPECT_EQ(names, (std::vector<std::string>{"joke.director", "joke.viewer", "joke.player-Otto",
                                             "joke.player-Mr=2E=20Blue", "joke.mind-left"}));
  EXPECT_EQ(account_name("joke"), "improv_joke");
}

TEST(NetPermissions, AViewerOnlyReadsTheBucketAndHearsTheEvents) {
  auto users = stage_users("joke", {"Otto"}, {});
  ASSERT_TRUE(users);
  const StageUser& viewer = (*users)[1];
  EXPECT_EQ(viewer.role, Role::viewer);
  for (const std::string& subject : viewer.publish) {
    EXPECT_EQ(subject.rfind("$KV.", 0), std::string::npos) << subject;     // writes no key
    EXPECT_EQ(subject.rfind("improv.", 0), std::string::npos) << subject;  // directs nobody
    EXPECT_EQ(subject.find("CREATE.KV_improv_joke") != std::string::npos &&
                  subject.find("STREAM") != std::string::npos,
              false)
        << subject;
  }
  EXPECT_TRUE(has(viewer.subscribe, "improv.joke.events.>"));
  EXPECT_FALSE(viewer.allow_responses);
}

TEST(NetPermissions, APlayerDirectsItsActorOnlyOnItsOwnSubject) {
  auto users = stage_users("joke", {"Otto", "Izzy"}, {{"Otto"}, {}});
  ASSERT_TRUE(users);
  const StageUser& player = (*users)[2];
  EXPECT_TRUE(has(player.publish, "improv.joke.direct.Otto"));
  EXPECT_FALSE(has(player.publish, "improv.joke.direct"));
  EXPECT_FALSE(has(player.publish, "improv.joke.direct.Izzy"));
  EXPECT_FALSE(has(player.publish, "improv.joke.direct.*"));
}

TEST(NetPermissions, AMindWritesItsActorsKeysAndSharedPropertiesOnly) {
  auto users = stage_users("joke", {"Otto", "Izzy"}, {{}, {{"left", {"Otto"}}}});
  ASSERT_TRUE(users);
  const StageUser& mind = (*users)[2];
  EXPECT_EQ(mind.actors, std::vector<std::string>{"Otto"});
  for (const char* subject :
       {"$KV.improv_joke.actor.Otto.>", "$KV.improv_joke.claim.Otto", "$KV.improv_joke.stage",
        "$KV.improv_joke.scene", "$KV.improv_joke.actor.*.property.>", "$KV.improv_joke.holder.>",
        "improv.joke.events.>", "$JS.API.STREAM.CREATE.KV_improv_joke", "$KV.improv_joke.node.*"}) {
    EXPECT_TRUE(has(mind.publish, subject)) << subject;
  }
  EXPECT_FALSE(has(mind.publish, "$KV.improv_joke.>"));
  EXPECT_FALSE(has(mind.publish, "$KV.improv_joke.claim.Izzy"));
  EXPECT_FALSE(has(mind.publish, "$KV.improv_joke.actor.Izzy.>"));
  // It hears every actor's directives (a mind may come to it), and answers its minds' only.
  EXPECT_TRUE(has(mind.subscribe, "improv.joke.direct.*"));
  EXPECT_TRUE(mind.allow_responses);
}

TEST(NetPermissions, ADomainGrantsItsJetStreamAndKeyValueSubjectsToo) {
  Grants grants{{"Otto"}, {{"left", {"Otto"}}}, "hub"};
  auto users = stage_users("joke", {"Otto", "Izzy"}, grants);
  ASSERT_TRUE(users) << users.error().text;
  const StageUser &director = (*users)[0], &viewer = (*users)[1], &player = (*users)[2],
                  &mind = (*users)[3];
  for (const StageUser* user : {&director, &viewer, &player, &mind}) {
    for (const char* subject :
         {"$JS.API.STREAM.INFO.KV_improv_joke", "$JS.hub.API.STREAM.INFO.KV_improv_joke",
          "$JS.hub.API.CONSUMER.CREATE.KV_improv_joke"}) {
      EXPECT_TRUE(has(user->publish, subject)) << user->role_name << ": " << subject;
    }
  }
  EXPECT_TRUE(has(director.publish, "$JS.hub.API.$KV.improv_joke.>"));
  EXPECT_TRUE(has(mind.publish, "$JS.hub.API.$KV.improv_joke.claim.Otto"));
  EXPECT_FALSE(has(mind.publish, "$JS.hub.API.$KV.improv_joke.claim.Izzy"));
  EXPECT_FALSE(has(viewer.publish, "$JS.hub.API.$KV.improv_joke.>"));
  EXPECT_FALSE(has(viewer.publish, "$JS.hub.API.STREAM.CREATE.KV_improv_joke"));
  EXPECT_FALSE(has(player.publish, "$JS.hub.API.improv.joke.direct.Otto"));  // not JetStream's
  grants.domain = "h.ub";
  EXPECT_FALSE(stage_users("joke", {"Otto"}, grants));
}

TEST(NetPermissions, AGrantOfAnUnknownActorOrABadNameIsAnError) {
  EXPECT_FALSE(stage_users("joke", {"Otto"}, {{"Gregor"}, {}}));
  EXPECT_FALSE(stage_users("joke", {"Otto"}, {{}, {{"left", {"Gregor"}}}}));
  EXPECT_FALSE(stage_users("joke", {"Otto"}, {{}, {{"le ft", {"Otto"}}}}));
  EXPECT_FALSE(stage_users("joke", {"Otto"}, {{}, {{"left", {}}}}));
  EXPECT_FALSE(stage_users("joke", {"Otto"}, {{"Otto", "Otto"}, {}}));
  EXPECT_FALSE(stage_users("jo.ke", {"Otto"}, {}));
  auto unknown = stage_users("joke", {"Otto"}, {{"Gregor"}, {}});
  EXPECT_NE(unknown.error().text.find("Gregor"), std::string::npos);
}

TEST(NetPermissions, ACredentialsFileReadsBackAsItsUserAndPassword) {
  auto users = stage_users("joke", {"Otto"}, {});
  ASSERT_TRUE(users);
  auto read = parse_credentials(credentials_text("joke", (*users)[1], "s3cret"));
  ASSERT_TRUE(read) << read.error().text;
  EXPECT_EQ(read->user, "joke.viewer");
  EXPECT_EQ(read->password, "s3cret");
  EXPECT_FALSE(parse_credentials("user: joke.viewer\n"));
  EXPECT_FALSE(parse_credentials("-----BEGIN NATS USER JWT-----\n"));
  const std::string config = account_config("joke", *users, {"$2b$10$a", "$2b$10$b"});
  EXPECT_NE(config.find("improv_joke {"), std::string::npos);
  EXPECT_NE(config.find("jetstream: enabled"), std::string::npos);
  EXPECT_NE(config.find(R"(password: "$2b$10$b")"), std::string::npos);
}

// --- against a real server -------------------------------------------------------------------

// `improv creds` for the joke's stage `stage` into a folder of its own, and a server with the
// account it wrote.
struct SecuredStage {
  std::string stage;
  std::filesystem::path folder = make_folder();
  bool made = write();
  NatsServer server{"accounts {\n" + read(stage + ".accounts.conf") + "}\n"};

  explicit SecuredStage(std::string name) : stage(std::move(name)) {}
  ~SecuredStage() {
    std::error_code ignored;
    std::filesystem::remove_all(folder, ignored);
  }

  static std::filesystem::path make_folder() {
    char pattern[] = "/tmp/improv-creds-XXXXXX";
    if (mkdtemp(pattern) == nullptr) throw std::runtime_error("cannot make a folder in /tmp");
    return std::filesystem::path(pattern) / "creds";  // the command makes this one
  }
  bool write() {
    Improv creds({"creds", kScene, "--stage", stage, "--out", folder.string(), "--player", "Otto",
                  "--mind-node", "otto=Otto"});
    if (creds.wait(30s) != 0) throw std::runtime_error("improv creds failed");
    return true;
  }
  std::string read(const std::string& name) const {
    std::ifstream in(folder / name);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  std::string creds(const std::string& role) const {
    return (folder / (stage + "." + role + ".creds")).string();
  }
  Connection connect(const std::string& role) const {
    ConnectOptions options;
    options.url = server.url();
    auto credentials = parse_credentials(read(stage + "." + role + ".creds"));
    if (!credentials) throw std::runtime_error(credentials.error().text);
    options.credentials = *credentials;
    auto connected = Connection::connect(options);
    if (!connected) throw std::runtime_error(describe(connected.error()));
    return std::move(connected).value();
  }
  KeyValue open(Connection& connection) const {
    BucketOptions options;
    options.name = bucket_name(stage);
    options.storage = Storage::memory;
    auto opened = KeyValue::open(connection, options);
    if (!opened) throw std::runtime_error(describe(opened.error()));
    return std::move(opened).value();
  }
};

// Well under the 2 s every call here may wait: a refusal comes within a round trip.
constexpr auto kPrompt = 500ms;

template <typename Call>
auto timed(Call call, std::chrono::steady_clock::duration& took) {
  auto start = std::chrono::steady_clock::now();
  auto result = call();
  took = std::chrono::steady_clock::now() - start;
  return result;
}

TEST(NetPermissions, TheGeneratedFilesAreTheirOwnersOnly) {
  SecuredStage stage("files");
  for (const char* name : {"files.accounts.conf", "files.director.creds", "files.viewer.creds",
                           "files.player-Otto.creds", "files.mind-otto.creds"}) {
    struct stat info {};
    ASSERT_EQ(stat((stage.folder / name).c_str(), &info), 0) << name;
    EXPECT_EQ(info.st_mode & 0777, 0600u) << name;
  }
  EXPECT_NE(stage.read("files.accounts.conf").find("$2b$"), std::string::npos);  // hashed
}

TEST(NetPermissions, AViewerReadsTheBucketButCannotPutAKey) {
  SecuredStage stage("viewing");
  Connection director = stage.connect("director");
  KeyValue made = stage.open(director);  // the bucket exists once a mind node has run
  ASSERT_TRUE(made.put("actor.Otto.property.mood", R"({"value":0.5})"));

  Connection viewer = stage.connect("viewer");
  KeyValue bucket = stage.open(viewer);
  auto read = bucket.get("actor.Otto.property.mood");
  ASSERT_TRUE(read) << describe(read.error());
  EXPECT_EQ(read->value, R"({"value":0.5})");
  testing::Collector<std::string> seen;
  auto watcher = bucket.watch(">", [&](WatchEvent event) {
    if (const Entry* entry = std::get_if<Entry>(&event)) seen.add(entry->key);
  });
  ASSERT_TRUE(watcher) << describe(watcher.error());
  EXPECT_TRUE(seen.wait_for(1, 3s));
  // A body node's watch begun again from a revision (an ordered consumer of the stream).
  WatchQueue resumed(4);
  auto from = bucket.watch_from(1, ">", resumed);
  ASSERT_TRUE(from) << describe(from.error());
  std::optional<WatchEvent> first;
  for (int i = 0; i < 3000 && !first; ++i) {
    first = resumed.pop();
    if (!first) std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(first && std::holds_alternative<Entry>(*first)) << "nothing came from revision 1";
  EXPECT_EQ(std::get<Entry>(*first).key, "actor.Otto.property.mood");

  std::chrono::steady_clock::duration took{};
  auto put = timed([&] { return bucket.put("actor.Otto.property.mood", "{}"); }, took);
  ASSERT_FALSE(put);
  EXPECT_EQ(put.error().kind, ErrorKind::not_permitted) << describe(put.error());
  EXPECT_NE(put.error().text.find("Permissions Violation"), std::string::npos);
  EXPECT_LT(took, kPrompt);
  auto created = timed([&] { return bucket.create("stage", "{}"); }, took);
  ASSERT_FALSE(created);
  EXPECT_EQ(created.error().kind, ErrorKind::not_permitted) << describe(created.error());
  EXPECT_LT(took, kPrompt);
  auto directed =
      timed([&] { return viewer.request("improv.viewing.direct", "Otto Nod", 2s); }, took);
  ASSERT_FALSE(directed);
  EXPECT_EQ(directed.error().kind, ErrorKind::not_permitted) << describe(directed.error());
  EXPECT_LT(took, kPrompt);
}

TEST(NetPermissions, AMindNodeOfOttoWritesOttosKeysNotAnotherActorsSelections) {
  SecuredStage stage("minding");
  Connection mind = stage.connect("mind-otto");
  KeyValue bucket = stage.open(mind);  // a mind node may create the bucket
  for (const char* key :
       {"stage", "scene", "actor.Otto.selection.Gestures", "actor.Otto.steering", "claim.Otto",
        "actor.Izzy.property.mood", "action.Nod.property.energy", "holder.hat"}) {
    auto put = bucket.put(key, "{}");
    EXPECT_TRUE(put) << key << ": " << describe(put.error());
  }
  for (const char* key :
       {"actor.Izzy.selection.Gestures", "actor.Izzy.script.BEHAVIOR", "claim.Izzy"}) {
    std::chrono::steady_clock::duration took{};
    auto put = timed([&] { return bucket.put(key, "{}"); }, took);
    ASSERT_FALSE(put) << key;
    EXPECT_EQ(put.error().kind, ErrorKind::not_permitted) << key << ": " << describe(put.error());
    EXPECT_LT(took, kPrompt) << key;
  }
}

// The director's node runs the minds; a body node with the viewer's credentials shows them; a
// player of Otto directs Otto, by the player's rules, and nobody else.
TEST(NetPermissions, APlayerOfOttoDirectsOttoOnlyAndABodyNodeRunsAsAViewer) {
  SecuredStage stage("played");
  Improv minds({"serve", kScene, "--no-page", "--seconds", "8", "--nats", stage.server.url(),
                "--stage", "played", "--creds", stage.creds("director")});
  Connection player = stage.connect("player-Otto");
  auto direct = [&](const std::string& subject, const std::string& line) -> Result<std::string> {
    // Until the node subscribes, nobody answers: ask again, for a bounded time.
    for (int attempt = 0;; ++attempt) {
      Result<std::string> reply = player.request(subject, line, 2s);
      if (reply || reply.error().kind != ErrorKind::no_responders || attempt == 100) return reply;
      std::this_thread::sleep_for(50ms);
    }
  };
  auto error_of = [](const Result<std::string>& reply) {
    if (!reply) return describe(reply.error());
    auto doc = nlohmann::json::parse(*reply, nullptr, false);
    return doc.is_object() && doc.contains("error") ? doc["error"].get<std::string>()
                                                    : std::string();
  };
  Result<std::string> waved = direct("improv.played.direct.Otto", "Otto \"Wave_left\"");
  ASSERT_TRUE(waved) << describe(waved.error());
  EXPECT_EQ(*waved, R"({"ok":true})");

  // Refused by the mind node, by the player's rules.
  const std::string cue =
      error_of(direct("improv.played.direct.Otto", "Otto cue { Izzy } to \"React To Joke\""));
  EXPECT_NE(cue.find("cues nobody"), std::string::npos) << cue;
  const std::string other = error_of(direct("improv.played.direct.Otto", "Izzy \"Nod\""));
  EXPECT_NE(other.find("Otto"), std::string::npos) << other;

  // Refused by the server, at once.
  for (const char* subject : {"improv.played.direct.Izzy", "improv.played.direct"}) {
    std::chrono::steady_clock::duration took{};
    auto refused = timed([&] { return player.request(subject, "Izzy \"Nod\"", 2s); }, took);
    ASSERT_FALSE(refused) << subject;
    EXPECT_EQ(refused.error().kind, ErrorKind::not_permitted)
        << subject << ": " << describe(refused.error());
    EXPECT_LT(took, kPrompt) << subject;
  }

  Improv bodies({"serve", kScene, "--no-page", "--seconds", "2", "--nats", stage.server.url(),
                 "--stage", "played", "--bodies", "--creds", stage.creds("viewer")});
  EXPECT_EQ(bodies.wait(15s), 0);
  EXPECT_EQ(minds.wait(15s), 0);
}

}  // namespace
}  // namespace improv::net
