#pragma once
// An overload set of lambdas for std::visit, so that every alternative of a variant is handled
// where it is visited: a new alternative without a lambda is a compile error, not a silent
// fall-through (pbrt-v4's TaggedPointer::Dispatch does the same for its closed families).
//
//   std::visit(Overloaded{[](const FocusDepth& f) { ... }, [](const FocusMap& f) { ... }}, focus);

namespace drlf {

template <typename... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <typename... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace drlf
