#include "mind/decision.h"

#include <algorithm>
#include <cmath>

#include "mind/comparison.h"
#include "mind/fuzzy.h"

namespace improv::mind {

void expand_candidates(const std::vector<lang::Candidate>& candidates, const Context& context,
                       std::vector<ObjectRef>& out, std::vector<double>& weights) {
  const lang::Scene& scene = context.env.scene();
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
        for (Id actor : context.env.cast()) {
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

namespace {

// The weight of `candidate` under `rule` as Appendix A gives it, judging each condition by
// truth(): what the compiled form below must always equal. For rules that were not compiled,
// and candidates or judges the property table holds no row for.
double section_weight(const lang::Rule& rule, ObjectRef candidate, Context& context) {
  Context judged{context.env, context.me, candidate, context.random, context.scratch};
  const lang::Scene& scene = context.env.scene();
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

// --- rules compiled flat (lang::RuleCode) ------------------------------------------------------
//
// The hot path of choices. Candidates are judged in blocks, node by node: each node of a factor or
// a subset runs over every candidate of the block before the next node runs, so what it reads of
// the judge is read once a block, and its loop over the candidates is short and branches alike
// for all of them. A rule whose conditions have effects (RuleCode::effects) is judged one
// candidate at a time, in order, exactly as section_weight would.

// Candidates are judged in blocks of at most this many.
constexpr int kBlock = 64;

// Candidates being judged together: their rows in the property table (each at least
// RuleCode::slots cells; unused when the rule reads none).
struct Judged {
  const ObjectRef* candidates = nullptr;
  const Value* const* rows = nullptr;
  int count = 0;
};

// What is the same for every candidate: the judge and the table.
struct Reads {
  Context& context;
  const Value* mine = nullptr;  // the judge's row
  const PropertyTable& table;
};

// What an operand gives the candidates: one number for them all (a number, or a property of the
// judge or of a named object, read once), or each candidate's own (a property of `it`).
struct Source {
  const Value* const* rows = nullptr;  // its: the candidates' rows
  std::uint32_t slot = 0;
  double number = 0;
  bool is_number = true;  // one for all: false when the property is not a number
};

Source source_of(const lang::RuleOperand& operand, const Judged& judged, const Reads& reads) {
  Source source;
  const Value* cell = nullptr;
  switch (operand.kind) {
    case lang::RuleOperand::Kind::number:
      source.number = operand.number;
      return source;
    case lang::RuleOperand::Kind::its:
      source.rows = judged.rows;
      source.slot = operand.slot;
      return source;
    case lang::RuleOperand::Kind::mine:
      cell = reads.mine + operand.slot;
      break;
    case lang::RuleOperand::Kind::object:
      cell = reads.table.find(operand.object, operand.slot);
      break;
  }
  source.is_number = cell && cell->kind == Value::Kind::number;
  if (source.is_number) source.number = cell->number;
  return source;
}

// The number `source` gives candidate k, or false when it is not a number (evaluator.cpp's
// fast_number).
inline bool number_at(const Source& source, int k, double& out) {
  if (!source.rows) {
    out = source.number;
    return source.is_number;
  }
  const Value& cell = source.rows[k][source.slot];
  if (cell.kind != Value::Kind::number) return false;
  out = cell.number;
  return true;
}

// truth() of the node's condition for candidate k: the general path.
[[gnu::noinline]] double general_truth(const lang::RuleNode& node, const Judged& judged, int k,
                                       const Reads& reads) {
  Context one{reads.context.env, reads.context.me, judged.candidates[k], reads.context.random,
              reads.context.scratch};
  return truth(node.condition, one);
}

// A comparison for every candidate, its left and right operands read once (kLeftEach,
// kRightEach false) or per candidate, its spreads the same for every candidate.
template <FuzzyComparison kComparison, bool kLeftEach, bool kRightEach>
void compare_loop(const lang::RuleNode& node, const Judged& judged, const Reads& reads,
                  const Source& left, const Source& right, double below, double above,
                  double* out) {
  for (int k = 0; k < judged.count; ++k) {
    double a = left.number, b = right.number;
    if ((kLeftEach && !number_at(left, k, a)) || (kRightEach && !number_at(right, k, b)))
        [[unlikely]] {
      out[k] = general_truth(node, judged, k, reads);
      continue;
    }
    out[k] = comparison_truth<kComparison>(node.negated, a, b, b, below, above);
  }
}

// A comparison of flat operands for every candidate: as evaluator.cpp's fast_compare, with
// Appendix B's kernel inline.
template <FuzzyComparison kComparison>
void compare_column(const lang::RuleNode& node, const Judged& judged, const Reads& reads,
                    double* out) {
  Source left = source_of(node.left, judged, reads), right = source_of(node.right, judged, reads);
  Source below = source_of(node.below, judged, reads), above = source_of(node.above, judged, reads);
  bool left_each = left.rows, right_each = right.rows;
  if (below.rows || above.rows || !below.is_number || !above.is_number ||
      (!left_each && !left.is_number) || (!right_each && !right.is_number)) {
    // Spreads that differ by candidate (rare), or an operand that is not a number for any.
    for (int k = 0; k < judged.count; ++k) {
      double a, b, low, high;
      if (number_at(left, k, a) && number_at(right, k, b) && number_at(below, k, low) &&
          number_at(above, k, high)) {
        out[k] = comparison_truth<kComparison>(node.negated, a, b, b, low, high);
      } else {
        out[k] = general_truth(node, judged, k, reads);
      }
    }
    return;
  }
  if (left_each && right_each) {
    compare_loop<kComparison, true, true>(node, judged, reads, left, right, below.number,
                                          above.number, out);
  } else if (left_each) {
    compare_loop<kComparison, true, false>(node, judged, reads, left, right, below.number,
                                           above.number, out);
  } else if (right_each) {
    compare_loop<kComparison, false, true>(node, judged, reads, left, right, below.number,
                                           above.number, out);
  } else {
    compare_loop<kComparison, false, false>(node, judged, reads, left, right, below.number,
                                            above.number, out);
  }
}

// `is "tag"` for every candidate: as the flat path of truth() for tags.
void tag_column(const lang::RuleNode& node, const Judged& judged, const Reads& reads, double* out) {
  const lang::RuleOperand& owner = node.left;
  auto truth_of = [&](const Value& cell) { return tag_truth(cell.as_number(), node.negated); };
  if (owner.kind == lang::RuleOperand::Kind::its) {
    for (int k = 0; k < judged.count; ++k) out[k] = truth_of(judged.rows[k][owner.slot]);
    return;
  }
  // The tag of the judge or a named object: the same for every candidate.
  const Value* cell = owner.kind == lang::RuleOperand::Kind::mine
                          ? reads.mine + owner.slot
                          : reads.table.find(owner.object, owner.slot);
  if (!cell) {
    for (int k = 0; k < judged.count; ++k) out[k] = general_truth(node, judged, k, reads);
    return;
  }
  std::fill(out, out + judged.count, truth_of(*cell));
}

void leaf_column(const lang::RuleNode& node, const Judged& judged, const Reads& reads,
                 double* out) {
  switch (node.kind) {
    case lang::RuleNode::Kind::compare:
      switch (node.comparison) {
        case lang::Comparison::greater_than:
          return compare_column<FuzzyComparison::greater_than>(node, judged, reads, out);
        case lang::Comparison::less_than:
          return compare_column<FuzzyComparison::less_than>(node, judged, reads, out);
        default:
          return compare_column<FuzzyComparison::equals>(node, judged, reads, out);
      }
    case lang::RuleNode::Kind::is_tag:
      return tag_column(node, judged, reads, out);
    default:
      for (int k = 0; k < judged.count; ++k) out[k] = general_truth(node, judged, k, reads);
      return;
  }
}

// A stack of truths for every candidate of a block.
using Columns = double[lang::kMaxRuleStack][kBlock];

// The truths of a run of nodes for every candidate (truth() of the condition it was compiled
// from), in stack[0].
const double* run_column(const lang::RuleCode& code, lang::RuleCode::Run run, const Judged& judged,
                         const Reads& reads, Columns& stack) {
  const lang::RuleNode* node = code.nodes.data() + run.first;
  int top = -1;
  for (const lang::RuleNode* end = node + run.count; node != end; ++node) {
    switch (node->kind) {
      case lang::RuleNode::Kind::both:
        --top;
        for (int k = 0; k < judged.count; ++k) {
          stack[top][k] = both_truth(stack[top][k], stack[top + 1][k]);
        }
        break;
      case lang::RuleNode::Kind::either:
        --top;
        for (int k = 0; k < judged.count; ++k) {
          stack[top][k] = either_truth(stack[top][k], stack[top + 1][k]);
        }
        break;
      case lang::RuleNode::Kind::negation:
        for (int k = 0; k < judged.count; ++k) {
          stack[top][k] = negation_truth(stack[top][k]);
        }
        break;
      default:
        leaf_column(*node, judged, reads, stack[++top]);
        break;
    }
  }
  return stack[0];
}

// Each candidate's sum of a section's factors, truth × influence in order, into total.
void factor_sums(const lang::RuleCode& code, const lang::RuleCode::Section& section,
                 const Judged& judged, const Reads& reads, Columns& stack, double* total) {
  std::fill(total, total + judged.count, 0.0);
  for (std::uint32_t f = 0; f < section.factors_count; ++f) {
    const lang::RuleCode::Factor& factor = code.factors[section.factors_first + f];
    const double* truths = run_column(code, factor.condition, judged, reads, stack);
    for (int k = 0; k < judged.count; ++k) total[k] += truths[k] * factor.influence;
  }
}

// The weights of a block of candidates (at most kBlock), as section_weight gives them.
void weigh_block(const lang::Rule& rule, const Judged& all, const Reads& reads, double* weights) {
  const lang::RuleCode& code = rule.code;
  Columns stack;
  double shared[kBlock], total[kBlock];
  std::fill(shared, shared + all.count, 0.0);
  for (const lang::RuleCode::Section& section : code.sections) {
    if (!section.shared) continue;
    factor_sums(code, section, all, reads, stack, total);
    for (int k = 0; k < all.count; ++k) shared[k] += total[k];
  }
  if (!rule.has_subsets) {
    double scale = code.sections.empty() ? 1 : code.sections.front().scale;
    for (int k = 0; k < all.count; ++k) weights[k] = scale * shared[k];
    return;
  }
  // The first subset a candidate is in judges it; in none, it weighs 0. `pending` holds the
  // candidates (positions in `all`) in none of the subsets so far.
  int pending[kBlock], members[kBlock];
  int pending_count = all.count;
  for (int k = 0; k < all.count; ++k) {
    pending[k] = k;
    weights[k] = 0;
  }
  ObjectRef candidates[kBlock];
  const Value* rows[kBlock];
  Judged some{candidates, rows, 0};
  auto gather = [&](const int* positions, int count) {
    for (int k = 0; k < count; ++k) {
      candidates[k] = all.candidates[positions[k]];
      rows[k] = all.rows[positions[k]];
    }
    some.count = count;
  };
  for (const lang::RuleCode::Section& section : code.sections) {
    if (section.shared || section.subset.count == 0) continue;
    if (pending_count == 0) break;
    // Until a subset takes some, every candidate is pending, in order.
    bool everyone = pending_count == all.count;
    if (!everyone) gather(pending, pending_count);
    const double* in = run_column(code, section.subset, everyone ? all : some, reads, stack);
    int member_count = 0, still = 0;
    for (int k = 0; k < pending_count; ++k) {
      if (in[k] < kHolds) {
        pending[still++] = pending[k];
      } else {
        members[member_count++] = pending[k];
      }
    }
    pending_count = still;
    if (member_count == 0) continue;
    gather(members, member_count);
    factor_sums(code, section, some, reads, stack, total);
    for (int k = 0; k < member_count; ++k) {
      weights[members[k]] = section.scale * (shared[members[k]] + total[k]);
    }
  }
}

// --- one candidate at a time --------------------------------------------------------------
//
// For a rule with effects, and rule_weight: the same nodes, run for one candidate.

// The candidate judged, and the rows read: row[RuleOperand::Kind], [1] the judge's and [2] the
// candidate's.
struct One {
  Context judged;
  const Value* row[3];
  const PropertyTable& table;
};

// The cell a property operand names, or nullptr (a named object not in the table).
inline const Value* cell_of(const lang::RuleOperand& operand, const One& one) {
  if (operand.kind == lang::RuleOperand::Kind::object) {
    return one.table.find(operand.object, operand.slot);
  }
  return one.row[static_cast<int>(operand.kind)] + operand.slot;
}

// The number an operand gives, or false when it is not a number (evaluator.cpp's fast_number).
inline bool number_of(const lang::RuleOperand& operand, const One& one, double& out) {
  if (operand.kind == lang::RuleOperand::Kind::number) {
    out = operand.number;
    return true;
  }
  const Value* cell = cell_of(operand, one);
  if (!cell || cell->kind != Value::Kind::number) return false;
  out = cell->number;
  return true;
}

[[gnu::noinline]] double general_truth(const lang::RuleNode& node, One& one) {
  return truth(node.condition, one.judged);
}

// Out of line: it may call cos.
[[gnu::noinline]] double compare_truth(const lang::RuleNode& node, One& one) {
  double a, b, low, high;
  if (!number_of(node.left, one, a) || !number_of(node.right, one, b) ||
      !number_of(node.below, one, low) || !number_of(node.above, one, high)) {
    return truth(node.condition, one.judged);
  }
  return comparison_truth(node.comparison, node.negated, a, b, b, low, high);
}

inline double leaf_truth(const lang::RuleNode& node, One& one) {
  if (node.kind == lang::RuleNode::Kind::is_tag) {
    if (const Value* cell = cell_of(node.left, one)) [[likely]] {
      return tag_truth(cell->as_number(), node.negated);
    }
    return general_truth(node, one);
  }
  if (node.kind == lang::RuleNode::Kind::compare) return compare_truth(node, one);
  return general_truth(node, one);
}

// truth() of the condition a run of nodes was compiled from.
double run_truth(const lang::RuleCode& code, lang::RuleCode::Run run, One& one) {
  const lang::RuleNode* node = code.nodes.data() + run.first;
  if (run.count == 1) return leaf_truth(*node, one);
  double stack[lang::kMaxRuleStack] = {};
  int top = -1;
  for (const lang::RuleNode* end = node + run.count; node != end; ++node) {
    switch (node->kind) {
      case lang::RuleNode::Kind::both:
        --top;
        stack[top] = both_truth(stack[top], stack[top + 1]);
        break;
      case lang::RuleNode::Kind::either:
        --top;
        stack[top] = either_truth(stack[top], stack[top + 1]);
        break;
      case lang::RuleNode::Kind::negation:
        stack[top] = negation_truth(stack[top]);
        break;
      default:
        stack[++top] = leaf_truth(*node, one);
        break;
    }
  }
  return stack[0];
}

double factor_sum(const lang::RuleCode& code, const lang::RuleCode::Section& section, One& one) {
  double total = 0;
  for (std::uint32_t f = 0; f < section.factors_count; ++f) {
    const lang::RuleCode::Factor& factor = code.factors[section.factors_first + f];
    total += run_truth(code, factor.condition, one) * factor.influence;
  }
  return total;
}

// The weight of one candidate, as section_weight gives it.
double weigh_one(const lang::Rule& rule, One& one) {
  const lang::RuleCode& code = rule.code;
  double shared = 0;
  for (const lang::RuleCode::Section& section : code.sections) {
    if (section.shared) shared += factor_sum(code, section, one);
  }
  if (!rule.has_subsets) {
    double scale = code.sections.empty() ? 1 : code.sections.front().scale;
    return scale * shared;
  }
  for (const lang::RuleCode::Section& section : code.sections) {
    if (section.shared || section.subset.count == 0 ||
        run_truth(code, section.subset, one) < kHolds) {
      continue;
    }
    return section.scale * (shared + factor_sum(code, section, one));
  }
  return 0;
}

// The first cell of `owner`'s row in the table, or nullptr when it has none.
const Value* row_of(const PropertyTable& table, ObjectRef owner) {
  return owner.id == kNoId ? nullptr : table.find(owner, 0);
}

// The judge's row, or nullptr when it has none; sets `usable` when the compiled rule can judge
// in this table (else Rule::sections judges, by section_weight).
const Value* judge_row(const lang::Rule& rule, const PropertyTable& table, Id me, bool& usable) {
  const Value* row = row_of(table, {lang::ObjectKind::actor, me});
  usable = rule.code.compiled &&
           (rule.code.slots == 0 || (rule.code.slots <= table.slots && row != nullptr));
  return row;
}

// One candidate by the compiled rule, or the general way when the table holds no row for it.
double weigh_alone(const lang::Rule& rule, ObjectRef candidate, const Value* mine,
                   Context& context) {
  const PropertyTable& table = context.table();
  const Value* row = rule.code.slots > 0 ? row_of(table, candidate) : nullptr;
  if (rule.code.slots > 0 && !row) return section_weight(rule, candidate, context);
  One one{{context.env, context.me, candidate, context.random, context.scratch},
          {nullptr, mine, row},
          table};
  return weigh_one(rule, one);
}

}  // namespace

void rule_weights(const lang::Rule& rule, std::span<const ObjectRef> candidates,
                  std::span<double> weights, Context& context) {
  const lang::RuleCode& code = rule.code;
  const PropertyTable& table = context.table();
  bool usable;
  Reads reads{context, judge_row(rule, table, context.me, usable), table};
  if (!usable) {
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      weights[i] = section_weight(rule, candidates[i], context);
    }
    return;
  }
  if (code.effects || candidates.size() == 1) {
    // One by one, in order: what a condition does when judged must happen as it always has.
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      weights[i] = weigh_alone(rule, candidates[i], reads.mine, context);
    }
    return;
  }
  bool rows = code.slots > 0;
  const Value* block_rows[kBlock];
  for (std::size_t first = 0; first < candidates.size(); first += kBlock) {
    int count = static_cast<int>(std::min<std::size_t>(kBlock, candidates.size() - first));
    bool all_rows = true;
    for (int k = 0; k < count; ++k) {
      block_rows[k] = rows ? row_of(table, candidates[first + k]) : nullptr;
      all_rows = all_rows && (!rows || block_rows[k]);
    }
    if (all_rows) {
      weigh_block(rule, {&candidates[first], block_rows, count}, reads, &weights[first]);
      continue;
    }
    // Those the table holds no row for are judged the general way; the others together.
    ObjectRef some[kBlock];
    const Value* some_rows[kBlock];
    double some_weights[kBlock];
    std::size_t at[kBlock];  // where each of `some` is in `candidates`
    int some_count = 0;
    for (int k = 0; k < count; ++k) {
      if (!block_rows[k]) {
        weights[first + k] = section_weight(rule, candidates[first + k], context);
        continue;
      }
      some[some_count] = candidates[first + k];
      some_rows[some_count] = block_rows[k];
      at[some_count++] = first + k;
    }
    weigh_block(rule, {some, some_rows, some_count}, reads, some_weights);
    for (int k = 0; k < some_count; ++k) weights[at[k]] = some_weights[k];
  }
}

double rule_weight(const lang::Rule& rule, ObjectRef candidate, Context& context) {
  bool usable;
  const Value* mine = judge_row(rule, context.table(), context.me, usable);
  if (!usable) return section_weight(rule, candidate, context);
  return weigh_alone(rule, candidate, mine, context);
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

  const lang::Scene& scene = context.env.scene();
  const lang::Choice& choice = scene.choices[id];
  expand_candidates(choice.candidates, context, frame.candidates, frame.weights);
  auto warn = [&](std::string_view text) { context.env.emit({context.me, Event::Warning{text}}); };
  if (frame.candidates.empty()) {
    warn("'choose from' found no candidate");
    return std::nullopt;
  }
  std::vector<double>& weights = frame.weights;
  if (choice.rule != kNoId) {
    rule_weights(scene.rules[choice.rule], frame.candidates, weights, context);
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
  context.env.emit({context.me, Event::Choice{choice.rule, frame.candidates, weights,
                                              frame.candidates[picked]}});
  return frame.candidates[picked];
}

}  // namespace improv::mind
