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
  Context judged{context.world, context.me, candidate, context.random};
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
  const lang::Scene& scene = context.world.scene();
  const lang::Choice& choice = scene.choices[id];
  Event event;
  event.kind = Event::Kind::choice;
  event.actor = context.me;
  event.rule = choice.rule;
  expand_candidates(choice.candidates, context, event.candidates, event.weights);
  if (event.candidates.empty()) {
    Event warning;
    warning.kind = Event::Kind::warning;
    warning.actor = context.me;
    warning.text = "'choose from' found no candidate";
    context.world.emit(warning);
    return std::nullopt;
  }
  if (choice.rule != kNoId) {
    for (std::size_t i = 0; i < event.candidates.size(); ++i) {
      event.weights[i] = rule_weight(scene.rules[choice.rule], event.candidates[i], context);
    }
  } else if (!choice.weighted) {
    std::fill(event.weights.begin(), event.weights.end(), 1.0);
  }
  double total = 0;
  for (double& w : event.weights) {
    if (!std::isfinite(w) || w < 0) w = 0;
    total += w;
  }
  bool uniform = !(total > 0);
  if (uniform) {
    Event warning;
    warning.kind = Event::Kind::warning;
    warning.actor = context.me;
    warning.text = choice.rule != kNoId ? "every candidate weighs 0 under \"" +
                                              scene.names.text(scene.rules[choice.rule].name) +
                                              "\"; choosing uniformly"
                                        : "every candidate weighs 0; choosing uniformly";
    context.world.emit(warning);
  }
  double draw = context.random.uniform() * (uniform ? event.candidates.size() : total);
  std::size_t picked = event.candidates.size() - 1;
  double running = 0;
  for (std::size_t i = 0; i < event.candidates.size(); ++i) {
    running += uniform ? 1 : event.weights[i];
    if (draw < running) {
      picked = i;
      break;
    }
  }
  event.picked = event.candidates[picked];
  ObjectRef result = event.picked;
  context.world.emit(event);
  return result;
}

}  // namespace improv::mind
