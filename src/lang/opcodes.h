#pragma once
// The instruction set of expression programs in one table, as Lua's lopcodes.h: every
// instruction's name, what its index refers to, how many values it takes off the stack, where it
// may run and whether running it has effects. The resolver compiles calls from it (which
// functions there are, and how many arguments each takes), stack_depth() and the rule compiler
// read it, and both interpreters — signal/interpolant.cpp (numbers, on the body's hot path) and
// mind/evaluator.cpp (values, for scripts and rules) — run every operator and function through
// the one kernel below, so what an instruction means is written once.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string_view>

namespace improv::lang {

// One instruction of an expression program: a stack machine over values. Programs are compiled
// once at load; evaluating one reads no names. Each instruction takes its arity's values off the
// stack and puts one back.
enum class Op : std::uint8_t {
  number,    // push constants[index]
  text,      // push the string `symbol`
  subject,   // push subjects[index] (an object reference)
  property,  // push the property `properties[index]`
  location,  // push the location of subjects[index]
  noise,     // push N<index> of this action instance
  time,      // push t, seconds since the action instance started
  negate,
  add,
  subtract,
  multiply,
  divide,
  sin,
  cos,
  abs,
  min,
  max,
  clamp,
  choose,  // push what choices[index] picks (an object reference)
  native,  // pop natives[index].arity values, push the native signal's value
};

struct Instruction {
  Op op = Op::number;
  std::uint32_t index = 0;  // what OpInfo::operand says, of its Program
};

// What an instruction's index refers to.
enum class OpOperand : std::uint8_t {
  none,      // nothing: the index is 0
  constant,  // Program::constants
  text,      // Program::texts
  subject,   // Program::subjects
  property,  // Program::properties
  octave,    // which noise, 0 to 9 (N0 … N9)
  choice,    // Program::choices
  native,    // Program::natives
};

// Arity of an instruction whose operands are counted by the native signal it calls
// (Program::natives[index].arity).
inline constexpr std::uint8_t kNativeArity = 0xff;

struct OpInfo {
  Op op = Op::number;
  std::string_view name;  // a function's name as an author calls it (sin); else the Op's
  OpOperand operand = OpOperand::none;  // what Instruction::index refers to
  std::uint8_t arity = 0;      // values it takes off the stack (it puts one back); or kNativeArity
  bool call = false;           // a built-in function, written name(arguments)
  bool in_value = true;        // may run in a value: scripts, conditions, decision rules
  bool in_interpolant = true;  // may run in an interpolant: numbers only, on the body's hot path
  bool effects = false;        // running it draws from the actor's generator or runs C++ code
};

// One row per Op, in the order of Op. Where an instruction may not run, the resolver never emits
// it, and the interpreter that meets one anyway gives 0 (a guard).
inline constexpr OpInfo kOpcodes[] = {
    {.op = Op::number, .name = "number", .operand = OpOperand::constant},
    {.op = Op::text, .name = "text", .operand = OpOperand::text, .in_interpolant = false},
    {.op = Op::subject, .name = "subject", .operand = OpOperand::subject, .in_interpolant = false},
    {.op = Op::property, .name = "property", .operand = OpOperand::property},
    {.op = Op::location,
     .name = "location",
     .operand = OpOperand::subject,
     .in_interpolant = false},
    {.op = Op::noise, .name = "noise", .operand = OpOperand::octave, .in_value = false},
    {.op = Op::time, .name = "time", .in_value = false},
    {.op = Op::negate, .name = "negate", .arity = 1},
    {.op = Op::add, .name = "add", .arity = 2},
    {.op = Op::subtract, .name = "subtract", .arity = 2},
    {.op = Op::multiply, .name = "multiply", .arity = 2},
    {.op = Op::divide, .name = "divide", .arity = 2},
    {.op = Op::sin, .name = "sin", .arity = 1, .call = true},
    {.op = Op::cos, .name = "cos", .arity = 1, .call = true},
    {.op = Op::abs, .name = "abs", .arity = 1, .call = true},
    {.op = Op::min, .name = "min", .arity = 2, .call = true},
    {.op = Op::max, .name = "max", .arity = 2, .call = true},
    {.op = Op::clamp, .name = "clamp", .arity = 3, .call = true},
    {.op = Op::choose,
     .name = "choose",
     .operand = OpOperand::choice,
     .in_interpolant = false,
     .effects = true},
    {.op = Op::native,
     .name = "native",
     .operand = OpOperand::native,
     .arity = kNativeArity,
     .in_value = false,
     .effects = true},
};
inline constexpr std::size_t kOpCount = std::size(kOpcodes);

consteval bool opcodes_in_order() {
  for (std::size_t i = 0; i < kOpCount; ++i) {
    if (kOpcodes[i].op != static_cast<Op>(i)) return false;
  }
  return kOpcodes[kOpCount - 1].op == Op::native;  // the last Op
}
static_assert(opcodes_in_order(), "kOpcodes holds one row per Op, in the order of Op");

constexpr const OpInfo& info(Op op) { return kOpcodes[static_cast<std::size_t>(op)]; }

// The built-in function an author calls `name` (sin, cos, abs, min, max, clamp), or nullptr.
constexpr const OpInfo* function_named(std::string_view name) {
  for (const OpInfo& row : kOpcodes) {
    if (row.call && row.name == name) return &row;
  }
  return nullptr;
}

// --- the kernel: what each operator and function computes --------------------------------------

// Operator or function kOp (negate … clamp) of its operands x, deepest first (info(kOp).arity of
// them). Division by zero gives 0 rather than infinity, so one bad expression cannot fling a
// limb; clamp takes its bounds in either order.
template <Op kOp>
[[gnu::always_inline]] inline double compute(const double* x) {
  if constexpr (kOp == Op::negate) {
    return -x[0];
  } else if constexpr (kOp == Op::add) {
    return x[0] + x[1];
  } else if constexpr (kOp == Op::subtract) {
    return x[0] - x[1];
  } else if constexpr (kOp == Op::multiply) {
    return x[0] * x[1];
  } else if constexpr (kOp == Op::divide) {
    return x[1] == 0 ? 0 : x[0] / x[1];
  } else if constexpr (kOp == Op::sin) {
    return std::sin(x[0]);
  } else if constexpr (kOp == Op::cos) {
    return std::cos(x[0]);
  } else if constexpr (kOp == Op::abs) {
    return std::abs(x[0]);
  } else if constexpr (kOp == Op::min) {
    return std::min(x[0], x[1]);
  } else if constexpr (kOp == Op::max) {
    return std::max(x[0], x[1]);
  } else {
    static_assert(kOp == Op::clamp, "compute() is for operators and functions only");
    return std::clamp(x[0], std::min(x[1], x[2]), std::max(x[1], x[2]));
  }
}

// Reads a double stack's values as they are.
struct AsNumber {
  double operator()(double x) const { return x; }
};

// Runs operator or function kOp on a value stack whose top is stack[top]: takes its operands off
// and puts its result where the first was; returns the new top. `number` reads a stack value as a
// number and `make` makes a stack value of one (both as they are, for a stack of doubles).
template <Op kOp, typename Value, typename Number = AsNumber, typename Make = AsNumber>
[[gnu::always_inline]] inline int apply(Value* stack, int top, Number number = {}, Make make = {}) {
  constexpr int kArity = info(kOp).arity;
  static_assert(info(kOp).operand == OpOperand::none && kArity >= 1 && kArity <= 3,
                "apply() is for operators and functions only");
  top -= kArity - 1;
  double x[kArity];
  for (int i = 0; i < kArity; ++i) x[i] = number(stack[top + i]);
  stack[top] = make(compute<kOp>(x));
  return top;
}

}  // namespace improv::lang
