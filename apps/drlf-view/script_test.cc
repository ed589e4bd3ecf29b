#include "script.h"

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>
#include <string>

#include "drlf/util/error.h"
#include "keymap.h"

namespace drlf::viewer {
namespace {

using T = ScriptEvent::Type;

TEST(Script, ExpandsADragIntoPressMovesAndRelease) {
  const auto e =
      ParseScript(R"([{"drag": [[10, 20], [30, 0]], "mods": ["shift"], "steps": 4}])", "a.json");
  ASSERT_EQ(e.size(), 6u);
  EXPECT_EQ(e[0].type, T::kPress);
  EXPECT_EQ(e[0].button, GLFW_MOUSE_BUTTON_LEFT);
  EXPECT_EQ(e[0].mods, GLFW_MOD_SHIFT);
  EXPECT_EQ(e[2].type, T::kMove);
  EXPECT_DOUBLE_EQ(e[2].x, 20);
  EXPECT_DOUBLE_EQ(e[2].y, 10);
  EXPECT_EQ(e[4].type, T::kMove);
  EXPECT_DOUBLE_EQ(e[4].x, 30);
  EXPECT_EQ(e[5].type, T::kRelease);
}

TEST(Script, AHoverIsOneCursorMoveWithNoButton) {
  const auto e = ParseScript(R"([{"hover": [12, 34]}])", "a.json");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].type, T::kMove);
  EXPECT_DOUBLE_EQ(e[0].x, 12);
  EXPECT_DOUBLE_EQ(e[0].y, 34);
  EXPECT_THROW(ParseScript(R"([{"hover": [1]}])", "a.json"), InputError);
}

TEST(Script, ReadsEveryKindOfAction) {
  const auto e = ParseScript(
      R"([{"click": [5, 6], "button": "right"}, {"scroll": -2, "mods": ["ctrl"]},
          {"key": "F1"}, {"key": "w", "repeat": 3}, {"drop": ["x", "y"]}, {"wait": 50},
          {"wait": "exact"}])",
      "a.json");
  ASSERT_EQ(e.size(), 10u);
  EXPECT_EQ(e[0].button, GLFW_MOUSE_BUTTON_RIGHT);
  EXPECT_EQ(e[2].type, T::kScroll);
  EXPECT_EQ(e[2].mods, GLFW_MOD_CONTROL);
  EXPECT_EQ(e[3].key, GLFW_KEY_F1);
  EXPECT_EQ(e[4].key, GLFW_KEY_W);
  EXPECT_EQ(e[6].key, GLFW_KEY_W);
  EXPECT_EQ(e[7].paths.size(), 2u);
  EXPECT_EQ(e[8].type, T::kWaitMs);
  EXPECT_EQ(e[9].type, T::kWaitExact);
  EXPECT_EQ(e[9].action, 6);
}

// {"action": name} presses the key map's key of that action, with the modifiers it asks for.
TEST(Script, AnActionOfTheKeyMapPressesItsKey) {
  const auto e = ParseScript(
      R"([{"action": "forward", "repeat": 2}, {"action": "save_view"}, {"action": "help"}])",
      "a.json");
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0].type, T::kKey);
  EXPECT_EQ(e[0].key, GLFW_KEY_W);
  EXPECT_EQ(e[1].key, GLFW_KEY_W);
  EXPECT_EQ(e[2].key, GLFW_KEY_S);
  EXPECT_EQ(e[2].mods, GLFW_MOD_CONTROL);
  EXPECT_EQ(e[3].key, GLFW_KEY_F1);
  EXPECT_EQ(FindKeyAction(e[2].key, e[2].mods), FindKeyAction("save_view"));
  try {
    ParseScript(R"([{"action": "fly"}])", "a.json");
    FAIL();
  } catch (const InputError& err) {
    EXPECT_STREQ(err.what(),
                 "a.json: [0].action: unknown action \"fly\" (drlf-view --help lists the keys)");
  }
}

// Every action has a name of its own, a key that runs it and a line of help; the key map's
// modifiers come first (ctrl+S saves, S moves back).
TEST(Script, TheKeyMapNamesEveryActionOnce) {
  std::set<std::string> names;
  for (const KeyAction& a : KeyMap()) {
    if (!a.run) {
      EXPECT_EQ(a.keys[0].key, 0);
      EXPECT_NE(a.help_keys, nullptr);
      continue;
    }
    EXPECT_TRUE(names.insert(a.name).second) << a.name;
    EXPECT_NE(a.keys[0].key, 0) << a.name;
    for (const KeyChord& c : a.keys) {
      if (c.key == 0) continue;
      EXPECT_EQ(FindKeyAction(c.key, c.mods), &a) << a.name;
    }
  }
  EXPECT_EQ(FindKeyAction(GLFW_KEY_S, 0), FindKeyAction("back"));
  EXPECT_EQ(FindKeyAction(GLFW_KEY_W, GLFW_MOD_CONTROL), FindKeyAction("forward"));
  EXPECT_EQ(FindKeyAction(GLFW_KEY_Q, GLFW_MOD_CONTROL | GLFW_MOD_SHIFT), FindKeyAction("quit"));
  EXPECT_EQ(FindKeyAction(GLFW_KEY_Y, 0), nullptr);
  EXPECT_EQ(KeyMap().front().help_keys, std::string("left-drag"));
}

TEST(Script, NamesTheFileAndActionOfAnError) {
  try {
    ParseScript(R"([{"wait": 1}, {"key": "Nope"}])", "a.json");
    FAIL();
  } catch (const InputError& err) {
    EXPECT_STREQ(err.what(), "a.json: [1].key: unknown key \"Nope\"");
  }
  EXPECT_THROW(ParseScript("{}", "a.json"), InputError);
  EXPECT_THROW(ParseScript("[{\"fly\": 1}]", "a.json"), InputError);
  EXPECT_THROW(ParseScript("[{\"drag\": [[1, 2]]}]", "a.json"), InputError);
  EXPECT_THROW(ParseScript("not json", "a.json"), InputError);
}

// The panel's widgets share the key map's name space: {"action": name, "value": V}, each name
// once and none a key's; a widget without a value, or a value for a key, is refused by name.
TEST(Script, APanelWidgetTakesItsValueByName) {
  std::set<std::string> names;
  for (const KeyAction& a : KeyMap())
    if (a.run) names.insert(a.name);
  for (const WidgetAction& w : WidgetMap()) {
    EXPECT_TRUE(names.insert(w.name).second) << w.name;
    EXPECT_NE(w.set, nullptr) << w.name;
    EXPECT_EQ(FindWidgetAction(w.name), &w);
  }
  const auto e = ParseScript(R"([{"action": "tilt_angles", "value": [10, -5]}])", "a.json");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].type, T::kWidget);
  EXPECT_EQ(e[0].paths, std::vector<std::string>{"tilt_angles"});
  EXPECT_EQ(nlohmann::json::parse(e[0].value), nlohmann::json::parse("[10, -5]"));
  try {
    ParseScript(R"([{"action": "tilt_angles"}])", "a.json");
    FAIL();
  } catch (const InputError& err) {
    EXPECT_STREQ(err.what(), "a.json: [0].action: the widget \"tilt_angles\" needs a \"value\"");
  }
  EXPECT_THROW(ParseScript(R"([{"action": "forward", "value": 1}])", "a.json"), InputError);
  EXPECT_THROW(ParseScript(R"([{"action": "nope", "value": 1}])", "a.json"), InputError);
}

}  // namespace
}  // namespace drlf::viewer
