#include "flags_schema.h"

#include "cli_errors.h"
#include "cli_parse.h"

namespace drlf::cli {

CLI::Option* AddFieldFlag(CLI::App* app, const SchemaField& field, bool* value) {
  CLI::Option* o = app->add_flag(std::string(field.flag), *value, std::string(field.help));
  if (!field.group.empty()) o->group(std::string(field.group));
  return o;
}

double ParseFieldNumber(const std::string& flag, const std::string& text) {
  const auto v = ToDouble(text);
  if (!v) ThrowUsageError("{}: expected a number, got '{}'", flag, text);
  return *v;
}

int ParseFieldInteger(const std::string& flag, const std::string& text, const ParameterSpec& spec) {
  const double v = ParseFieldNumber(flag, text);
  try {
    return spec.CheckedInt(v);
  } catch (const ParameterError& e) {
    throw UsageError(flag + ": " + e.message());
  }
}

}  // namespace drlf::cli
