#pragma once
// Runs a compiled interpolant: the time-varying expression that picks, at each update cycle,
// where in its interval a DOF is ("Defining Actions"). Numbers only; no allocation, no names.

#include "lang/scene.h"

namespace improv::signal {

// What an interpolant may read while it runs. The caller owns every array.
struct InterpolantInputs {
  double t = 0;                        // seconds since the action instance started
  const float* noise = nullptr;        // N0..N9 of this action instance at t: 10 values in [0, 1]
  const double* properties = nullptr;  // the values of program.properties, in order
};

// What went wrong while an interpolant ran, for a warning.
struct InterpolantFault {
  const SourcePos* divided_by_zero = nullptr;  // where it divided by zero, if it did
};

// The value of `program` (compiled by the resolver in interpolant context). A program that
// reads what interpolants may not (texts, places, choices) or is deeper than
// lang::kMaxInterpolantStack yields 0; the resolver rejects such programs, so this only guards.
// Division by zero yields 0 rather than infinity, so one bad expression cannot fling a limb;
// `fault`, when given, is told where.
double evaluate_interpolant(const lang::Program& program, const InterpolantInputs& inputs,
                            InterpolantFault* fault = nullptr);

}  // namespace improv::signal
