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
#include "world/step_log.h"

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

// Whether a command among `count` from `first` cues, or runs a program's native (whose code
// may do anything to any actor), or holds a take whose `otherwise` does.
bool cues_or_natives(const lang::Scene& scene, std::uint32_t first, std::uint32_t count,
                     int depth = 0) {
  for (std::uint32_t i = first; i < first + count && i < scene.commands.size(); ++i) {
    const auto& what = scene.commands[i].what;
    if (std::holds_alternative<lang::Command::Cue>(what) ||
        std::holds_alternative<lang::Command::Native>(what)) {
      return true;
    }
    if (const auto* take = std::get_if<lang::Command::Take>(&what);
        take && (depth > 8 ||
                 cues_or_natives(scene, take->otherwise_first, take->otherwise_count, depth + 1))) {
      return true;
    }
  }
  return false;
}

// The actors whose minds must step on the stage's thread, in their place, whatever the pool
// (docs/ARCHITECTURE.md, "Threads"), in cast order: those that can cue — a mind runs only the
// scripts of its own groups, so those whose groups have a script that cues — and every actor
// when the scene has a native command or condition anywhere (a program's natives need not be
// safe to call from several threads at once, and reach the stage through improv::Actor).
std::vector<Id> minds_alone(const lang::Scene& scene) {
  std::vector<Id> alone;
  bool natives = false;
  for (const lang::Condition& condition : scene.conditions) {
    natives = natives || std::holds_alternative<lang::Condition::Native>(condition.what);
  }
  for (const lang::Command& command : scene.commands) {
    natives = natives || std::holds_alternative<lang::Command::Native>(command.what);
  }
  std::vector<std::uint8_t> cues(scene.scripts.size(), 0);  // [script]
  for (Id s = 0; s < scene.scripts.size(); ++s) {
    for (const lang::Clause& clause : scene.scripts[s].clauses) {
      if (cues_or_natives(scene, clause.first, clause.count)) cues[s] = 1;
    }
  }
  for (Id a = 0; a < scene.actors.size(); ++a) {
    bool cuer = natives;
    for (Id g : scene.actors[a].groups) {
      if (scene.groups[g].kind != lang::GroupKind::scripts) continue;
      for (Id s : scene.groups[g].members) cuer = cuer || cues[s];
    }
    if (cuer) alone.push_back(a);
  }
  return alone;
}

}  // namespace

// A mind stepped by one of the pool's threads sees the stage through this: reads as the stage
// reads them (committed state, and the actor's own writes, in the log and from before the
// phase), effects into the thread's log. It never cues (alone_ holds the actors that can).
class Stage::Lane final : public mind::Environment {
 public:
  Lane(Stage& stage, StepLog& log) : Environment(stage.scene_), stage_(stage), log_(log) {
    table_ = stage.table_;
    wrote_ = stage.wrote_;
  }
  double time() const override { return stage_.time(); }
  Id player() const override { return stage_.player(); }
  std::span<const Id> cast() const override { return stage_.cast(); }
  Value property(const PropertyKey& key, Id reader) const override {
    return stage_.property(&log_, key, reader);
  }
  std::optional<lang::Vec3> location(lang::ObjectRef object) const override {
    return stage_.location(object);
  }
  bool done(Id actor, lang::ObjectRef what) const override { return stage_.done(actor, what); }
  Id running_script(Id actor, Id group) const override {
    return stage_.running_script(actor, group);
  }
  void set_property(const PropertyKey& key, const Value& value, Id by) override {
    stage_.write(&log_, PropertyChange{key, value, by});
  }
  void select_action(Id actor, Id action, std::optional<lang::ObjectRef> target) override {
    stage_.select_action(&log_, actor, action, target);
  }
  void release_action(Id actor, Id action) override { stage_.release_action(&log_, actor, action); }
  void publish_script(Id actor, Id group, Id script) override {
    stage_.publish_script(&log_, actor, group, script);
  }
  void finish_script(Id actor, Id script) override { stage_.finish_script(&log_, actor, script); }
  void cue(Id actor, lang::ObjectRef what, lang::ObjectRef it, Id by) override {
    log_.cue({actor, what, it, by});
  }
  void steer(Id actor, lang::Steer how) override { stage_.steer(&log_, actor, how); }
  // As the stage's holder(), but blind to drops by others of this phase on other threads: only
  // a prop's holder can drop it, and a mind asks only whether it holds it itself, so the
  // answer is the same.
  Id holder(Id prop) const override {
    const Id holder = stage_.blackboard_.holder(prop);
    return stage_.dropped_[prop] || log_.dropped(prop) ? kNoId : holder;
  }
  void take(Id actor, Id prop) override { stage_.take(&log_, actor, prop); }
  void drop(Id actor, Id prop) override { stage_.drop(&log_, actor, prop); }
  bool speak(Id actor, Symbol text, SourcePos where) override {
    return stage_.speak(&log_, actor, text, where);
  }
  void emit(const mind::Event& event) override { log_.event(event); }
  void divided_by_zero(Id actor, SourcePos where) override { log_.divided_by_zero(actor, where); }
  // Never from here: a scene with natives steps its minds on the stage's thread.
  void native_command(Id index, Id actor, lang::ObjectRef it) override {
    stage_.native_command(index, actor, it);
  }
  double native_condition(Id index, Id actor, lang::ObjectRef it) override {
    return stage_.native_condition(index, actor, it);
  }

