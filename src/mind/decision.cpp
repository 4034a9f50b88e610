#include "mind/decision.h"

#include <cmath>

namespace improv::mind {

void expand_candidates(const std::vector<lang::Candidate>& candidates, const Context& context,
                       std::vector<ObjectRef>& out, std::vector<double>& weights) {
  const lang::Scene& scene = context.world.scene();
  auto excluded = [&](const lang::Candidate& c, Id actor) {
    for (const lang::Subject& s : c.except) {
      ObjectRef r = resolve(s, context);
      if (r.kind == lang::ObjectKind::actor && r.id == actor) return true;
    }
    return false;
  };
  for (const lang::Candidate& c : candidates) {
    switch (c.kind) {
      case lang::CandidateKind::object:
        out.push_back(c.object);
        weights.push_back(c.weight);
        break;
      case lang::CandidateKind::entire_set:
        for (Id member : scene.groups[c.object.id].members) {
          bool actions = scene.groups[c.object.id].kind == lang::GroupKind::actions;
          out.push_back({actions ? lang::ObjectKind::action : lang::ObjectKind::script, member});
          weights.push_back(1);
        }
        break;
      case lang::CandidateKind::others:
      case lang::CandidateKind::everyone:
        for (Id actor : context.world.cast()) {
          if (scene.actors[actor].prop) continue;
          if (c.kind == lang::CandidateKind::others && actor == context.me) continue;
          if (excluded(c, actor)) continue;
          out.push_back({lang::ObjectKind::actor, actor});
          weights.push_back(1);
        }
        break;
      case lang::CandidateKind::subject: {
        ObjectRef r = resolve(c.subject, context);
        if (r.kind != lang::ObjectKind::none) {
          out.push_back(r);
          weights.push_back(1);
        }
        break;
      }
    }
  }
}

double rule_weight(const lang::Rule& rule, ObjectRef candidate, Context& context) {
  Context judged{context.world, context.me, candidate, context.random, context.scratch};
  const lang::Scene& scene = context.world.scene();
  auto sum = [&](const lang::RuleSection& section) {
    double total = 0;
    for (const auto& [condition, influence] : section.factors) {
      total += truth(condition, judged) * influence;
    }
    return total;
  };
  double shared = 0;
  for (const lang::RuleSection& section : rule.sections) {
    if (section.subset == kNoId) shared += sum(section);
  }
  if (!rule.has_subsets) {
    double scale = rule.sections.empty() ? 1 : rule.sections.front().scale;
    return scale * shared;
  }
  // The first subset the candidate is in judges it; in none, it weighs 0.
  for (const lang::RuleSection& section : rule.sections) {
    if (section.subset == kNoId) continue;
    Id condition = scene.subsets[section.subset].condition;
    if (condition == kNoId || truth(condition, judged) < kHolds) continue;
    return section.scale * (shared + sum(section));
  }
  return 0;
}

std::optional<ObjectRef> choose(Id id, Context& context) {
  Scratch& scratch = context.scratch;
  if (scratch.depth == scratch.frames.size()) scratch.frames.emplace_back();
  Scratch::Frame& frame = scratch.frames[scratch.depth++];
  frame.candidates.clear();
  frame.weights.clear();
  struct Pop {
    Scratch& s;
    ~Pop() { --s.depth; }
  } pop{scratch};

  const lang::Scene& scene = context.world.scene();
  const lang::Choice& choice = scene.choices[id];
  expand_candidates(choice.candidates, context, frame.candidates, frame.weights);
  auto warn = [&](std::string_view text) {
    Event warning;
    warning.kind = Event::Kind::warning;
    warning.actor = context.me;
    warning.text = text;
    context.world.emit(warning);
  };
  if (frame.candidates.empty()) {
    warn("'choose from' found no candidate");
    return std::nullopt;
  }
  std::vector<double>& weights = frame.weights;
  if (choice.rule != kNoId) {
    for (std::size_t i = 0; i < frame.candidates.size(); ++i) {
      weights[i] = rule_weight(scene.rules[choice.rule], frame.candidates[i], context);
    }
  } else if (!choice.weighted) {
    std::fill(weights.begin(), weights.end(), 1.0);
  }
  double total = 0;
  for (double& w : weights) {
    if (!std::isfinite(w) || w < 0) w = 0;
    total += w;
  }
  bool uniform = !(total > 0);
  if (uniform) {
    warn(choice.rule != kNoId
             ? "every candidate weighs 0 under \"" +
                   scene.names.text(scene.rules[choice.rule].name) + "\"; choosing uniformly"
             : std::string("every candidate weighs 0; choosing uniformly"));
  }
  std::size_t n = frame.candidates.size();
  double draw = context.random.uniform() * (uniform ? static_cast<double>(n) : total);
  std::size_t picked = n - 1;
  double running = 0;
  for (std::size_t i = 0; i < n; ++i) {
    running += uniform ? 1 : weights[i];
    if (draw < running) {
      picked = i;
      break;
    }
  }
  Event event;
  event.kind = Event::Kind::choice;
  event.actor = context.me;
  event.rule = choice.rule;
  event.candidates = frame.candidates;
  event.weights = weights;
  event.picked = frame.candidates[picked];
  context.world.emit(event);
  return frame.candidates[picked];
}

}  // namespace improv::mind
