// Decision rules compiled flat at load (lang::RuleCode, scene.h), for the behavior engine's hot
// path: each factor and subset condition becomes postfix nodes over table slots.

#include <optional>

#include "lang/scene.h"

namespace improv::lang {

namespace {

// Judging the condition may have effects, or depend on the order its parts are judged in: an
// instruction with effects inside one of its programs (opcodes.h: a `choose` draws from the
// actor's generator and reports a choice), and a native condition runs the program's own code.
// Past `depth` nested conditions, assumed.
bool has_effects(const Scene& scene, Id id, int depth) {
  if (id >= scene.conditions.size() || depth > 64) return true;
  const Condition& c = scene.conditions[id];
  switch (c.kind) {
    case ConditionKind::native:
      return true;
    case ConditionKind::both:
    case ConditionKind::either:
      return has_effects(scene, c.a, depth + 1) || has_effects(scene, c.b, depth + 1);
    case ConditionKind::negation:
      return has_effects(scene, c.a, depth + 1);
    default:
      break;
  }
  for (const Program* program :
       {&c.left, &c.right, &c.right_high, &c.spread_below, &c.spread_above}) {
    for (const Instruction& in : program->code) {
      if (info(in.op).effects) return true;
    }
  }
  return false;
}

// The flat form of an operand that is a number or a property of me, it or a named object.
std::optional<RuleOperand> rule_operand(const Operand& operand, const Program& program) {
  RuleOperand out;
  if (program.empty()) return out;  // an absent spread: 0
  if (operand.kind == Operand::Kind::number) {
    out.number = operand.number;
    return out;
  }
  if (operand.kind != Operand::Kind::property || operand.slot == Scene::kNoSlot) {
    return std::nullopt;
  }
  out.slot = operand.slot;
  switch (operand.owner.kind) {
    case SubjectKind::me:
      out.kind = RuleOperand::Kind::mine;
      return out;
    case SubjectKind::it:
      out.kind = RuleOperand::Kind::its;
      return out;
    case SubjectKind::object:
      out.kind = RuleOperand::Kind::object;
      out.object = operand.owner.object;
      return out;
    default:
      return std::nullopt;  // the player or a current script: resolved as the rule runs
  }
}

// The node that judges condition `id` as a leaf, or a Kind::condition node.
RuleNode leaf(const Scene& scene, Id id) {
  RuleNode node;
  node.condition = id;
  if (id >= scene.conditions.size()) return node;
  const Condition& c = scene.conditions[id];
  node.negated = c.negated;
  if (c.kind == ConditionKind::equals || c.kind == ConditionKind::greater_than ||
      c.kind == ConditionKind::less_than) {
    auto left = rule_operand(c.fast_left, c.left);
    auto right = rule_operand(c.fast_right, c.right);
    auto below = rule_operand(c.fast_below, c.spread_below);
    auto above = rule_operand(c.fast_above, c.spread_above);
    if (c.left.empty() || c.right.empty() || !left || !right || !below || !above) return node;
    node.kind = RuleNode::Kind::compare;
    node.comparison = c.kind;
    node.left = *left, node.right = *right, node.below = *below, node.above = *above;
  } else if (c.kind == ConditionKind::is_tag && c.fast_left.kind == Operand::Kind::subject) {
    Operand owner = c.fast_left;
    owner.kind = Operand::Kind::property;
    owner.slot = c.tag_slot;
    auto left = rule_operand(owner, c.left);
    if (!left || c.left.empty()) return node;
    node.kind = RuleNode::Kind::is_tag;
    node.left = *left;
  }
  return node;
}

// Appends the postfix nodes that judge condition `id`; returns the stack of truths they need.
std::uint32_t append(const Scene& scene, Id id, std::vector<RuleNode>& nodes) {
  const Condition* c = id < scene.conditions.size() ? &scene.conditions[id] : nullptr;
  bool compound = c && (c->kind == ConditionKind::both || c->kind == ConditionKind::either ||
                        c->kind == ConditionKind::negation);
  if (!compound || has_effects(scene, id, 0)) {
    nodes.push_back(leaf(scene, id));
    return 1;
  }
  std::uint32_t depth = append(scene, c->a, nodes);
  if (c->kind != ConditionKind::negation) depth = std::max(depth, 1 + append(scene, c->b, nodes));
  RuleNode node;
  node.condition = id;
  node.kind = c->kind == ConditionKind::both     ? RuleNode::Kind::both
              : c->kind == ConditionKind::either ? RuleNode::Kind::either
                                                 : RuleNode::Kind::negation;
  nodes.push_back(node);
  return depth;
}

// The run of nodes that judges condition `id`: one Kind::condition node when it is deeper than
// kMaxRuleStack.
RuleCode::Run append_run(const Scene& scene, Id id, std::vector<RuleNode>& nodes) {
  RuleCode::Run run{static_cast<std::uint32_t>(nodes.size()), 0};
  if (append(scene, id, nodes) > kMaxRuleStack) {
    nodes.resize(run.first);
    RuleNode node;
    node.condition = id;
    nodes.push_back(node);
  }
  run.count = static_cast<std::uint32_t>(nodes.size()) - run.first;
  return run;
}

}  // namespace

RuleCode compile_rule(const Scene& scene, const Rule& rule) {
  RuleCode code;
  for (const RuleSection& section : rule.sections) {
    RuleCode::Section out;
    out.shared = section.subset == kNoId;
    out.scale = section.scale;
    if (!out.shared && section.subset < scene.subsets.size() &&
        scene.subsets[section.subset].condition != kNoId) {
      out.subset = append_run(scene, scene.subsets[section.subset].condition, code.nodes);
    }
    out.factors_first = static_cast<std::uint32_t>(code.factors.size());
    for (const auto& [condition, influence] : section.factors) {
      code.factors.push_back({append_run(scene, condition, code.nodes), influence});
    }
    out.factors_count = static_cast<std::uint32_t>(code.factors.size()) - out.factors_first;
    code.sections.push_back(out);
  }
  for (const RuleNode& node : code.nodes) {
    if (node.kind == RuleNode::Kind::condition && has_effects(scene, node.condition, 0)) {
      code.effects = true;
    }
    for (const RuleOperand* operand : {&node.left, &node.right, &node.below, &node.above}) {
      if (node.kind != RuleNode::Kind::compare && operand != &node.left) continue;
      if (node.kind != RuleNode::Kind::compare && node.kind != RuleNode::Kind::is_tag) continue;
      if (operand->kind == RuleOperand::Kind::mine || operand->kind == RuleOperand::Kind::its) {
        code.slots = std::max(code.slots, operand->slot + 1);
      }
    }
  }
  code.compiled = true;
  return code;
}

}  // namespace improv::lang
