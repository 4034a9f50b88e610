#include "world/stage.h"

#include <fmt/format.h>
#include <improv/extensions.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "anim/locomotion.h"
#include "base/overloaded.h"
#include "base/random.h"

namespace improv::world {
namespace {

constexpr double kTimeEpsilon = 1e-9;
// Cues may cue again; past this depth in one step they stop, so no scene can recurse forever.
constexpr int kMaxCueDepth = 16;

struct PropertyContext {
  const Stage* stage;
  Id actor;
};

double read_property(void* context, const lang::PropertyRef& ref) {
  auto* c = static_cast<PropertyContext*>(context);
  lang::ObjectRef owner;
  switch (ref.owner.kind) {
    case lang::SubjectKind::me:
      owner = {lang::ObjectKind::actor, c->actor};
      break;
    case lang::SubjectKind::player:
      if (c->stage->player() != kNoId) owner = {lang::ObjectKind::actor, c->stage->player()};
      break;
    case lang::SubjectKind::object:
      owner = ref.owner.object;
      break;
    default:
      break;
  }
  if (owner.kind == lang::ObjectKind::none) return 0;
  return c->stage->property({owner, ref.name, {}}, kNoId).as_number();  // bodies: committed
}

}  // namespace

std::uint64_t actor_seed(std::uint64_t stage_seed, std::string_view actor_name) {
  return mix_seed(mix_seed(stage_seed) ^ hash_name(actor_name));
}

Stage::Stage(const lang::Scene& scene, StageOptions options)
    : Environment(scene),
      scene_(scene),
      rate_(options.rate > 0 ? options.rate : 60),
      extensions_(options.extensions),
      blackboard_(scene),
      bodies_(scene.actors.size()),
      done_(scene.actors.size() * scene.actions.size(), false),
      script_done_(scene.actors.size() * scene.scripts.size(), false),
      steering_(scene.actors.size()),
      done_seen_(scene.actors.size(), 0),
      mind_here_(scene.actors.size(), 1),
      begun_(scene.actors.size() * scene.groups.size(), 0),
      dropped_(scene.actors.size(), 0) {
  for (Id a = 0; a < options.minds_here.size() && a < scene.actors.size(); ++a) {
    mind_here_[a] = options.minds_here[a] ? 1 : 0;
  }
  table_ = blackboard_.table();
  wrote_ = blackboard_.wrote_flags();
  steering_speed_ = scene.names.find("steering speed");
  steering_turn_ = scene.names.find("steering turn");
  voice_ = scene.names.find("voice");
  voice_pitch_ = scene.names.find("pitch");
  voice_rate_ = scene.names.find("rate");
  for (const lang::Action& action : scene.actions) {
    can_end_.push_back(action.lasts >= 0 || action.moves_to.has_value() ||
                       action.turns_toward.has_value());
  }
  minds_.reserve(scene.actors.size());
  std::map<std::pair<Id, std::vector<Id>>, const anim::Body*> likes;  // by model and groups
  for (Id a = 0; a < scene.actors.size(); ++a) {
    cast_.push_back(a);
    std::uint64_t seed = actor_seed(options.seed, scene.names.text(scene.actors[a].name));
    minds_.emplace_back(scene, a, seed);
    locations_.push_back(scene.actors[a].position);
    if (options.bodies && scene.actors[a].model != kNoId) {
      // The last body of the same model and groups shares its read-only data with this one.
      const anim::Body*& like = likes[{scene.actors[a].model, scene.actors[a].groups}];
      bodies_[a] = std::make_unique<anim::Body>(scene, a, seed, like);
      like = bodies_[a].get();
    }
  }
}

Stage::~Stage() = default;

void Stage::direct(Directive directive) {
  auto at = std::upper_bound(directives_.begin(), directives_.end(), directive.time,
                             [](double t, const Directive& d) { return t < d.time; });
  directives_.insert(at, std::move(directive));
}

void Stage::start_at(std::uint64_t step) {
  steps_ = step;
  time_ = static_cast<double>(step) / rate_;
  start();
}

void Stage::start() {
  started_ = true;
  // Every body starts in the rest action of each of its groups.
  for (Id a = 0; a < scene_.actors.size(); ++a) {
    if (!bodies_[a]) continue;
    for (Id g : scene_.actors[a].groups) {
      const anim::SelectionEvent& rest = blackboard_.selection(a, g);
      if (scene_.groups[g].kind == lang::GroupKind::actions && rest.action != kNoId) {
        bodies_[a]->apply(rest);
      }
    }
  }
  for (Id a = 0; a < minds_.size(); ++a) {
    if (mind_here_[a]) minds_[a].start_groups(*this);
  }
  for (Id a = 0; a < minds_.size(); ++a) {
    if (mind_here_[a]) minds_[a].start_with(*this);
  }
  apply_remote_changes();
  apply_directives();
  step_bodies();
}

void Stage::step() {
  if (!started_) start();
  ++steps_;
  time_ = static_cast<double>(steps_) / rate_;
  cues_out_.clear();
  hear_speech();
  apply_remote_changes();
  for (const RemoteCue& c : cues_in_) {
    if (mind_here_[c.actor]) cue(c.actor, c.what, c.it, c.by);
  }
  cues_in_.clear();
  apply_directives();
  for (Id a = 0; a < minds_.size(); ++a) {
    if (mind_here_[a]) minds_[a].step(*this);
  }
  step_bodies();
}

void Stage::take_over(Stage& old, const lang::Renaming& names) {
  started_ = true;
  steps_ = old.steps_;
  time_ = old.time_;
  observers_ = std::move(old.observers_);
  old.observers_.clear();
  arbiter_ = old.arbiter_;
  // What the speaker says for the old stage is heard here (a removed actor's too: every ask is
  // collected once).
  speaker_ = old.speaker_;
  for (const Asked& asked : old.speaking_) {
    speaking_.push_back({names.actor(asked.actor), asked.where});
  }
  emit({kNoId, mind::Event::SceneReload{names.added(), names.removed(), names.changed()}});
  if (!old.directives_.empty()) {
    emit({kNoId, mind::Event::Warning{fmt::format(
                     "the scene was reloaded: {} directive{} still to come were dropped",
                     old.directives_.size(), old.directives_.size() == 1 ? "" : "s")}});
  }
  blackboard_.carry_over(old.blackboard_, names);
  const lang::Scene& was = names.from();
  const std::size_t actions = scene_.actions.size(), scripts = scene_.scripts.size();
  const std::size_t groups = scene_.groups.size();
  std::vector<Id> before(scene_.actors.size(), kNoId);  // [actor]: its id in old's scene
  for (Id a = 0; a < was.actors.size(); ++a) {
    const Id actor = names.actor(a);
    if (actor == kNoId) continue;
    before[actor] = a;
    mind_here_[actor] = old.mind_here_[a];
    locations_[actor] = old.locations_[a];
    steering_[actor] = old.steering_[a];
    for (Id x = 0; x < was.actions.size(); ++x) {
      if (const Id action = names.action(x); action != kNoId) {
        done_[actor * actions + action] = old.done_[a * was.actions.size() + x];
      }
    }
    for (Id x = 0; x < was.scripts.size(); ++x) {
      if (const Id script = names.script(x); script != kNoId) {
        script_done_[actor * scripts + script] = old.script_done_[a * was.scripts.size() + x];
      }
    }
  }
  for (Id a = 0; a < scene_.actors.size(); ++a) {
    anim::Body* body = bodies_[a].get();
    if (!body) continue;
    const Id b = before[a];
    const anim::Body* old_body = b == kNoId ? nullptr : old.bodies_[b].get();
    for (Id g : scene_.actors[a].groups) {
      if (scene_.groups[g].kind != lang::GroupKind::actions) continue;
      const anim::SelectionEvent& selection = blackboard_.selection(a, g);
      if (selection.action == kNoId) continue;
      body->apply(selection);
      // The instance the old body gave it, so that it goes on with the same start and noise.
      if (!old_body) continue;
      for (Id x = 0; x < was.actions.size(); ++x) {
        if (names.action(x) != selection.action) continue;
        body->take_on(selection.action, old_body->instance(x));
        begun_[a * groups + g] = old.begun_[b * was.groups.size() + was.actions[x].group];
      }
    }
    if (old_body) {
      body->carry_over(*old_body, names, time_);
    } else if (steering_[a].speed != 0 || steering_[a].turn_rate != 0) {
      body->apply(steering_[a]);
    }
  }
  for (Id a = 0; a < minds_.size(); ++a) {
    if (!mind_here_[a]) continue;
    if (before[a] != kNoId) {
      minds_[a].carry_over(*this, old.minds_[before[a]], names);
    } else {
      minds_[a].start_groups(*this);
    }
  }
  for (Id a = 0; a < minds_.size(); ++a) {
    if (mind_here_[a] && before[a] == kNoId) minds_[a].start_with(*this);
  }
}

void Stage::apply_directives() {
  std::size_t applied = 0;
  while (applied < directives_.size() && directives_[applied].time <= time_ + kTimeEpsilon) {
    const Directive& d = directives_[applied++];
    if (mind_here_[d.actor]) minds_[d.actor].run_directive(*this, d.clause);
  }
  // Applied directives are forgotten: a long-running stage keeps only those still to come.
  directives_.erase(directives_.begin(),
                    directives_.begin() + static_cast<std::ptrdiff_t>(applied));
}

void Stage::take_mind(Id actor, bool resume) {
  if (mind_here_[actor]) return;
  mind_here_[actor] = 1;
  if (!started_) return;  // start() starts it
  if (resume) {
    minds_[actor].resume(*this);
  } else {
    minds_[actor].start_groups(*this);
    minds_[actor].start_with(*this);
  }
}

void Stage::give_up_mind(Id actor) {
  if (!mind_here_[actor]) return;
  mind_here_[actor] = 0;
  minds_[actor].forget();
}

void Stage::apply_remote(const Change& change) {
  const Id about = std::visit(Overloaded{
                                  [](const PropertyChange&) { return kNoId; },
                                  [](const HolderChange&) { return kNoId; },
                                  [](const auto& c) { return c.actor; },
                              },
                              change);
  if (about != kNoId && mind_here_[about]) return;
  remote_.push_back(change);
}

void Stage::apply_remote_changes() {
  for (Change& change : remote_) {
    std::visit(
        Overloaded{
            [&](PropertyChange& c) { c.by = kNoId; },
            [&](const ScriptChange& c) {
              if (c.script != kNoId) {
                script_done_[c.actor * scene_.scripts.size() + c.script] = false;
              }
            },
            [&](const SelectionChange& c) {
              const Id group = scene_.actions[c.selection.action].group;
              if (c.selection.release) {
                emit({c.actor, mind::Event::ActionRelease{group, c.selection.action}});
              } else {
                done_[c.actor * scene_.actions.size() + c.selection.action] = false;
                emit({c.actor, mind::Event::ActionSelect{group, c.selection.action}});
              }
            },
            [&](const FinishedChange& c) {
              script_done_[c.actor * scene_.scripts.size() + c.script] = true;
            },
            // Who holds a prop, as another node (or the arbiter there) settled it.
            [](const HolderChange&) {},
            // Another node's actor speaking: its body here moves its mouth (step_bodies).
            [](const SpeechChange&) {},
            [&](const SteeringChange& c) {
              steering_[c.actor] = c.steering;
              emit({c.actor, mind::Event::Steer{c.steering.speed,
                                                c.steering.turn_rate * 180 / std::numbers::pi}});
            },
        },
        change);
    blackboard_.write(change);
  }
  remote_.clear();
}

void Stage::step_bodies() {
  const std::size_t groups = scene_.groups.size();
  blackboard_.commit();
  settle_takes();
  for (const Change& change : blackboard_.committed()) {
    if (const auto* steering = std::get_if<SteeringChange>(&change)) {
      if (bodies_[steering->actor]) bodies_[steering->actor]->apply(steering->steering);
    } else if (const auto* selection = std::get_if<SelectionChange>(&change)) {
      anim::Body* body = bodies_[selection->actor].get();
      if (!body) continue;
      body->apply(selection->selection);
      if (selection->instance) body->take_on(selection->selection.action, *selection->instance);
      begun_[selection->actor * groups + selection->group] = body->instances();
    } else if (const auto* speech = std::get_if<SpeechChange>(&change)) {
      if (bodies_[speech->actor]) {
        bodies_[speech->actor]->speak(speech->start, speech->seconds, *speech->mouth);
      }
    }
  }
  const Id actors = static_cast<Id>(scene_.actors.size());
  for (Id a = 0; a < actors; ++a) {
    for (int level = 0; level < 3; ++level) {  // the next bodies' memory, three levels deep
      const Id next = a + 1 + level;
      if (next < actors && bodies_[next]) bodies_[next]->prefetch(level);
    }
    anim::Body* body = bodies_[a].get();
    if (!body) continue;
    PropertyContext context{this, a};
    body->step(time_, {&context, &read_property});
    if (const SourcePos* where = body->divided_by_zero()) divided_by_zero(a, *where);
    locations_[a] = body->location();
    if (body->done_count() == done_seen_[a]) continue;
    done_seen_[a] = body->done_count();
    for (Id g : scene_.actors[a].groups) {
      if (scene_.groups[g].kind != lang::GroupKind::actions) continue;
      Id action = blackboard_.selection(a, g).action;
      if (action == kNoId || !can_end_[action]) continue;
      std::size_t index = a * scene_.actions.size() + action;
      if (!done_[index] && body->done(action)) {
        done_[index] = true;
        emit({a, mind::Event::ActionDone{g, action}});
      }
    }
  }
  for (Observer* observer : observers_) observer->on_step(*this);
}

std::optional<anim::InstanceRecord> Stage::instance_of(Id actor, Id group) const {
  const anim::Body* body = bodies_[actor].get();
  const Id action = blackboard_.selection(actor, group).action;
  if (!body || action == kNoId) return std::nullopt;
  anim::InstanceRecord instance = body->instance(action);
  instance.begun = begun_[actor * scene_.groups.size() + group];
  return instance;
}

void Stage::divided_by_zero(Id actor, SourcePos where) {
  if (!divided_by_zero_.emplace(where.file, where.line, where.column).second) return;
  emit({actor, mind::Event::Warning{fmt::format(
                   "a division by zero at line {}, column {} gives 0 (said once for each place)",
                   where.line, where.column)}});
}

std::optional<lang::Vec3> Stage::location(lang::ObjectRef object) const {
  if (object.kind == lang::ObjectKind::actor) return locations_[object.id];
  if (object.kind == lang::ObjectKind::place) return scene_.places[object.id].at;
  return std::nullopt;
}

// `is done` is asked by the actor about its own latest instance (an action selected or a script
// started again is not done, from that moment, in its own eyes), so it reads the stage's view of
// the actor's own selections, not the blackboard's last commit.
bool Stage::done(Id actor, lang::ObjectRef what) const {
  if (what.kind == lang::ObjectKind::action) return done_[actor * scene_.actions.size() + what.id];
  if (what.kind == lang::ObjectKind::script) {
    return script_done_[actor * scene_.scripts.size() + what.id];
  }
  return false;
}

Value Stage::property(const PropertyKey& key, Id reader) const {
  if (reader != kNoId && blackboard_.wrote(reader)) {
    if (const Value* mine = blackboard_.pending(key, reader)) return *mine;
  }
  return blackboard_.property(key);
}

void Stage::set_property(const PropertyKey& key, const Value& value, Id by) {
  blackboard_.write(PropertyChange{key, value, by});
}

void Stage::select_action(Id actor, Id action, std::optional<lang::ObjectRef> target) {
  SelectionChange change{actor, scene_.actions[action].group, {}, {}};
  change.selection.action = action;
  change.selection.time = time_;
  done_[actor * scene_.actions.size() + action] = false;  // this instance has just begun
  if (target) {
    if (auto where = location(*target)) {
      change.selection.has_target = true;
      change.selection.target = *where;
      // A walk or a turn takes over from the user's steering (the body settles it).
      const lang::Action& a = scene_.actions[action];
      const anim::SteeringEvent& s = steering_[actor];
      if ((a.moves_to || a.turns_toward) && (s.speed != 0 || s.turn_rate != 0)) {
        steering_[actor] = {time_, 0, 0};
        report_steering(actor);
      }
    }
  }
  blackboard_.write(change);
}

void Stage::release_action(Id actor, Id action) {
  SelectionChange change{actor, scene_.actions[action].group, {}, {}};
  change.selection.action = action;
  change.selection.time = time_;
  change.selection.release = true;
  blackboard_.write(change);
}

void Stage::publish_script(Id actor, Id group, Id script) {
  if (script != kNoId) script_done_[actor * scene_.scripts.size() + script] = false;
  blackboard_.write(ScriptChange{actor, group, script});
}

void Stage::finish_script(Id actor, Id script) {
  script_done_[actor * scene_.scripts.size() + script] = true;
  blackboard_.write(FinishedChange{actor, script});
}

void Stage::cue(Id actor, lang::ObjectRef what, lang::ObjectRef it, Id by) {
  if (cue_depth_ >= kMaxCueDepth) {
    // Once for a run of steps that all cue too deeply: a loop for good says so once.
    const bool again = cue_warned_step_ == steps_ || cue_warned_step_ + 1 == steps_;
    cue_warned_step_ = steps_;
    if (again) return;
    emit({by,
          mind::Event::Warning{"cues cue each other too deeply in one step; this one is dropped"}});
    return;
  }
  if (!mind_here_[actor]) {  // its mind runs on another node: an adapter sends the cue there
    cues_out_.push_back({actor, what, it, by});
    return;
  }
  ++cue_depth_;
  minds_[actor].run(*this, what, it, by);
  --cue_depth_;
}

void Stage::steer(Id actor, lang::Steer how) {
  anim::SteeringEvent& s = steering_[actor];
  switch (how) {
    case lang::Steer::forward:
      s.speed = anim::kSteerForwardSpeed;
      break;
    case lang::Steer::back:
      s.speed = -anim::kSteerBackSpeed;
      break;
    case lang::Steer::stop:
      s.speed = 0;
      break;
    case lang::Steer::left:
      s.turn_rate = anim::kSteerTurnRate;
      break;
    case lang::Steer::right:
      s.turn_rate = -anim::kSteerTurnRate;
      break;
    case lang::Steer::straight:
      s.turn_rate = 0;
      break;
  }
  s.time = time_;
  blackboard_.write(SteeringChange{actor, s});
  report_steering(actor);
}

void Stage::report_steering(Id actor) {
  const anim::SteeringEvent& s = steering_[actor];
  // Scripts that ask see the steering as properties of the actor (docs/LANGUAGE.md §8.8).
  const double degrees = s.turn_rate * 180 / std::numbers::pi;
  const lang::ObjectRef me{lang::ObjectKind::actor, actor};
  if (steering_speed_.valid()) set_property({me, steering_speed_, {}}, Value::of(s.speed), actor);
  if (steering_turn_.valid()) set_property({me, steering_turn_, {}}, Value::of(degrees), actor);
  emit({actor, mind::Event::Steer{s.speed, degrees}});
}

Id Stage::holder(Id prop) const { return dropped_[prop] ? kNoId : blackboard_.holder(prop); }

void Stage::take(Id actor, Id prop) {
  for (const TakeRequest& r : requests_) {
    if (r.actor == actor && r.prop == prop) return;  // asked already this step: one answer
  }
  requests_.push_back({actor, prop});
}

void Stage::drop(Id actor, Id prop) {
  if (!dropped_[prop]) drops_.push_back(prop);
  dropped_[prop] = 1;
  blackboard_.write(HolderChange{prop, kNoId, time_, actor});
}

void Stage::settle_takes() {
  for (Id prop : drops_) dropped_[prop] = 0;
  drops_.clear();
  for (const TakeAnswer& a : answers_) {
    // An answer naming no actor of the scene (a confused arbiter) is ignored.
    if (a.prop < scene_.actors.size() && a.actor < scene_.actors.size()) {
      answer(a.actor, a.prop, a.granted, kNoId);
    }
  }
  answers_.clear();
  if (requests_.empty()) return;
  if (arbiter_) {
    arbiter_->requested(*this, requests_);
  } else {
    // Compare-and-set, first come first served: the step's drops are in, so a prop let go in
    // this step can be taken in it.
    for (const TakeRequest& r : requests_) {
      const Id holder = blackboard_.holder(r.prop);
      answer(r.actor, r.prop, holder == kNoId || holder == r.actor, r.actor);
    }
  }
  requests_.clear();
}

void Stage::answer(Id actor, Id prop, bool granted, Id by) {
  if (granted && blackboard_.holder(prop) != actor) {
    blackboard_.settle(HolderChange{prop, actor, time_, by});
  }
  emit({actor, mind::Event::Take{prop, granted}});
  if (mind_here_[actor]) minds_[actor].answer_take(prop, granted);
}

namespace {
// How the stage names a say in a warning: by where it is written.
std::string say_at(SourcePos where) {
  return fmt::format("the say at line {}, column {}: ", where.line, where.column);
}
}  // namespace

bool Stage::speak(Id actor, Symbol text, SourcePos where) {
  if (!speaker_) return false;
  SpeechRequest request;
  request.actor = actor;
  request.text = scene_.names.text(text);
  const lang::ObjectRef me{lang::ObjectKind::actor, actor};
  auto warn = [&](std::string text) { emit({actor, mind::Event::Warning{say_at(where) + text}}); };
  if (voice_.valid()) {
    const Value voice = property({me, voice_, {}}, actor);
    if (voice.kind == Value::Kind::text) {
      request.voice = scene_.names.text(voice.text());
    } else if (voice.kind != Value::Kind::nothing) {
      warn("\"voice\" is a voice's name, such as \"en-us+f3\"; this says it in " + request.voice);
    }
  }
  // A number property within its range, or the voice's own with a warning.
  auto number = [&](Symbol name, std::string_view what, int low, int high, int& into) {
    if (!name.valid()) return;
    const Value value = property({me, name, {}}, actor);
    if (value.kind == Value::Kind::nothing) return;
    if (value.kind == Value::Kind::number && value.number >= low && value.number <= high) {
      into = static_cast<int>(std::lround(value.number));
      return;
    }
    warn(
        fmt::format("\"{}\" is a number from {} to {}; this says it at {}", what, low, high, into));
  };
  number(voice_pitch_, "pitch", 0, 100, request.pitch);
  number(voice_rate_, "rate", 80, 450, request.words_per_minute);
  speaker_->ask(std::move(request));
  speaking_.push_back({actor, where});
  return true;
}

void Stage::hear_speech() {
  for (const auto& [actor, where] : speaking_) {
    Speech speech = speaker_->collect(time_);
    if (actor == kNoId) continue;  // removed by a reload since it asked
    if (!speech.warning.empty()) {
      emit({actor, mind::Event::Warning{say_at(where) + speech.warning}});
    }
    if (mind_here_[actor]) minds_[actor].spoken(*this, speech.seconds);
    // The body speaks at this step's commit (step_bodies), as a body of another node does.
    blackboard_.write(SpeechChange{
        actor, time_, speech.seconds,
        std::make_shared<const std::vector<anim::MouthShape>>(std::move(speech.mouth))});
  }
  speaking_.clear();
}

void Stage::emit(const mind::Event& event) {
  for (Observer* observer : observers_) observer->on_event(*this, event);
}

void Stage::native_command(Id index, Id actor, lang::ObjectRef it) {
  if (!extensions_) return;
  Actor facade(*this, actor, it);
  extensions_->run_command(index, facade);
}

double Stage::native_condition(Id index, Id actor, lang::ObjectRef it) {
  if (!extensions_) return 0;
  Actor facade(*this, actor, it);
  return extensions_->condition(index, facade);
}

}  // namespace improv::world
