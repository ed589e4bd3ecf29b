// drlf schema [view|depth|autofocus|integral|export]: the schema every front end reads
// (view/schema.h) as a Markdown table (the tables of docs/view.md and docs/cli.md are this output;
// a test keeps them equal) or JSON.

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "drlf/view/schema.h"

namespace drlf::cli {
namespace {

struct SchemaCommandOptions {
  std::string set = "view";
  bool json = false;
};

nlohmann::ordered_json SchemaJson(Schema schema) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const SchemaField& f : SchemaFields(schema)) {
    nlohmann::ordered_json r = {{"path", f.path},
                                {"flag", f.flag},
                                {"keyword", f.keyword},
                                {"default", f.default_text},
                                {"help", f.help}};
    if (f.spec) {
      r["range"] = f.spec->RangeText();
      r["unit"] = f.spec->unit;
    }
    if (f.kind == FieldKind::kEnum) r["names"] = f.names;
    if (f.has_widget()) r["widget"] = {f.widget_lo, f.widget_hi, f.widget_log};
    rows.push_back(r);
  }
  return rows;
}

void RunSchema(const SchemaCommandOptions& opt) {
  const auto schema = kSchemaNames.Find(opt.set);
  if (!schema) ThrowUsageError("SET: expected {}, got '{}'", kSchemaNames.Choices(), opt.set);
  const std::string text = opt.json ? SchemaJson(*schema).dump(2) + "\n" : SchemaMarkdown(*schema);
  std::fputs(text.c_str(), stdout);
}

}  // namespace

Command AddSchemaCommand(CLI::App& parent) {
  auto [app, opt] = NewSubcommand<SchemaCommandOptions>(
      parent, "schema",
      "Print the fields of a view (view) or of a command's options (depth, autofocus, integral, "
      "export): "
      "path in view.json, flag, Python keyword, default, range and names; what every front end "
      "reads");
  app->add_option("SET", opt->set, kSchemaNames.Choices())->default_str("view");
  app->add_flag("--json", opt->json, "JSON instead of a Markdown table");
  app->footer(R"(Examples:
  drlf schema                 # the table of docs/view.md
  drlf schema depth --json)");
  return {app, [opt = opt] { RunSchema(*opt); }};
}

}  // namespace drlf::cli
