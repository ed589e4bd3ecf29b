#include "drlf/util/parameter.h"

#include <fmt/format.h>

namespace drlf {

std::string ParameterSpec::RangeText() const {
  const NumberRange& r = range;
  std::string text;
  if (integer)
    text = fmt::format("{:g}..{:g}", r.lo, r.hi);
  else
    text = fmt::format("{}{:g}, {:g}{}", r.lo_open ? '(' : '[', r.lo, r.hi, r.hi_open ? ')' : ']');
  if (r.infinity) text += " or inf";
  return text;
}

std::string ParameterSpec::Expected() const {
  const std::string unit_text = unit.empty() ? "" : " " + std::string(unit);
  if (integer) return fmt::format("expected {}{}", RangeText(), unit_text);
  return fmt::format("expected {} in {}{}{}", noun, RangeText(), unit_text,
                     range.nonzero ? " but not 0" : "");
}

std::string ParameterSpec::Refusal(double value) const {
  return fmt::format("{}, got {}", Expected(), value);
}

void ParameterSpec::Check(double value) const { Check(value, std::string(name)); }

void ParameterSpec::Check(double value, const std::string& as) const {
  if (!Accepts(value)) throw ParameterError(as, Refusal(value));
}

}  // namespace drlf
