#pragma once
// Natives: commands, conditions and interpolant signals that a C++ program adds to the language,
// so that scripts use them by name like built-ins (the paper's language "is written as an
// extension of the system language"). The front end needs only their names and, for signals,
// the function to call; the public API (include/improv/extensions.h) builds them.

#include <cstddef>
#include <string>
#include <vector>

namespace improv::lang {

// An interpolant signal: `heartbeat(t)` in an action line. Called on the body's hot path, so it
// is a plain function pointer with a context; it must not allocate.
struct NativeSignal {
  std::string name;
  std::size_t arity = 1;
  double (*call)(const void* context, const double* arguments, std::size_t count) = nullptr;
  const void* context = nullptr;
};

struct Natives {
  std::vector<std::string> commands;    // "look around": a clause command; index = position
  std::vector<std::string> conditions;  // "sun is up": a condition; index = position
  std::vector<NativeSignal> signals;
};

}  // namespace improv::lang
