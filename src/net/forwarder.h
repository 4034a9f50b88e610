#pragma once
// Directives a node's page gives to actors whose minds run on other nodes (docs/NETWORK.md,
// "Nodes"): sent on as NATS requests to improv.<stage>.direct (a director's) or
// improv.<stage>.direct.<A> (a player's), so that the page of any node directs every actor. A
// refusal comes back to the stage as a warning about the actor, which the page shows.
//
// Threads. forward() (the stage's thread) hands the line over; a Worker makes the request, a round
// trip, and posts a refusal back to the stage's thread. Bounded: past kMaxWaiting lines waiting,
// more are refused at once.

#include <atomic>
#include <memory>
#include <string>

#include "net/connection.h"
#include "net/worker.h"
#include "world/directives.h"
#include "world/live_stage.h"

namespace improv::net {

class Forwarder final : public world::DirectiveForwarder, public world::LiveStage::Adapter {
 public:
  static constexpr std::size_t kMaxWaiting = 256;

  // Forwards the directives of `live` (its DirectiveCompiler's) on `connection` to stage
  // `stage`; both must outlive it.
  Forwarder(world::LiveStage& live, Connection& connection, std::string stage);
  ~Forwarder() override;

  // --- world::DirectiveForwarder (the stage's thread)
  void forward(const std::string& line, lang::Id actor, bool player) override;
  // --- world::LiveStage::Adapter (the stage's thread)
  void stepped() override {}
  void stopping() override { posting_ = false; }

 private:
  // The worker's: the request of `line` on `subject`, and a refusal posted back.
  void send(const std::string& subject, const std::string& line, lang::Id actor);
  void refused(lang::Id actor, std::string why);  // the stage's thread

  world::LiveStage& live_;
  Connection& connection_;
  std::string stage_;
  std::atomic<bool> posting_{true};  // false once the stage stops
  std::unique_ptr<Worker> worker_ = std::make_unique<Worker>(kMaxWaiting);  // last: goes first
};

}  // namespace improv::net
