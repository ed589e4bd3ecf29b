#pragma once
// Flags registered from their schema rows (view/schema.h): the row gives the flag, its help, value
// name, default and help group, so `drlf --help`, docs/cli.md, the view file and Python say the
// same. Values of checked fields are parsed loosely (any number, 'inf', 'nan') so that the range
// check and its message are the library's, the same in every front end.

#include <CLI/CLI.hpp>

#include <string>

#include "drlf/view/schema.h"

namespace drlf::cli {

// An option for the row (its flag; or `flag` when the row's field has several flags), into a
// string or a list of strings (a repeatable flag).
template <typename T>
CLI::Option* AddFieldOption(CLI::App* app, const SchemaField& field, T* value,
                            std::string_view flag = {}) {
  CLI::Option* o = app->add_option(std::string(flag.empty() ? field.flag : flag), *value,
                                   std::string(field.help));
  if (!field.type_name.empty()) o->type_name(std::string(field.type_name));
  if (!field.default_text.empty()) o->default_str(field.default_text);
  if (!field.group.empty()) o->group(std::string(field.group));
  return o;
}
// An on/off flag for the row.
CLI::Option* AddFieldFlag(CLI::App* app, const SchemaField& field, bool* value);
// The rows of a set by path.
inline const SchemaField& ViewField(std::string_view path) { return Field(Schema::kView, path); }
inline const SchemaField& DepthField(std::string_view path) { return Field(Schema::kDepth, path); }

// A number for a field the library checks: any number, 'inf' or 'nan' (UsageError naming the flag
// for text that is no number).
double ParseFieldNumber(const std::string& flag, const std::string& text);
// The same for an integer field: the spec's check (ParameterError naming the spec's parameter,
// which the command reports in flag terms), then the whole number.
int ParseFieldInteger(const std::string& flag, const std::string& text, const ParameterSpec& spec);
// An enum field's value by its table: ParameterError naming the row's path.
template <typename E, size_t N>
E ParseFieldEnum(const SchemaField& field, const EnumNames<E, N>& names, const std::string& text) {
  return names.Parse(text, std::string(field.path));
}

}  // namespace drlf::cli
