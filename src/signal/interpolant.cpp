#include "signal/interpolant.h"

#include <algorithm>
#include <cmath>

namespace improv::signal {

double evaluate_interpolant(const lang::Program& program, const InterpolantInputs& inputs) {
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
      case Op::negate:
        stack[top] = -stack[top];
        break;
      case Op::sin:
        stack[top] = std::sin(stack[top]);
        break;
      case Op::cos:
        stack[top] = std::cos(stack[top]);
        break;
      case Op::abs:
        stack[top] = std::abs(stack[top]);
        break;
      case Op::add:
        --top;
        stack[top] += stack[top + 1];
        break;
      case Op::subtract:
        --top;
        stack[top] -= stack[top + 1];
        break;
      case Op::multiply:
        --top;
        stack[top] *= stack[top + 1];
        break;
      case Op::divide:
        --top;
        stack[top] = stack[top + 1] == 0 ? 0 : stack[top] / stack[top + 1];
        break;
      case Op::min:
        --top;
        stack[top] = std::min(stack[top], stack[top + 1]);
        break;
      case Op::max:
        --top;
        stack[top] = std::max(stack[top], stack[top + 1]);
        break;
      case Op::clamp:
        top -= 2;
        stack[top] = std::clamp(stack[top], std::min(stack[top + 1], stack[top + 2]),
                                std::max(stack[top + 1], stack[top + 2]));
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
        return 0;
    }
  }
  double value = top >= 0 ? stack[top] : 0;
  return std::isfinite(value) ? value : 0;
}

}  // namespace improv::signal
