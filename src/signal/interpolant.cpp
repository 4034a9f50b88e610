#include "signal/interpolant.h"

#include <cmath>

#include "lang/opcodes.h"

namespace improv::signal {

// The instructions that give 0 below are those the table keeps out of interpolants.
static_assert(!lang::info(lang::Op::text).in_interpolant &&
              !lang::info(lang::Op::subject).in_interpolant &&
              !lang::info(lang::Op::location).in_interpolant &&
              !lang::info(lang::Op::choose).in_interpolant);

// Aligned to a cache line: its dispatch loop is the body step's hottest indirect branch, and
// left at whatever offset the link gives it, it measured up to 20 % slower a step from a change
// elsewhere in the program (bench/README.md, "Animation engine").
[[gnu::aligned(64)]] double evaluate_interpolant(const lang::Program& program,
                                                 const InterpolantInputs& inputs,
                                                 InterpolantFault* fault) {
  using lang::Op;
  if (program.max_stack > lang::kMaxInterpolantStack || program.code.empty()) return 0;
  double stack[lang::kMaxInterpolantStack];
  int top = -1;  // index of the top value
  for (const lang::Instruction& instruction : program.code) {
    switch (instruction.op) {
      case Op::number:
        stack[++top] = program.constants[instruction.index];
        break;
      case Op::noise:
        stack[++top] =
            inputs.noise && instruction.index < 10 ? inputs.noise[instruction.index] : 0.5;
        break;
      case Op::time:
        stack[++top] = inputs.t;
        break;
      case Op::property:
        stack[++top] = inputs.properties ? inputs.properties[instruction.index] : 0;
        break;
      // Operators and functions: opcodes.h's kernel, on this stack of numbers.
      case Op::negate:
        top = lang::apply<Op::negate>(stack, top);
        break;
      case Op::add:
        top = lang::apply<Op::add>(stack, top);
        break;
      case Op::subtract:
        top = lang::apply<Op::subtract>(stack, top);
        break;
      case Op::multiply:
        top = lang::apply<Op::multiply>(stack, top);
        break;
      case Op::divide:
        if (stack[top] == 0 && fault) fault->divided_by_zero = &program.places[instruction.index];
        top = lang::apply<Op::divide>(stack, top);
        break;
      case Op::sin:
        top = lang::apply<Op::sin>(stack, top);
        break;
      case Op::cos:
        top = lang::apply<Op::cos>(stack, top);
        break;
      case Op::abs:
        top = lang::apply<Op::abs>(stack, top);
        break;
      case Op::min:
        top = lang::apply<Op::min>(stack, top);
        break;
      case Op::max:
        top = lang::apply<Op::max>(stack, top);
        break;
      case Op::clamp:
        top = lang::apply<Op::clamp>(stack, top);
        break;
      case Op::native: {
        const lang::NativeSignal& signal = program.natives[instruction.index];
        top -= static_cast<int>(signal.arity);
        double value = signal.call ? signal.call(signal.context, &stack[top + 1], signal.arity) : 0;
        stack[++top] = std::isfinite(value) ? value : 0;
        break;
      }
      case Op::text:
      case Op::subject:
      case Op::location:
      case Op::choose:
        return 0;  // not numbers, so never in an interpolant (opcodes.h): a guard
    }
  }
  double value = top >= 0 ? stack[top] : 0;
  return std::isfinite(value) ? value : 0;
}

}  // namespace improv::signal