 private:
  Stage& stage_;
  StepLog& log_;
};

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
      done_(scene.actors.size() * scene.actions.size(), 0),
      script_done_(scene.actors.size() * scene.scripts.size(), 0),
      steering_(scene.actors.size()),
      done_seen_(scene.actors.size(), 0),
      mind_here_(scene.actors.size(), 1),
      begun_(scene.actors.size() * scene.groups.size(), 0),
      dropped_(scene.actors.size(), 0),
      grain_(std::clamp<Id>(options.grain, 1, Id{1} << 20)) {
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
  if (options.threads != 1) {
    pool_ = std::make_unique<ThreadPool>(options.threads);
    if (pool_->threads() == 1) pool_.reset();
  }
  if (pool_) logs_.resize(static_cast<std::size_t>(pool_->threads()));
  alone_ = minds_alone(scene);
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
  step_minds();
  step_bodies();
}

std::pair<std::size_t, Id> Stage::pieces(Id from, Id to) {
  const Id actors = to - from;
  if (!pool_ || actors < 2 * grain_) return {0, 0};
  // A few pieces a thread, so that a thread that finishes early takes another's.
  const Id wanted = static_cast<Id>(pool_->threads()) * 8;
  const Id size = std::max(grain_, (actors + wanted - 1) / wanted);
  const std::size_t count = (actors + size - 1) / size;
  if (pieces_.size() < count) pieces_.resize(count);
  return {count, size};
}

StepLog& Stage::begin_piece(std::size_t piece, int thread) {
  StepLog& log = logs_[static_cast<std::size_t>(thread)];
  pieces_[piece].thread = thread;
  pieces_[piece].from = log.mark();
  return log;
}

void Stage::step_minds() {
  const Id actors = static_cast<Id>(minds_.size());
  if (!pool_) {
    step_minds_together(0, actors);
    return;
  }
  // An actor that can cue runs other minds at once, so it steps here, in its place: the minds
  // before it have stepped, those after it have not, as on one thread.
  Id from = 0;
  for (Id alone : alone_) {
    step_minds_together(from, alone);
    if (mind_here_[alone]) minds_[alone].step(*this);
    from = alone + 1;
  }
  step_minds_together(from, actors);
}

void Stage::step_minds_together(Id from, Id to) {
  const auto [count, size] = pieces(from, to);
  if (count == 0) {
    for (Id a = from; a < to; ++a) {
      if (mind_here_[a]) minds_[a].step(*this);
    }
    return;
  }
  pool_->for_each(count, [&, size = size](std::size_t piece, int thread) {
    StepLog& log = begin_piece(piece, thread);
    Lane lane(*this, log);
    const Id first = from + static_cast<Id>(piece) * size;
    const Id last = std::min(to, first + size);
    for (Id a = first; a < last; ++a) {
      if (mind_here_[a]) minds_[a].step(lane);
    }
    pieces_[piece].to = log.mark().entries;
  });
  replay(count);
}

