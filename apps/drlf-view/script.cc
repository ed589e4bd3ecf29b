#include "script.h"

#include <GLFW/glfw3.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "drlf/util/error.h"
#include "keymap.h"

namespace drlf::viewer {
namespace {

using Json = nlohmann::json;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

struct Context {
  const std::string& name;
  int index;
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    ThrowInputError("{}: [{}]{}: {}", name, index, key.empty() ? "" : "." + key, what);
  }
};

void Point(const Context& c, const Json& j, const std::string& key, double* x, double* y) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
    c.Fail(key, "expected [x, y] in window pixels");
  *x = j[0].get<double>();
  *y = j[1].get<double>();
}

int Button(const Context& c, const Json& a) {
  if (!a.contains("button")) return GLFW_MOUSE_BUTTON_LEFT;
  if (!a["button"].is_string()) c.Fail("button", "expected \"left\", \"right\" or \"middle\"");
  const std::string b = Lower(a["button"].get<std::string>());
  if (b == "left") return GLFW_MOUSE_BUTTON_LEFT;
  if (b == "right") return GLFW_MOUSE_BUTTON_RIGHT;
  if (b == "middle") return GLFW_MOUSE_BUTTON_MIDDLE;
  c.Fail("button", "expected \"left\", \"right\" or \"middle\", got \"" + b + "\"");
}

int Mods(const Context& c, const Json& a) {
  if (!a.contains("mods")) return 0;
  if (!a["mods"].is_array()) c.Fail("mods", "expected a list of \"shift\", \"ctrl\", \"alt\"");
  int mods = 0;
  for (const Json& m : a["mods"]) {
    const std::string s = m.is_string() ? Lower(m.get<std::string>()) : "";
    if (s == "shift")
      mods |= GLFW_MOD_SHIFT;
    else if (s == "ctrl" || s == "control")
      mods |= GLFW_MOD_CONTROL;
    else if (s == "alt")
      mods |= GLFW_MOD_ALT;
    else
      c.Fail("mods", "expected \"shift\", \"ctrl\" or \"alt\", got " + m.dump());
  }
  return mods;
}

}  // namespace

int KeyFromName(const std::string& name) {
  if (name.size() == 1) {
    const char ch = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
    if (ch >= 'A' && ch <= 'Z') return GLFW_KEY_A + (ch - 'A');
    if (ch >= '0' && ch <= '9') return GLFW_KEY_0 + (ch - '0');
    if (ch == '+' || ch == '=') return GLFW_KEY_EQUAL;
    if (ch == '-') return GLFW_KEY_MINUS;
    if (ch == '[') return GLFW_KEY_LEFT_BRACKET;
    if (ch == ']') return GLFW_KEY_RIGHT_BRACKET;
    if (ch == ',') return GLFW_KEY_COMMA;
    if (ch == '.') return GLFW_KEY_PERIOD;
  }
  const std::string n = Lower(name);
  if (n.size() >= 2 && n[0] == 'f' && std::all_of(n.begin() + 1, n.end(), ::isdigit)) {
    const int f = std::stoi(n.substr(1));
    if (f >= 1 && f <= 12) return GLFW_KEY_F1 + (f - 1);
  }
  static const std::pair<const char*, int> kNames[] = {
      {"left", GLFW_KEY_LEFT},          {"right", GLFW_KEY_RIGHT}, {"up", GLFW_KEY_UP},
      {"down", GLFW_KEY_DOWN},          {"tab", GLFW_KEY_TAB},     {"escape", GLFW_KEY_ESCAPE},
      {"space", GLFW_KEY_SPACE},        {"enter", GLFW_KEY_ENTER}, {"pageup", GLFW_KEY_PAGE_UP},
      {"pagedown", GLFW_KEY_PAGE_DOWN}, {"plus", GLFW_KEY_EQUAL},  {"minus", GLFW_KEY_MINUS},
      {"home", GLFW_KEY_HOME},          {"comma", GLFW_KEY_COMMA}, {"period", GLFW_KEY_PERIOD}};
  for (const auto& [k, code] : kNames)
    if (n == k) return code;
  return -1;
}

