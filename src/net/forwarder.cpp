#include "net/forwarder.h"

#include <nlohmann/json.hpp>

#include "net/stage_keys.h"

namespace improv::net {

Forwarder::Forwarder(world::LiveStage& live, Connection& connection, std::string stage)
    : live_(live), connection_(connection), stage_(std::move(stage)) {
  live.directives().forward_with(this);
  live.plug(this);
  thread_ = std::thread([this] { run(); });
}

Forwarder::~Forwarder() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
  live_.directives().forward_with(nullptr);
}

void Forwarder::forward(const std::string& line, lang::Id actor, bool player) {
  const lang::Scene& scene = live_.scene();
  std::string subject = player ? direct_subject(stage_, scene.names.text(scene.actors[actor].name))
                               : direct_subject(stage_);
  {
    std::lock_guard lock(mutex_);
    if (waiting_.size() < kMaxWaiting) {
      waiting_.push_back({std::move(subject), line, actor});
      wake_.notify_one();
      return;
    }
  }
  refused(actor, "too many directives wait for other nodes");
}

void Forwarder::stopping() {
  std::lock_guard lock(mutex_);
  posting_ = false;
}

void Forwarder::refused(lang::Id actor, std::string why) {
  live_.stage().emit({actor, mind::Event::Warning{"a directive sent to the node that runs this "
                                                  "actor's mind was refused: " +
                                                  std::move(why)}});
}

void Forwarder::run() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return stopping_ || !waiting_.empty(); });
    if (stopping_) return;
    Line line = std::move(waiting_.front());
    waiting_.pop_front();
    lock.unlock();
    std::string why;
    Result<std::string> reply =
        connection_.request(line.subject, line.text, std::chrono::milliseconds(3000));
    if (!reply) {
      why = describe(reply.error());
    } else {
      const nlohmann::json doc = nlohmann::json::parse(*reply, nullptr, false);
      if (doc.is_object() && doc.contains("error") && doc["error"].is_string()) {
        why = doc["error"].get<std::string>();
      }
    }
    lock.lock();
    if (!why.empty() && posting_) {
      live_.post([this, actor = line.actor, why = std::move(why)]() mutable {
        refused(actor, std::move(why));
      });
    }
  }
}

}  // namespace improv::net