void Stage::replay(std::size_t count) {
  auto replay_entry = Overloaded{
      [&](const StepLog::Emitted& e) { emit(e.event); },
      [&](const StepLog::Written& w) { blackboard_.write(w.change); },
      [&](const StepLog::Took& t) { requests_.push_back(t.request); },
      [&](const StepLog::Dropped& d) {
        if (!dropped_[d.prop]) drops_.push_back(d.prop);
        dropped_[d.prop] = 1;
      },
      [&](const StepLog::Asked& a) {
        speaking_.push_back({a.request.actor, a.where});
        speaker_->ask(std::move(a.request));
      },
      [&](const StepLog::DividedByZero& d) { divided_by_zero(d.actor, d.where); },
      [&](const StepLog::Cued& c) { cue(c.actor, c.what, c.it, c.by); },
  };
  for (std::size_t piece = 0; piece < count; ++piece) {
    const Piece& p = pieces_[piece];
    logs_[static_cast<std::size_t>(p.thread)].replay(replay_entry, p.from, p.to);
  }
  StepLog::make_room(logs_);
  for (StepLog& log : logs_) log.clear();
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
  if (const auto [count, size] = pieces(0, actors); count == 0) {
    step_bodies_in(nullptr, 0, actors);
  } else {
    // Bodies are independent: each thread steps its piece, and what they tell (a division by
    // zero, an action done) is told here, in cast order.
    pool_->for_each(count, [&, size = size](std::size_t piece, int thread) {
      StepLog& log = begin_piece(piece, thread);
      const Id first = static_cast<Id>(piece) * size;
      step_bodies_in(&log, first, std::min(actors, first + size));
      pieces_[piece].to = log.mark().entries;
    });
    replay(count);
  }
  for (Observer* observer : observers_) observer->on_step(*this);
}

void Stage::step_bodies_in(StepLog* log, Id from, Id to) {
  for (Id a = from; a < to; ++a) {
    for (int level = 0; level < 3; ++level) {  // the next bodies' memory, three levels deep
      const Id next = a + 1 + level;
      if (next < to && bodies_[next]) bodies_[next]->prefetch(level);
    }
    anim::Body* body = bodies_[a].get();
    if (!body) continue;
    PropertyContext context{this, a};
    body->step(time_, {&context, &read_property});
    if (const SourcePos* where = body->divided_by_zero()) divided_by_zero(log, a, *where);
    locations_[a] = body->location();
    if (body->done_count() == done_seen_[a]) continue;
    done_seen_[a] = body->done_count();
    for (Id g : scene_.actors[a].groups) {
      if (scene_.groups[g].kind != lang::GroupKind::actions) continue;
      Id action = blackboard_.selection(a, g).action;
      if (action == kNoId || !can_end_[action]) continue;
      std::size_t index = a * scene_.actions.size() + action;
      if (!done_[index] && body->done(action)) {
        done_[index] = 1;
        emit(log, {a, mind::Event::ActionDone{g, action}});
      }
    }
  }
}

std::optional<anim::InstanceRecord> Stage::instance_of(Id actor, Id group) const {
  const anim::Body* body = bodies_[actor].get();
  const Id action = blackboard_.selection(actor, group).action;
  if (!body || action == kNoId) return std::nullopt;
  anim::InstanceRecord instance = body->instance(action);
  instance.begun = begun_[actor * scene_.groups.size() + group];
  return instance;
}

void Stage::divided_by_zero(Id actor, SourcePos where) { divided_by_zero(nullptr, actor, where); }

void Stage::divided_by_zero(StepLog* log, Id actor, SourcePos where) {
  if (log) {
    log->divided_by_zero(actor, where);
    return;
  }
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
  return property(nullptr, key, reader);
}

Value Stage::property(const StepLog* log, const PropertyKey& key, Id reader) const {
  if (reader != kNoId && blackboard_.wrote(reader)) {
    // The latest first: this phase's (in the log), then before it (directives, cues).
    if (log) {
      if (const Value* mine = log->pending(key, reader)) return *mine;
    }
    if (const Value* mine = blackboard_.pending(key, reader)) return *mine;
  }
  return blackboard_.property(key);
}

void Stage::write(StepLog* log, const Change& change) {
  if (!log) {
    blackboard_.write(change);
    return;
  }
  if (const auto* property = std::get_if<PropertyChange>(&change);
      property && property->by != kNoId) {
    blackboard_.will_write(property->by);
  }
  log->change(change);
}

void Stage::emit(StepLog* log, const mind::Event& event) {
  if (log) {
    log->event(event);
  } else {
    emit(event);
  }
}

void Stage::set_property(const PropertyKey& key, const Value& value, Id by) {
  write(nullptr, PropertyChange{key, value, by});
}

void Stage::select_action(Id actor, Id action, std::optional<lang::ObjectRef> target) {
  select_action(nullptr, actor, action, target);
}

void Stage::select_action(StepLog* log, Id actor, Id action,
                          std::optional<lang::ObjectRef> target) {
  SelectionChange change{actor, scene_.actions[action].group, {}, {}};
  change.selection.action = action;
  change.selection.time = time_;
  done_[actor * scene_.actions.size() + action] = 0;  // this instance has just begun
  if (target) {
    if (auto where = location(*target)) {
      change.selection.has_target = true;
      change.selection.target = *where;
      // A walk or a turn takes over from the user's steering (the body settles it).
      const lang::Action& a = scene_.actions[action];
      const anim::SteeringEvent& s = steering_[actor];
      if ((a.moves_to || a.turns_toward) && (s.speed != 0 || s.turn_rate != 0)) {
        steering_[actor] = {time_, 0, 0};
        report_steering(log, actor);
      }
    }
  }
  write(log, change);
}