std::vector<ScriptEvent> ParseScript(const std::string& text, const std::string& name) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    ThrowInputError("{}: not valid JSON ({})", name, e.what());
  }
  if (!root.is_array())
    ThrowInputError("{}: expected a list of actions ([{{\"drag\": ...}}, {{\"key\": \"W\"}}, ...])",
                    name);
  std::vector<ScriptEvent> events;
  for (size_t i = 0; i < root.size(); ++i) {
    const Json& a = root[i];
    const Context c{name, static_cast<int>(i)};
    if (!a.is_object()) c.Fail("", "expected an object such as {\"key\": \"W\"}");
    ScriptEvent e;
    e.action = static_cast<int>(i);
    if (a.contains("drag")) {
      const Json& d = a["drag"];
      if (!d.is_array() || d.size() != 2) c.Fail("drag", "expected [[x0, y0], [x1, y1]]");
      double x0, y0, x1, y1;
      Point(c, d[0], "drag[0]", &x0, &y0);
      Point(c, d[1], "drag[1]", &x1, &y1);
      const int steps = a.value("steps", 8);
      if (steps < 1 || steps > 1000) c.Fail("steps", "expected 1..1000 cursor moves");
      e.button = Button(c, a);
      e.mods = Mods(c, a);
      e.type = ScriptEvent::Type::kPress;
      e.x = x0;
      e.y = y0;
      events.push_back(e);
      for (int k = 1; k <= steps; ++k) {
        e.type = ScriptEvent::Type::kMove;
        e.x = x0 + (x1 - x0) * k / steps;
        e.y = y0 + (y1 - y0) * k / steps;
        events.push_back(e);
      }
      e.type = ScriptEvent::Type::kRelease;
      events.push_back(e);
    } else if (a.contains("click")) {
      Point(c, a["click"], "click", &e.x, &e.y);
      e.button = Button(c, a);
      e.mods = Mods(c, a);
      e.type = ScriptEvent::Type::kPress;
      events.push_back(e);
      e.type = ScriptEvent::Type::kRelease;
      events.push_back(e);
    } else if (a.contains("hover")) {
      Point(c, a["hover"], "hover", &e.x, &e.y);
      e.type = ScriptEvent::Type::kMove;  // a cursor move with no button down
      events.push_back(e);
    } else if (a.contains("scroll")) {
      if (!a["scroll"].is_number()) c.Fail("scroll", "expected wheel steps (positive: away)");
      e.type = ScriptEvent::Type::kScroll;
      e.scroll = a["scroll"].get<double>();
      if (a.contains("at")) Point(c, a["at"], "at", &e.x, &e.y);
      e.mods = Mods(c, a);
      events.push_back(e);
    } else if (a.contains("key") || a.contains("action")) {
      e.type = ScriptEvent::Type::kKey;
      if (a.contains("key")) {
        if (!a["key"].is_string()) c.Fail("key", "expected a key name such as \"W\" or \"F1\"");
        e.key = KeyFromName(a["key"].get<std::string>());
        if (e.key < 0) c.Fail("key", "unknown key \"" + a["key"].get<std::string>() + "\"");
        e.mods = Mods(c, a);
      } else if (a.contains("value")) {
        // A panel widget by name, set to the value (widgets.cc).
        const Json& n = a["action"];
        if (!n.is_string() || !FindWidgetAction(n.get<std::string>()))
          c.Fail("action", "no panel widget named " + n.dump() +
                               " takes a value (docs/viewer.md lists them)");
        e.type = ScriptEvent::Type::kWidget;
        e.paths = {n.get<std::string>()};
        e.value = a["value"].dump();
        events.push_back(e);
        continue;
      } else {
        // An action of the key map, by name: its first key, with the modifiers it asks for.
        const Json& n = a["action"];
        const KeyAction* k = n.is_string() ? FindKeyAction(n.get<std::string>()) : nullptr;
        if (n.is_string() && FindWidgetAction(n.get<std::string>()))
          c.Fail("action", "the widget " + n.dump() + " needs a \"value\"");
        if (!k || k->keys[0].key == 0)
          c.Fail("action", "unknown action " + n.dump() + " (drlf-view --help lists the keys)");
        e.key = k->keys[0].key;
        e.mods = k->keys[0].mods;
      }
      const int repeat = a.value("repeat", 1);
      if (repeat < 1 || repeat > 1000) c.Fail("repeat", "expected 1..1000 presses");
      for (int k = 0; k < repeat; ++k) events.push_back(e);
    } else if (a.contains("drop")) {
      e.type = ScriptEvent::Type::kDrop;
      const Json& d = a["drop"];
      if (d.is_string()) {
        e.paths.push_back(d.get<std::string>());
      } else if (d.is_array() && !d.empty()) {
        for (const Json& p : d) {
          if (!p.is_string()) c.Fail("drop", "expected a path or a list of paths");
          e.paths.push_back(p.get<std::string>());
        }
      } else {
        c.Fail("drop", "expected a path or a list of paths");
      }
      events.push_back(e);
    } else if (a.contains("set")) {
      // A field of the view by its path in view.json (view/schema.h), as a widget sets it.
      if (!a["set"].is_string() || !a.contains("value"))
        c.Fail("set", "expected {\"set\": \"aperture.size\", \"value\": 4}");
      e.type = ScriptEvent::Type::kSet;
      e.paths = {a["set"].get<std::string>()};
      e.value = a["value"].dump();
      events.push_back(e);
    } else if (a.contains("wait")) {
      const Json& w = a["wait"];
      if (w.is_number() && w.get<double>() >= 0 && w.get<double>() <= 60000) {
        e.type = ScriptEvent::Type::kWaitMs;
        e.ms = w.get<double>();
      } else if (w == "exact") {
        e.type = ScriptEvent::Type::kWaitExact;
      } else {
        c.Fail("wait", "expected milliseconds (0..60000) or \"exact\"");
      }
      events.push_back(e);
    } else {
      c.Fail("", "expected one of drag, click, hover, scroll, key, action, drop, set, wait");
    }
  }
  return events;
}

std::vector<ScriptEvent> ReadScript(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) ThrowInputError("{}: cannot read the script", file.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseScript(ss.str(), file.string());
}

}  // namespace drlf::viewer
