#include "net/body_node.h"

#include "base/overloaded.h"
#include "net/stage_record.h"

namespace improv::net {

BodyNode::BodyNode(world::LiveStage& live) : live_(live), keys_(live.scene()), queue_(4096) {}

Result<std::unique_ptr<BodyNode>> BodyNode::start(world::LiveStage& live, KeyValue& bucket) {
  std::unique_ptr<BodyNode> node(new BodyNode(live));
  Result<std::unique_ptr<Watcher>> watcher = bucket.watch(">", node->queue_);
  if (!watcher) return watcher.error();
  node->watcher_ = std::move(*watcher);
  live.plug(node.get());
  return node;
}

BodyNode::~BodyNode() = default;

void BodyNode::stepped() {
  world::Stage& stage = live_.stage();
  while (std::optional<WatchEvent> event = queue_.pop()) {
    std::visit(
        Overloaded{
            [&](Entry& entry) {
              if (entry.operation != Operation::put || entry.key == kStageKey) return;
              if (std::optional<world::Change> change = keys_.decode(entry.key, entry.value)) {
                stage.apply_remote(*change);
                ++applied_;
              } else {
                ++unreadable_;
              }
            },
            [&](InitialValuesDone&) { caught_up_ = true; },
            [&](WatchEnded& end) { ended_ = end.error; },
        },
        *event);
  }
}

void BodyNode::stopping() { watcher_.reset(); }

}  // namespace improv::net
