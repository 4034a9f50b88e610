#include "net/forwarder.h"

#include <nlohmann/json.hpp>

#include "net/stage_keys.h"

namespace improv::net {

Forwarder::Forwarder(world::LiveStage& live, Connection& connection, std::string stage)
    : live_(live), connection_(connection), stage_(std::move(stage)) {
  live.directives().forward_with(this);
  live.plug(this);
}

Forwarder::~Forwarder() {
  worker_.reset();  // no request is under way from here on
  live_.directives().forward_with(nullptr);
}

void Forwarder::forward(const std::string& line, lang::Id actor, bool player) {
  const lang::Scene& scene = live_.scene();
  std::string subject = player ? direct_subject(stage_, scene.names.text(scene.actors[actor].name))
                               : direct_subject(stage_);
  if (!worker_->submit(
          [this, subject = std::move(subject), line, actor] { send(subject, line, actor); })) {
    refused(actor, "too many directives wait for other nodes");
  }
}

void Forwarder::refused(lang::Id actor, std::string why) {
  live_.stage().emit({actor, mind::Event::Warning{"a directive sent to the node that runs this "
                                                  "actor's mind was refused: " +
                                                  std::move(why)}});
}

void Forwarder::send(const std::string& subject, const std::string& line, lang::Id actor) {
  std::string why;
  Result<std::string> reply = connection_.request(subject, line, std::chrono::milliseconds(3000));
  if (!reply) {
    why = describe(reply.error());
  } else {
    const nlohmann::json doc = nlohmann::json::parse(*reply, nullptr, false);
    if (doc.is_object() && doc.contains("error") && doc["error"].is_string()) {
      why = doc["error"].get<std::string>();
    }
  }
  if (!why.empty() && posting_) {
    live_.post([this, actor, why = std::move(why)]() mutable { refused(actor, std::move(why)); });
  }
}

}  // namespace improv::net
