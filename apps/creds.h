#pragma once
// `improv creds`: the NATS account of a stage and a credentials file for each of its users
// (docs/NETWORK.md, "Security"; docs/DEPLOY.md, "Credentials and TLS").

#include <string>
#include <vector>

namespace improv::apps {

struct CredsOptions {
  std::vector<std::string> files;  // the scene
  std::string stage;
  std::string out = ".";             // the folder the files go to (made, 0700, if missing)
  std::vector<std::string> players;  // actors to make a player's credential for
  std::vector<std::string> minds;    // NAME=ACTOR,ACTOR,...: a mind node's credential
  std::string domain;  // the JetStream domain of the bucket's server, for nodes across a leaf
  int max_errors = 20;
};

// Writes OUT/STAGE.accounts.conf (the account, for nats-server) and OUT/STAGE.ROLE.creds (one
// per user), each readable by its owner only (0600), with new passwords each time: 0, or 1 with
// the reason on standard error.
int creds(const CredsOptions& options);

}  // namespace improv::apps
