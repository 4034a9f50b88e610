#pragma once
// One visitor from several lambdas, for std::visit over a sum type:
//
//   std::visit(Overloaded{[](const Event::Say& say) { ... }, [](const auto&) { ... }}, what);

namespace improv {

template <class... Lambdas>
struct Overloaded : Lambdas... {
  using Lambdas::operator()...;
};

}  // namespace improv
