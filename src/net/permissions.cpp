#include "net/permissions.h"

#include <algorithm>
#include <set>

#include "net/stage_keys.h"

namespace improv::net {
namespace {

// What every role may do: read the bucket (bind to it, get a key, watch it) and hear the
// events. The least nats.c 3.4.1 needs, found against nats-server 2.9 (docs/NETWORK.md,
// "Security"): binding asks STREAM.INFO; a get is a DIRECT.GET (STREAM.MSG.GET for a bucket
// without direct gets, and for a create's look at a deleted key); a watch looks the stream up
// by subject (STREAM.NAMES), creates an ordered consumer (CONSUMER.CREATE; newer clients use
// the form with the consumer's name and filter after it) that delivers to an inbox, answers its
// flow control ($JS.FC) and deletes it when it stops. JetStream's answers and the watch's
// deliveries come to the client's inboxes.
void add_reader(StageUser& user, std::string_view stage) {
  const std::string stream = "KV_" + bucket_name(stage);
  const std::string api = "$JS.API.";
  user.publish.insert(user.publish.end(), {
                                              api + "STREAM.INFO." + stream,
                                              api + "STREAM.NAMES",
                                              api + "STREAM.MSG.GET." + stream,
                                              api + "DIRECT.GET." + stream + ".>",
                                              api + "CONSUMER.CREATE." + stream,
                                              api + "CONSUMER.CREATE." + stream + ".>",
                                              api + "CONSUMER.DELETE." + stream + ".*",
                                              "$JS.FC." + stream + ".>",
                                          });
  user.subscribe.insert(user.subscribe.end(),
                        {"_INBOX.>", "improv." + std::string(stage) + ".events.>"});
}

// What a node that runs minds may do besides reading: create the bucket, fix the stage, write
// the keys of `actors` (all of them: `everyone`) and its lease, write every property (the
// blackboard is shared: one actor's mind may set another's property), say who holds a prop,
// publish events, and hear directives (it answers those of the minds it runs).
void add_mind(StageUser& user, std::string_view stage, const std::vector<std::string>& actors,
              bool everyone) {
  const std::string bucket = "$KV." + bucket_name(stage) + ".";
  user.publish.push_back("$JS.API.STREAM.CREATE.KV_" + bucket_name(stage));
  user.publish.push_back("improv." + std::string(stage) + ".events.>");
  // Cues between minds on different nodes.
  user.publish.push_back("improv." + std::string(stage) + ".cue.*");
  user.subscribe.push_back("improv." + std::string(stage) + ".cue.*");
  // A node hears every actor's directives, and answers those of the minds it runs.
  user.subscribe.push_back(direct_subject(stage));
  user.subscribe.push_back(direct_subject(stage) + ".*");
  if (everyone) {
    user.publish.push_back(bucket + ">");
  } else {
    user.publish.push_back(bucket + "stage");
    user.publish.push_back(bucket + "scene");   // the files of a live reload
    user.publish.push_back(bucket + "node.*");  // its lease (docs/NETWORK.md, "Nodes")
    for (const std::string& actor : actors) {
      user.publish.push_back(bucket + "actor." + encode_name(actor) + ".>");
      user.publish.push_back(bucket + "claim." + encode_name(actor));
    }
    for (const char* kind : {"actor", "action", "script", "place"}) {
      user.publish.push_back(bucket + kind + ".*.property.>");
    }
    user.publish.push_back(bucket + "holder.>");
  }
  user.allow_responses = true;
}

bool valid_token(std::string_view name) { return valid_stage_name(name); }

// The subjects a client of domain `domain` sends JetStream's requests and key-value writes to,
// besides the server's own: `$JS.API.X` as `$JS.<domain>.API.X`, `$KV.X` as
// `$JS.<domain>.API.$KV.X` (nats.c's prefix for a bucket's writes in another domain).
void add_domain(StageUser& user, std::string_view domain) {
  const std::string prefix = "$JS." + std::string(domain) + ".API.";
  std::vector<std::string> also;
  for (const std::string& subject : user.publish) {
    if (subject.starts_with("$JS.API.")) also.push_back(prefix + subject.substr(8));
    if (subject.starts_with("$KV.")) also.push_back(prefix + subject);
  }
  user.publish.insert(user.publish.end(), also.begin(), also.end());
}

// `text` as a quoted string of nats-server's configuration (its escapes are JSON's).
std::string quoted(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string list(const std::vector<std::string>& subjects) {
  std::string out = "[";
  for (std::size_t i = 0; i < subjects.size(); ++i) {
    out += (i == 0 ? "" : ", ") + quoted(subjects[i]);
  }
  return out + "]";
}

}  // namespace

std::string account_name(std::string_view stage) { return bucket_name(stage); }

Result<std::vector<StageUser>> stage_users(std::string_view stage,
                                           const std::vector<std::string>& actors,
                                           const Grants& grants) {
  if (!valid_stage_name(stage)) {
    return Error{ErrorKind::invalid, 0,
                 "\"" + std::string(stage) + "\": a stage's name is 1 to 64 of A-Z a-z 0-9 _ -"};
  }
  auto known = [&](const std::string& actor) {
    return std::find(actors.begin(), actors.end(), actor) != actors.end();
  };
  std::vector<StageUser> users;
  std::set<std::string> made;
  auto add = [&](Role role, std::string role_name,
                 std::vector<std::string> of) -> Result<StageUser*> {
    if (!made.insert(role_name).second) {
      return Error{ErrorKind::invalid, 0, "the credential " + role_name + " is asked for twice"};
    }
    StageUser& user = users.emplace_back();
    user.role = role;
    user.user = std::string(stage) + "." + role_name;
    user.role_name = std::move(role_name);
    user.actors = std::move(of);
    add_reader(user, stage);
    return &user;
  };
  add_mind(**add(Role::director, "director", {}), stage, {}, true);
  users.back().publish.push_back(direct_subject(stage));
  users.back().publish.push_back(direct_subject(stage) + ".*");
  (void)add(Role::viewer, "viewer", {});
  for (const std::string& actor : grants.players) {
    if (!known(actor)) {
      return Error{ErrorKind::invalid, 0,
                   "--player \"" + actor + "\": the scene has no such actor"};
    }
    auto user = add(Role::player, "player-" + encode_name(actor), {actor});
    if (!user) return user.error();
    (*user)->publish.push_back(direct_subject(stage, actor));
  }
  for (const MindGrant& mind : grants.minds) {
    if (!valid_token(mind.name)) {
      return Error{ErrorKind::invalid, 0,
                   "--mind-node \"" + mind.name + "\": a mind node's name is 1 to 64 of A-Z a-z " +
                       "0-9 _ -"};
    }
    if (mind.actors.empty()) {
      return Error{ErrorKind::invalid, 0, "--mind-node " + mind.name + ": runs no actor's mind"};
    }
    for (const std::string& actor : mind.actors) {
      if (!known(actor)) {
        return Error{ErrorKind::invalid, 0,
                     "--mind-node " + mind.name + ": the scene has no actor \"" + actor + "\""};
      }
    }
    auto user = add(Role::mind, "mind-" + mind.name, mind.actors);
    if (!user) return user.error();
    add_mind(**user, stage, mind.actors, false);
  }
  if (!grants.domain.empty()) {
    if (!valid_token(grants.domain)) {
      return Error{ErrorKind::invalid, 0,
                   "--nats-domain \"" + grants.domain +
                       "\": a JetStream domain is 1 to 64 of A-Z a-z 0-9 _ -"};
    }
    for (StageUser& user : users) add_domain(user, grants.domain);
  }
  return users;
}

std::string account_config(std::string_view stage, const std::vector<StageUser>& users,
                           const std::vector<std::string>& password_hashes) {
  std::string out =
      "# The account of the Improv stage " + std::string(stage) +
      ", written by `improv creds` (docs/NETWORK.md, \"Security\").\n"
      "# Include it in the server's accounts block: accounts { include \"" +
      std::string(stage) +
      ".accounts.conf\" }\n"
      "# The passwords are bcrypt hashes; each user's password is in its credentials file.\n" +
      account_name(stage) + " {\n  jetstream: enabled\n  users: [\n";
  for (std::size_t i = 0; i < users.size(); ++i) {
    const StageUser& user = users[i];
    out += "    # " + user.role_name + "\n";
    out += "    { user: " + quoted(user.user) + ", password: " + quoted(password_hashes[i]) +
           ",\n      permissions: {\n";
    out += "        publish: { allow: " + list(user.publish) + " }\n";
    out += "        subscribe: { allow: " + list(user.subscribe) + " }\n";
    if (user.allow_responses) out += "        allow_responses: true\n";
    out += "      } }\n";
  }
  return out + "  ]\n}\n";
}

std::string credentials_text(std::string_view stage, const StageUser& user,
                             std::string_view password) {
  return "# Improv credentials: " + user.role_name + " of the stage " + std::string(stage) +
         " (docs/NETWORK.md, \"Security\").\n"
         "# Whoever holds this file may do what the role allows: keep it to yourself.\n"
         "user: " +
         user.user + "\npassword: " + std::string(password) + "\n";
}

Result<UserPassword> parse_credentials(std::string_view text) {
  UserPassword out;
  bool user = false, password = false;
  while (!text.empty()) {
    std::size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line.front() == '#') continue;
    auto field = [&](std::string_view name, std::string& into, bool& seen) {
      if (line.substr(0, name.size()) != name) return false;
      std::string_view value = line.substr(name.size());
      while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
      into = std::string(value);
      seen = !into.empty();
      return true;
    };
    if (!field("user:", out.user, user) && !field("password:", out.password, password)) {
      return Error{ErrorKind::invalid, 0,
                   "not a credentials file of `improv creds`: a line is not `user: NAME` or "
                   "`password: WORDS`"};
    }
  }
  if (!user || !password) {
    return Error{ErrorKind::invalid, 0,
                 "not a credentials file of `improv creds`: it needs `user:` and `password:`"};
  }
  return out;
}

}  // namespace improv::net
