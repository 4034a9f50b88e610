#include "net/mind_node.h"

#include <boost/asio/steady_timer.hpp>
#include <nlohmann/json.hpp>

#include "base/overloaded.h"
#include "base/utf8.h"
#include "world/directives.h"
#include "world/trace.h"

namespace improv::net {
namespace {

std::string error_reply(std::string_view why) {
  return nlohmann::ordered_json{{"ok", false}, {"error", why}}.dump(
      -1, ' ', false, nlohmann::json::error_handler_t::replace);
}

const std::string kOk = R"({"ok":true})";
constexpr std::string_view kNoSuchActor =
    "no such actor: the subject is improv.<stage>.direct.<actor>";

// Why the bytes of a directive are not one, before it is compiled; "" when they may be.
std::string refusal_of(std::string_view text) {
  if (text.size() > MindNode::kMaxDirectiveBytes) return "a directive is at most 4096 bytes";
  if (utf8::find_invalid(text) != std::string_view::npos) return "a directive must be UTF-8 text";
  if (text.find_first_of(std::string_view("\n\r\0", 3)) != std::string_view::npos) {
    return "a directive is one line, without line breaks or NUL bytes";
  }
  return {};
}

}  // namespace

MindNode::MindNode(world::LiveStage& live, Connection& connection, KeyValue& bucket,
                   std::string stage, const Claims& claims)
    : live_(live), claims_(claims), name_(std::move(stage)), outbox_(connection, bucket) {
  dirty_.reserve(256);
  index_scene();
}

void MindNode::index_scene() {
  const lang::Scene& scene = live_.scene();
  keys_.emplace(live_.scene());
  keys_->set_node(claims_.node());
  groups_ = scene.groups.size();
  scripts_ = scene.scripts.size();
  const std::size_t actors = scene.actors.size();
  selection_dirty_.assign(actors * groups_, 0);
  script_dirty_.assign(actors * groups_, 0);
  steering_dirty_.assign(actors, 0);
  speech_dirty_.assign(actors, 0);
  speech_.assign(actors, {});
  finished_dirty_.assign(actors * scripts_, 0);
  finished_time_.assign(actors * scripts_, 0);
  holder_dirty_.assign(actors, 0);
  holder_time_.assign(actors, 0);
  dirty_.clear();
  property_index_.clear();
  properties_.clear();
  property_dirty_.clear();
}

void MindNode::index_subjects(const lang::Scene& scene) {
  subjects_of_ = &scene;
  event_subjects_.clear();
  cue_subjects_.clear();
  for (lang::Id a = 0; a < scene.actors.size(); ++a) {
    event_subjects_.push_back(events_subject(name_, scene.names.text(scene.actors[a].name)));
    cue_subjects_.push_back(cue_subject(name_, scene.names.text(scene.actors[a].name)));
  }
  event_subjects_.push_back(events_subject(name_, ""));
}

void MindNode::reloaded(const lang::Renaming& names) {
  (void)names;
  subjects_of_ = nullptr;
  // Between ticks (LiveStage::replace, replace_before): what the old stage changed has been
  // written by stepped() already.
  index_scene();
  rewrite();
}

Result<std::unique_ptr<MindNode>> MindNode::start(world::LiveStage& live, Connection& connection,
                                                  KeyValue& bucket, std::string stage,
                                                  const Claims& claims) {
  std::unique_ptr<MindNode> node(new MindNode(live, connection, bucket, std::move(stage), claims));
  MindNode* self = node.get();
  Result<Subscription> subscription =
      connection.subscribe(direct_subject(self->name_),
                           [self](Message message) { self->received(std::move(message), false); });
  if (!subscription) return subscription.error();
  node->directives_ = std::move(*subscription);
  subscription = connection.subscribe(direct_subject(self->name_) + ".*", [self](Message message) {
    self->received(std::move(message), true);
  });
  if (!subscription) return subscription.error();
  node->player_directives_ = std::move(*subscription);
  subscription = connection.subscribe("improv." + self->name_ + ".cue.*",
                                      [self](Message message) { self->cued(std::move(message)); });
  if (!subscription) return subscription.error();
  node->cues_ = std::move(*subscription);
  live.stage().observe(self);
  live.plug(self);
  return node;
}

MindNode::~MindNode() {
  directives_.unsubscribe();
  player_directives_.unsubscribe();
  cues_.unsubscribe();
}

void MindNode::cued(Message message) {
  const std::string_view subject = message.subject();
  const std::optional<std::string> name = decode_name(subject.substr(subject.rfind('.') + 1));
  if (!name || message.data().size() > kMaxDirectiveBytes) return;
  // The actor is found on the stage's thread: a live reload may replace the scene meanwhile.
  live_.post([this, name = *name, value = std::string(message.data())] {
    world::Stage& stage = live_.stage();
    const lang::Id actor = live_.scene().actor_named(name);
    if (actor == lang::kNoId || !stage.runs_mind(actor)) return;  // none, or another node's
    if (std::optional<world::RemoteCue> cue = keys_->decode_cue(actor, value)) {
      stage.cue_from_remote(*cue);
    }
  });
}

void MindNode::received(Message message, bool player) {
  if (message.reply().empty()) return;  // nobody to answer: docs/NETWORK.md ignores it
  auto request = std::make_shared<const Message>(std::move(message));
  std::string_view text = request->data();
  std::optional<std::string> name;  // on a player's subject: its actor's
  if (player) {
    const std::string_view subject = request->subject();
    name = decode_name(subject.substr(subject.rfind('.') + 1));
  }
  const std::string why = player && !name ? std::string(kNoSuchActor) : refusal_of(text);
  if (!why.empty()) {
    outbox_.send(Outbox::Reply{request, error_reply(why)});
    return;
  }
  // The player's actor is found on the stage's thread: a live reload may replace the scene.
  live_.post([this, request, player, name = name.value_or(""), line = std::string(text)] {
    const lang::Id actor = player ? live_.scene().actor_named(name) : lang::kNoId;
    if (player && actor == lang::kNoId) {
      outbox_.send(Outbox::Reply{request, error_reply(kNoSuchActor)});
      return;
    }
    bool unclaimed = false;
    std::optional<std::string> reply = direct(line, actor, unclaimed);
    if (!reply) return;
    if (!unclaimed) {
      outbox_.send(Outbox::Reply{request, std::move(*reply)});
      return;
    }
    // No node is known to run the actor's mind; but one that claimed it a moment ago, which
    // this node has not heard of yet, may: its answer should come first.
    auto timer = std::make_shared<boost::asio::steady_timer>(live_.io(), kUnclaimedReplyDelay);
    timer->async_wait([this, timer, request,
                       reply = std::move(*reply)](const boost::system::error_code& error) mutable {
      if (!error) outbox_.send(Outbox::Reply{request, std::move(reply)});
    });
  });
}

std::optional<std::string> MindNode::direct(const std::string& text, lang::Id player,
                                            bool& unclaimed) {
  SourceSet sources;  // this directive's only
  Diagnostics diagnostics;
  world::Stage& stage = live_.stage();
  std::optional<world::Directive> directive =
      live_.directives().compile(text, stage.time(), sources, diagnostics);
  if (!directive || diagnostics.has_errors()) {
    std::string rendered = diagnostics.render(sources, {.max_per_file = 3, .more_hint = {}});
    return error_reply(rendered.empty() ? "not a directive" : rendered);
  }
  if (!stage.runs_mind(directive->actor)) {
    live_.directives().withdraw();
    if (claims_.elsewhere(directive->actor)) return std::nullopt;  // that node answers
    unclaimed = true;
    return error_reply("no node runs that actor's mind");
  }
  if (player != lang::kNoId) {
    if (std::string why = world::player_refusal(live_.scene(), player, *directive); !why.empty()) {
      live_.directives().withdraw();
      return error_reply(why);
    }
  }
  stage.direct(std::move(*directive));
  return kOk;
}

void MindNode::on_event(const world::Stage& stage, const mind::Event& event) {
  // A reloaded stage tells its first events (Stage::take_over) before this hears of the reload.
  if (&stage.scene() != subjects_of_) index_subjects(stage.scene());
  const bool none = event.actor == lang::kNoId;
  if (!none && !stage.runs_mind(event.actor)) return;  // another node's mind: it tells
  batch_.push_back(Outbox::Publish{event_subjects_[none ? event_subjects_.size() - 1 : event.actor],
                                   world::Trace::line(stage, event)});
}

void MindNode::mark(Kind kind, std::uint32_t index, std::vector<std::uint8_t>& flags) {
  if (flags[index]) return;
  flags[index] = 1;
  dirty_.push_back({kind, index});
}

void MindNode::mark_property(const mind::PropertyKey& key) {
  auto [at, fresh] =
      property_index_.try_emplace(key, static_cast<std::uint32_t>(properties_.size()));
  if (fresh) {
    properties_.push_back(key);
    property_dirty_.push_back(0);
  }
  mark(Kind::property, at->second, property_dirty_);
}

void MindNode::publish_scene_properties() {
  const lang::Scene& scene = live_.scene();
  auto mark_all = [&](lang::ObjectKind kind, lang::Id id,
                      const std::vector<lang::PropertyInit>& inits) {
    for (const lang::PropertyInit& init : inits) {
      mark_property({{kind, id}, init.name, init.argument.value_or(lang::ObjectRef{})});
    }
  };
  for (lang::Id a = 0; a < scene.actors.size(); ++a) {
    if (live_.stage().runs_mind(a))
      mark_all(lang::ObjectKind::actor, a, scene.actors[a].properties);
  }
  for (lang::Id i = 0; i < scene.actions.size(); ++i) {
    mark_all(lang::ObjectKind::action, i, scene.actions[i].properties);
  }
  for (lang::Id i = 0; i < scene.scripts.size(); ++i) {
    mark_all(lang::ObjectKind::script, i, scene.scripts[i].properties);
  }
}

void MindNode::rewrite() {
  const lang::Scene& scene = live_.scene();
  for (lang::Id a = 0; a < scene.actors.size(); ++a) {
    if (!live_.stage().runs_mind(a)) continue;
    for (lang::Id g : scene.actors[a].groups) {
      const auto index = static_cast<std::uint32_t>(a * groups_ + g);
      if (scene.groups[g].kind == lang::GroupKind::actions) {
        mark(Kind::selection, index, selection_dirty_);
      } else {
        mark(Kind::script, index, script_dirty_);
      }
    }
    mark(Kind::steering, a, steering_dirty_);
    if (speech_[a].mouth) mark(Kind::speech, a, speech_dirty_);
  }
  for (std::uint32_t i = 0; i < properties_.size(); ++i) mark(Kind::property, i, property_dirty_);
  publish_scene_properties();
}

void MindNode::on_step(const world::Stage& stage) {
  if (&stage.scene() != subjects_of_) index_subjects(stage.scene());
  for (const world::RemoteCue& cue : stage.remote_cues()) {
    batch_.push_back(Outbox::Publish{cue_subjects_[cue.actor], keys_->cue_value(cue)});
  }
  for (const world::Change& change : stage.committed()) {
    std::visit(Overloaded{
                   [&](const world::PropertyChange& c) {
                     if (c.by == lang::kNoId || !stage.runs_mind(c.by))
                       return;  // lang::kNoId: a remote change
                     mark_property(c.key);
                   },
                   [&](const world::ScriptChange& c) {
                     if (stage.runs_mind(c.actor)) {
                       mark(Kind::script, static_cast<std::uint32_t>(c.actor * groups_ + c.group),
                            script_dirty_);
                     }
                   },
                   [&](const world::SelectionChange& c) {
                     if (stage.runs_mind(c.actor)) {
                       mark(Kind::selection,
                            static_cast<std::uint32_t>(c.actor * groups_ + c.group),
                            selection_dirty_);
                     }
                   },
                   [&](const world::FinishedChange& c) {
                     if (!stage.runs_mind(c.actor)) return;
                     const auto index = static_cast<std::uint32_t>(c.actor * scripts_ + c.script);
                     finished_time_[index] = stage.time();
                     mark(Kind::finished, index, finished_dirty_);
                   },
                   [&](const world::SteeringChange& c) {
                     if (stage.runs_mind(c.actor)) mark(Kind::steering, c.actor, steering_dirty_);
                   },
                   [&](const world::SpeechChange& c) {
                     if (!stage.runs_mind(c.actor)) return;
                     speech_[c.actor] = c;
                     mark(Kind::speech, c.actor, speech_dirty_);
                   },
                   // A take granted or a drop here; a holder change from elsewhere (by kNoId),
                   // or a network arbiter's answer, is written by whoever settled it.
                   [&](const world::HolderChange& c) {
                     if (c.by == lang::kNoId || !stage.runs_mind(c.by)) return;
                     holder_time_[c.prop] = c.time;
                     mark(Kind::holder, c.prop, holder_dirty_);
                   },
               },
               change);
  }
}

void MindNode::stepped() {
  const world::Stage& stage = live_.stage();
  const world::Blackboard& board = stage.blackboard();
  for (const Dirty& d : dirty_) {
    // The actor of a selection, script, steering or finished script (not of a property).
    auto actor_of = [&](std::size_t per_actor) {
      return static_cast<lang::Id>(d.index / per_actor);
    };
    switch (d.kind) {
      case Kind::selection: {
        const lang::Id actor = actor_of(groups_), group = static_cast<lang::Id>(d.index % groups_);
        selection_dirty_[d.index] = 0;
        batch_.push_back(Outbox::Put{keys_->selection_key(actor, group),
                                     keys_->selection_value(board.selection(actor, group),
                                                            stage.instance_of(actor, group))});
        break;
      }
      case Kind::script: {
        const lang::Id actor = actor_of(groups_), group = static_cast<lang::Id>(d.index % groups_);
        script_dirty_[d.index] = 0;
        batch_.push_back(Outbox::Put{keys_->script_key(actor, group),
                                     keys_->script_value(board.running_script(actor, group))});
        break;
      }
      case Kind::speech: {
        speech_dirty_[d.index] = 0;
        batch_.push_back(Outbox::Put{keys_->speech_key(static_cast<lang::Id>(d.index)),
                                     keys_->speech_value(speech_[d.index])});
        break;
      }
      case Kind::steering: {
        const lang::Id actor = actor_of(1);
        steering_dirty_[d.index] = 0;
        batch_.push_back(
            Outbox::Put{keys_->steering_key(actor), keys_->steering_value(board.steering(actor))});
        break;
      }
      case Kind::finished: {
        const lang::Id actor = actor_of(scripts_),
                       script = static_cast<lang::Id>(d.index % scripts_);
        finished_dirty_[d.index] = 0;
        batch_.push_back(Outbox::Put{keys_->finished_key(actor, script),
                                     keys_->finished_value(finished_time_[d.index])});
        break;
      }
      case Kind::holder: {
        holder_dirty_[d.index] = 0;
        batch_.push_back(
            Outbox::Put{keys_->holder_key(d.index),
                        keys_->holder_value(board.holder(d.index), holder_time_[d.index])});
        break;
      }
      case Kind::property: {
        property_dirty_[d.index] = 0;
        const mind::PropertyKey& key = properties_[d.index];
        batch_.push_back(
            Outbox::Put{keys_->property_key(key), keys_->property_value(board.property(key))});
        break;
      }
    }
  }
  dirty_.clear();
  outbox_.send(batch_);
}

void MindNode::stopping() {
  stepped();  // what the last steps changed
  directives_.unsubscribe();
  player_directives_.unsubscribe();
  cues_.unsubscribe();
}

}  // namespace improv::net
