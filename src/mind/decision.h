#pragma once
// Choices: `choose from` with or without weights, and decision rules with subsets and factors
// (Appendix A: FinalWeight = Scale × Σ factor_i × influence_i).

#include <optional>
#include <span>
#include <vector>

#include "mind/evaluator.h"

namespace improv::mind {

// The candidates a list names now: entire sets expanded, others and everyone made concrete.
void expand_candidates(const std::vector<lang::Candidate>& candidates, const Context& context,
                       std::vector<ObjectRef>& out, std::vector<double>& weights);

// The weight of `candidate` under `rule`, judged by `context.me`.
double rule_weight(const lang::Rule& rule, ObjectRef candidate, Context& context);

// The weights of all of `candidates` under `rule` into `weights` (as many): each what
// rule_weight gives, but judged together, node by node of the compiled rule (lang::RuleCode),
// which is how a choice judges its candidates.
void rule_weights(const lang::Rule& rule, std::span<const ObjectRef> candidates,
                  std::span<double> weights, Context& context);

// Makes choice `id` of the scene: expands its candidates, weighs them (by the author's weights,
// the rule, or uniformly), draws from context.random, and reports a `choice` event (and a
// warning when every weight is 0 and it falls back to uniform). Nothing when there is no
// candidate.
std::optional<ObjectRef> choose(Id id, Context& context);

}  // namespace improv::mind
