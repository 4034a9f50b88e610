#include "mind/evaluator.h"

#include <algorithm>
#include <cmath>

#include "base/overloaded.h"
#include "mind/comparison.h"
#include "mind/decision.h"
#include "mind/fuzzy.h"

namespace improv::mind {

ObjectRef resolve_slow(const lang::Subject& subject, const Context& context) {
  switch (subject.kind) {
    case lang::SubjectKind::me:
      return {lang::ObjectKind::actor, context.me};
    case lang::SubjectKind::it:
      return context.it;
    case lang::SubjectKind::player:
      return context.env.player() == kNoId
                 ? ObjectRef{}
                 : ObjectRef{lang::ObjectKind::actor, context.env.player()};
    case lang::SubjectKind::object:
      return subject.object;
    case lang::SubjectKind::current: {
      Id script = context.env.running_script(context.me, subject.object.id);
      return script == kNoId ? ObjectRef{} : ObjectRef{lang::ObjectKind::script, script};
    }
  }
  return {};
}

namespace {

PropertyKey key_of(const lang::PropertyRef& ref, const Context& context) {
  PropertyKey key{resolve(ref.owner, context), ref.name, {}};
  if (ref.argument) key.argument = resolve(*ref.argument, context);
  return key;
}

// The value an instruction pushes, for the instructions that push one. Those that give 0 are the
// ones the table keeps out of values.
static_assert(!lang::info(lang::Op::noise).in_value && !lang::info(lang::Op::time).in_value &&
              !lang::info(lang::Op::native).in_value);
inline __attribute__((always_inline)) Value push(const lang::Program& program,
                                                 const lang::Instruction& in, Context& context) {
  using lang::Op;
  switch (in.op) {
    case Op::number:
      return Value::of(program.constants[in.index]);
    case Op::text:
      return Value::of(program.texts[in.index]);
    case Op::subject:
      return Value::of(resolve(program.subjects[in.index], context));
    case Op::property: {
      const lang::PropertyRef& ref = program.properties[in.index];
      if (!ref.argument) {
        ObjectRef owner = resolve(ref.owner, context);
        if (const Value* v = context.table().find(owner, ref.slot)) return *v;
      }
      return context.env.property(key_of(ref, context), context.me);
    }
    case Op::location: {
      auto where = context.env.location(resolve(program.subjects[in.index], context));
      return where ? Value::at(*where) : Value{};
    }
    case Op::choose: {
      auto picked = choose(program.choices[in.index], context);
      return picked ? Value::of(*picked) : Value{};
    }
    default:
      return Value::of(0.0);  // signals (noise, t, natives) live in actions only (opcodes.h)
  }
}

// Operator or function kOp on a stack of values: opcodes.h's kernel, reading each operand as a
// number.
template <lang::Op kOp>
inline __attribute__((always_inline)) int apply(Value* stack, int top) {
  return lang::apply<kOp>(
      stack, top, [](const Value& v) { return v.as_number(); },
      [](double x) { return Value::of(x); });
}

template <int kDepth>
Value run(const lang::Program& program, Context& context) {
  using lang::Op;
  Value stack[kDepth];
  int top = -1;
  for (const lang::Instruction& in : program.code) {
    switch (in.op) {
      case Op::negate:
        top = apply<Op::negate>(stack, top);
        break;
      case Op::add:
        top = apply<Op::add>(stack, top);
        break;
      case Op::subtract:
        top = apply<Op::subtract>(stack, top);
        break;
      case Op::multiply:
        top = apply<Op::multiply>(stack, top);
        break;
      case Op::divide:
        if (stack[top].as_number() == 0) {
          context.env.divided_by_zero(context.me, program.places[in.index]);
        }
        top = apply<Op::divide>(stack, top);
        break;
      case Op::sin:
        top = apply<Op::sin>(stack, top);
        break;
      case Op::cos:
        top = apply<Op::cos>(stack, top);
        break;
      case Op::abs:
        top = apply<Op::abs>(stack, top);
        break;
      case Op::min:
        top = apply<Op::min>(stack, top);
        break;
      case Op::max:
        top = apply<Op::max>(stack, top);
        break;
      case Op::clamp:
        top = apply<Op::clamp>(stack, top);
        break;
      default:
        stack[++top] = push(program, in, context);
        break;
    }
  }
  return top < 0 ? Value{} : stack[top];
}

}  // namespace

Value evaluate(const lang::Program& program, Context& context) {
  // Most conditions read one property or one number: no stack for those.
  if (program.code.size() == 1) return push(program, program.code[0], context);
  Value result;
  if (program.max_stack <= 4) {
    result = run<4>(program, context);
  } else if (program.max_stack <= lang::kMaxInterpolantStack) {
    result = run<lang::kMaxInterpolantStack>(program, context);
  } else {
    return {};  // deeper than any program the resolver makes
  }
  if (result.kind == Value::Kind::number && !std::isfinite(result.number)) result.number = 0;
  return result;
}

namespace {

// A position for a value that names a place or an actor, or is one.
std::optional<lang::Vec3> position_of(const Value& v, const Context& context) {
  if (v.kind == Value::Kind::position) return v.where();
  if (v.kind == Value::Kind::object) return context.env.location(v.object());
  return std::nullopt;
}

double spread_or(const lang::Program& program, Context& context, double otherwise) {
  if (program.empty()) return otherwise;
  return std::max(0.0, evaluate(program, context).as_number());
}

// The number an operand gives, read straight from the condition and the dense property table
// without building a Value: the hot path of decision rules. False when the operand is anything
// else, or its value is not a number.
inline bool fast_number(const lang::Operand& operand, const Context& context, double& out) {
  if (operand.kind == lang::Operand::Kind::number) {
    out = operand.number;
    return true;
  }
  if (operand.kind != lang::Operand::Kind::property) return false;
  const Value* v = context.table().find(resolve(operand.owner, context), operand.slot);
  if (!v || v->kind != Value::Kind::number) return false;
  out = v->number;
  return true;
}

// A comparison of numbers that are all flat operands, or false (the hot path of rules).
inline bool fast_compare(const lang::Condition::Compare& c, const Context& context, double& y) {
  double a, b, below = 0, above = 0;
  if (c.comparison == lang::Comparison::between || !fast_number(c.fast_left, context, a) ||
      !fast_number(c.fast_right, context, b) ||
      (!c.spread_below.empty() && !fast_number(c.fast_below, context, below)) ||
      (!c.spread_above.empty() && !fast_number(c.fast_above, context, above))) {
    return false;
  }
  y = comparison_truth(c.comparison, c.negated, a, b, b, below, above);
  return true;
}

double compare(const lang::Condition::Compare& c, Context& context) {
  double below = 0, above = 0;
  Value left = evaluate(c.left, context);
  Value right = evaluate(c.right, context);
  below = spread_or(c.spread_below, context, 0);
  above = spread_or(c.spread_above, context, 0);

  // Locations compare by distance: `my location equals center`. Without a spread they are equal
  // within kArrivalDistance; with `to within S` the truth is Appendix B's w(distance / S) from
  // the place itself, so that a wait for it ends within S/2 (LANGUAGE.md §14.4).
  if (left.kind == Value::Kind::position || right.kind == Value::Kind::position) {
    auto a = position_of(left, context), b = position_of(right, context);
    if (!a || !b) return crisp_truth(false, c.negated);
    double dx = a->x - b->x, dz = a->z - b->z, dy = a->y - b->y;
    double distance = std::sqrt(dx * dx + dy * dy + dz * dz);
    return above > 0
               ? comparison_truth<FuzzyComparison::equals>(c.negated, distance, 0, 0, 0, above)
               : comparison_truth<FuzzyComparison::equals>(c.negated, distance, 0, kArrivalDistance,
                                                           0, 0);
  }
  // Texts and objects are the same or not.
  if (left.kind == Value::Kind::text || right.kind == Value::Kind::text ||
      left.kind == Value::Kind::object || right.kind == Value::Kind::object) {
    return crisp_truth(left.kind == right.kind && left == right, c.negated);
  }
  const double low = right.as_number();
  const double high =
      c.comparison == lang::Comparison::between ? evaluate(c.right_high, context).as_number() : low;
  return comparison_truth(c.comparison, c.negated, left.as_number(), low, high, below, above);
}

}  // namespace

double truth(Id id, Context& context) {
  using C = lang::Condition;
  return std::visit(
      Overloaded{
          [&](const C::Both& c) { return both_truth(truth(c.a, context), truth(c.b, context)); },
          [&](const C::Either& c) {
            return either_truth(truth(c.a, context), truth(c.b, context));
          },
          [&](const C::Not& c) { return negation_truth(truth(c.operand, context)); },
          [&](const C::Plain& c) {
            Value v = evaluate(c.value, context);
            return v.kind == Value::Kind::number    ? v.number
                   : v.kind == Value::Kind::nothing ? 0
                                                    : 1;
          },
          [&](const C::Tag& c) {
            if (c.fast_subject.kind == lang::Operand::Kind::subject) {
              ObjectRef owner = resolve(c.fast_subject.owner, context);
              if (const Value* cell = context.table().find(owner, c.slot)) {
                return tag_truth(cell->as_number(), c.negated);
              }
            }
            Value subject = evaluate(c.subject, context);
            if (subject.kind != Value::Kind::object) return tag_truth(0, c.negated);
            const Value* cell = context.table().find(subject.object(), c.slot);
            Value tag =
                cell ? *cell : context.env.property({subject.object(), c.tag, {}}, context.me);
            return tag_truth(tag.as_number(), c.negated);
          },
          [&](const C::Native& c) {
            return context.env.native_condition(c.index, context.me, context.it);
          },
          [&](const C::Done& c) {
            return crisp_truth(context.env.done(context.me, c.what), c.negated);
          },
          [&](const C::Compare& c) {
            double y;
            if (fast_compare(c, context, y)) return y;
            return compare(c, context);
          },
      },
      context.env.scene().conditions[id].what);
}

}  // namespace improv::mind
