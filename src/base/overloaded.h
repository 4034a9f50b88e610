#pragma once
// One visitor from several lambdas, for std::visit over a sum type:
//
//   std::visit(Overloaded{[](const Event::Say& say) { ... }, [](const auto&) { ... }}, what);

namespace improv {

template <class... Lambdas>
struct Overloaded : Lambdas... {
  using Lambdas::operator()...;
};
// Spelled out for compilers without aggregate deduction (clang 14, which builds the fuzzers).
template <class... Lambdas>
Overloaded(Lambdas...) -> Overloaded<Lambdas...>;

}  // namespace improv
