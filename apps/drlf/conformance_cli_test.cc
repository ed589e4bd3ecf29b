// The front ends' conformance, on the command line's side: every input of the one table
// (src/drlf/view/testdata/conformance.json) given as a flag and as a view file, accepted or
// refused as the table says, and refused with the same message apart from how each names the
// field (the flag its schema row gives; the view file's path). python/tests/test_conformance.py
// feeds the same table to Python, viewer_test.cc to the viewer's scripted session.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_testing.h"
#include "drlf/view/schema.h"

namespace drlf {
namespace {

using Json = nlohmann::json;

class ConformanceTest : public testing::CliFixture<ConformanceTest> {};

Json Table() {
  std::ifstream in(DRLF_CONFORMANCE_TABLE);
  EXPECT_TRUE(in) << DRLF_CONFORMANCE_TABLE;
  return Json::parse(in)["inputs"];
}

// The value as a command line gives it.
std::string FlagText(const Json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// A view file holding the input: the field at its path, inside the focus it belongs to.
Json ViewJson(const Json& input) {
  const std::string path = input["field"];
  Json view = {{"drlf_view", 1}};
  const size_t dot = path.find('.');
  const std::string group = dot == std::string::npos ? "" : path.substr(0, dot);
  const std::string key = dot == std::string::npos ? path : path.substr(dot + 1);
  if (group.empty()) {
    view[key] = input["value"];
    return view;
  }
  Json& g = view[group];
  if (group == "focus") {
    if (input.value("plane_set", false))
      g = {{"type", "plane_set"}, {"depths", {10, 100}}, {"count", 4}};
    else
      g = {{"type", key}};
  }
  g[key] = input["value"];
  return view;
}

// The message after the name: "--aperture-size: expected ..." -> "expected ...".
std::string After(const std::string& err, const std::string& name) {
  const std::string prefix = "drlf: error: " + name + ": ";
  const size_t at = err.find(prefix);
  if (at == std::string::npos) return "<" + err + " does not name " + name + ">";
  std::string m = err.substr(at + prefix.size());
  while (!m.empty() && (m.back() == '\n' || m.back() == '\r')) m.pop_back();
  return m;
}

TEST_F(ConformanceTest, FlagsAndViewFilesAcceptAndRefuseTheSameInputsWithTheSameMessages) {
  const Json table = Table();
  ASSERT_GT(table.size(), 50u);
  int refused = 0;
  for (size_t i = 0; i < table.size(); ++i) {
    const Json& input = table[i];
    const std::string path = input["field"];
    SCOPED_TRACE(::testing::Message() << "input " << i << ": " << input.dump());
    const SchemaField* field = FindField(Schema::kView, path);
    ASSERT_NE(field, nullptr) << "no schema row " << path;
    ASSERT_FALSE(field->flag.empty());
    const bool accept = input["accept"];

    const std::string context = input.value("plane_set", false) ? "--focus-planes 10:100:4 " : "";
    const testing::CommandResult flag =
        Run("-q render tiny -o out.png --dry-run " + context + std::string(field->flag) + "='" +
            FlagText(input["value"]) + "'");
    const std::string file = "conformance_" + std::to_string(i) + ".json";
    {
      std::ofstream out(Path(file));
      out << ViewJson(input).dump(2);
    }
    const testing::CommandResult view = Run("-q render tiny -o out.png --dry-run --view " + file);
    std::filesystem::remove(Path(file));

    EXPECT_EQ(flag.status == 0, accept) << flag.err;
    EXPECT_EQ(view.status == 0, accept) << view.err;
    if (!accept && flag.status != 0 && view.status != 0) {
      ++refused;
      EXPECT_EQ(After(flag.err, std::string(field->flag)), After(view.err, file + ": " + path));
      // A refused value is one line, and the command's failure (1 or 2, never a crash).
      EXPECT_TRUE(flag.status == 1 || flag.status == 2) << flag.err;
      EXPECT_EQ(std::count(flag.err.begin(), flag.err.end(), '\n'), 1) << flag.err;
    }
    EXPECT_FALSE(std::filesystem::exists(Path("out.png"))) << "--dry-run wrote its output";
  }
  EXPECT_GT(refused, 20);
}

// The text between "<!-- schema:SET" and "<!-- /schema:SET -->" of a docs page.
std::string DocsTable(const std::string& page, const std::string& set) {
  std::ifstream in(std::string(DRLF_DOCS_DIR) + "/" + page);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t open = text.find("<!-- schema:" + set);
  const size_t close = text.find("<!-- /schema:" + set + " -->");
  if (open == std::string::npos || close == std::string::npos)
    return "<no markers in " + page + ">";
  const size_t start = text.find('\n', open) + 1;
  return text.substr(start, close - start);
}

TEST_F(ConformanceTest, TheDocsTablesAreTheSchema) {
  // The docs show `drlf schema SET` for every set: a field added to the schema and not to the
  // docs fails here (paste the command's output between the markers), and so does a new set.
  const std::map<std::string, std::string> docs = {{"view", "view.md"},
                                                   {"depth", "cli.md"},
                                                   {"autofocus", "cli.md"},
                                                   {"integral", "integral.md"},
                                                   {"export", "web.md"}};
  for (const auto& n : kSchemaNames.names) {
    const std::string set(n.name);
    ASSERT_TRUE(docs.count(set)) << "no docs page for the schema set " << set;
    const testing::CommandResult r = Run("schema " + set);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(DocsTable(docs.at(set), set), r.out) << set;
  }
  const testing::CommandResult view = Run("schema view");
  EXPECT_NE(view.out.find("| `aperture.size` | `--aperture-size` | `aperture_size` |"),
            std::string::npos)
      << view.out;
}

}  // namespace
}  // namespace drlf
