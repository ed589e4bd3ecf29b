#include "script.h"

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "drlf/util/error.h"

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

}  // namespace
}  // namespace drlf::viewer
