#pragma once
// Who may do what on a stage on NATS (docs/NETWORK.md, "Security"): the users of a stage's
// account, each with the subjects its role may publish and subscribe to, and the texts `improv
// creds` writes — the account for nats-server's configuration and one credentials file per user.
// The roles are docs/PROTOCOL.md's ("Roles"), enforced by the server: a director directs every
// actor and may run every mind; a viewer (and a body node) only reads; a player directs one
// actor; a mind node writes the keys of the actors whose minds it runs.
//
// Pure: it knows nothing of NATS itself, draws no random numbers and hashes nothing (the command
// does), so it is tested without a server.

#include <string>
#include <string_view>
#include <vector>

#include "net/connect_options.h"
#include "net/status.h"

namespace improv::net {

enum class Role { director, viewer, player, mind };

// A mind node's credential: `name` (1 to 64 of A-Z a-z 0-9 _ -) runs the minds of `actors`.
struct MindGrant {
  std::string name;
  std::vector<std::string> actors;  // plain names, as the scene spells them
};

// The credentials to make besides the director's and the viewer's.
struct Grants {
  std::vector<std::string> players;  // one player's credential per actor (plain names)
  std::vector<MindGrant> minds;
  // The JetStream domain of the server that holds the bucket, for clients that reach it across
  // a leaf link (`improv serve --nats-domain`): every JetStream and key-value subject is also
  // granted as that domain's (`$JS.<domain>.API.…`). "" for none.
  std::string domain;
};

struct StageUser {
  Role role = Role::viewer;
  // "director", "viewer", "player-<encoded actor>", "mind-<name>": the credentials file's name.
  std::string role_name;
  std::string user;                 // the NATS user: "<stage>.<role_name>"
  std::vector<std::string> actors;  // the player's actor, the mind's actors (plain names)
  // The subjects (wildcards `*` and `>`) the server lets it publish and subscribe to.
  std::vector<std::string> publish, subscribe;
  bool allow_responses = false;  // may answer requests it received (the minds' replies)
};

// The account of stage `stage`: improv_<stage>.
std::string account_name(std::string_view stage);

// Every user of `stage`, whose scene has `actors` (plain names): the director, the viewer, a
// player per grant, a mind per grant, in that order. An error when the stage's name is not
// valid, a grant names an actor the scene lacks or a mind's name is not a token, or a credential
// is asked for twice.
Result<std::vector<StageUser>> stage_users(std::string_view stage,
                                           const std::vector<std::string>& actors,
                                           const Grants& grants);

// The stage's account for nats-server's configuration, to be included in its `accounts` block:
// `improv_<stage> { jetstream: enabled, users: [...] }`, user i with `password_hashes[i]` (a
// bcrypt hash, `$2b$…`, or any password nats-server takes).
std::string account_config(std::string_view stage, const std::vector<StageUser>& users,
                           const std::vector<std::string>& password_hashes);

// The credentials file of `user`: comment lines (#), then `user: NAME` and `password: WORDS`.
std::string credentials_text(std::string_view stage, const StageUser& user,
                             std::string_view password);
// The user and password of a credentials file's text; invalid when either is missing.
Result<UserPassword> parse_credentials(std::string_view text);

}  // namespace improv::net