void Stage::release_action(Id actor, Id action) { release_action(nullptr, actor, action); }

void Stage::release_action(StepLog* log, Id actor, Id action) {
  SelectionChange change{actor, scene_.actions[action].group, {}, {}};
  change.selection.action = action;
  change.selection.time = time_;
  change.selection.release = true;
  write(log, change);
}

void Stage::publish_script(Id actor, Id group, Id script) {
  publish_script(nullptr, actor, group, script);
}

void Stage::publish_script(StepLog* log, Id actor, Id group, Id script) {
  if (script != kNoId) script_done_[actor * scene_.scripts.size() + script] = 0;
  write(log, ScriptChange{actor, group, script});
}

void Stage::finish_script(Id actor, Id script) { finish_script(nullptr, actor, script); }

void Stage::finish_script(StepLog* log, Id actor, Id script) {
  script_done_[actor * scene_.scripts.size() + script] = 1;
  write(log, FinishedChange{actor, script});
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

void Stage::steer(Id actor, lang::Steer how) { steer(nullptr, actor, how); }

void Stage::steer(StepLog* log, Id actor, lang::Steer how) {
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
  write(log, SteeringChange{actor, s});
  report_steering(log, actor);
}

void Stage::report_steering(StepLog* log, Id actor) {
  const anim::SteeringEvent& s = steering_[actor];
  // Scripts that ask see the steering as properties of the actor (docs/LANGUAGE.md §8.8).
  const double degrees = s.turn_rate * 180 / std::numbers::pi;
  const lang::ObjectRef me{lang::ObjectKind::actor, actor};
  if (steering_speed_.valid()) {
    write(log, PropertyChange{{me, steering_speed_, {}}, Value::of(s.speed), actor});
  }
  if (steering_turn_.valid()) {
    write(log, PropertyChange{{me, steering_turn_, {}}, Value::of(degrees), actor});
  }
  emit(log, {actor, mind::Event::Steer{s.speed, degrees}});
}

Id Stage::holder(Id prop) const { return dropped_[prop] ? kNoId : blackboard_.holder(prop); }

void Stage::take(Id actor, Id prop) { take(nullptr, actor, prop); }

void Stage::take(StepLog* log, Id actor, Id prop) {
  for (const TakeRequest& r : requests_) {
    if (r.actor == actor && r.prop == prop) return;  // asked already this step: one answer
  }
  if (!log) {
    requests_.push_back({actor, prop});
  } else if (!log->asked_to_take(actor, prop)) {
    log->take({actor, prop});
  }
}

void Stage::drop(Id actor, Id prop) { drop(nullptr, actor, prop); }

void Stage::drop(StepLog* log, Id actor, Id prop) {
  if (log) {
    log->drop(prop);
  } else {
    if (!dropped_[prop]) drops_.push_back(prop);
    dropped_[prop] = 1;
  }
  write(log, HolderChange{prop, kNoId, time_, actor});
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
  return speak(nullptr, actor, text, where);
}

bool Stage::speak(StepLog* log, Id actor, Symbol text, SourcePos where) {
  if (!speaker_) return false;
  SpeechRequest request;
  request.actor = actor;
  request.text = scene_.names.text(text);
  const lang::ObjectRef me{lang::ObjectKind::actor, actor};
  auto warn = [&](std::string text) {
    emit(log, {actor, mind::Event::Warning{say_at(where) + text}});
  };
  if (voice_.valid()) {
    const Value voice = property(log, {me, voice_, {}}, actor);
    if (voice.kind == Value::Kind::text) {
      request.voice = scene_.names.text(voice.text());
    } else if (voice.kind != Value::Kind::nothing) {
      warn("\"voice\" is a voice's name, such as \"en-us+f3\"; this says it in " + request.voice);
    }
  }
  // A number property within its range, or the voice's own with a warning.
  auto number = [&](Symbol name, std::string_view what, int low, int high, int& into) {
    if (!name.valid()) return;
    const Value value = property(log, {me, name, {}}, actor);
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
  if (log) {
    log->ask(std::move(request), where);
  } else {
    speaker_->ask(std::move(request));
    speaking_.push_back({actor, where});
  }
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
