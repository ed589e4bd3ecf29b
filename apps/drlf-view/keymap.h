#pragma once
// drlf-view's key map: one table of every key's action (its keys and modifiers, its name, its
// line of help, its handler) that OnKey runs, the help window and `drlf-view --help` list and
// scripts name ({"action": "forward"}). Adding a key is adding a row (App::kKeyActions in
// keymap.cc). The mouse's inputs are rows without keys, so that the help lists them in place.

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <utility>
#include <vector>

namespace drlf::viewer {

class App;

struct KeyChord {
  int key = 0;   // GLFW_KEY_*; 0: none
  int mods = 0;  // GLFW_MOD_* bits that must be held; a key without them runs with any modifiers
};

struct KeyAction {
  const char* name;  // a script's {"action": name}; "" for a mouse input
  KeyChord keys[2];  // the keys that run it
  // Its line in the help: the inputs and what they do. nullptr: the action is on the line
  // above (one line lists W S / A D / Q E).
  const char* help_keys;
  const char* help;
  bool needs_lf;               // does nothing until a light field is open
  void (*run)(App&, int key);  // the handler, given the key pressed; nullptr for a mouse input
};

// The table, in the order the help lists it.
const std::vector<KeyAction>& KeyMap();
// The action of a key pressed with modifiers mods: a row whose modifiers are all held comes
// before one that asks for none. nullptr when the key has none.
const KeyAction* FindKeyAction(int key, int mods);
// The action named name (nullptr when none is).
const KeyAction* FindKeyAction(const std::string& name);
// The panel's widgets that are not fields of the view, in the same name space: a script's
// {"action": name, "value": V} sets one as the panel does (App::kWidgetActions in widgets.cc;
// the view's fields are {"set": path, "value": V}). No name is both a key's and a widget's.
struct WidgetAction {
  const char* name;
  const char* value;  // what V is ("[s, t, z]", "BOOL", "FILE", ...)
  const char* help;   // the widget
  bool needs_lf;      // refused until a light field is open
  // Sets it; InputError (or json's type errors) for a value it refuses.
  void (*set)(App&, const nlohmann::json& value);
};
const std::vector<WidgetAction>& WidgetMap();
const WidgetAction* FindWidgetAction(const std::string& name);

// The help's lines: (inputs, what they do).
std::vector<std::pair<std::string, std::string>> KeyHelpLines();
// The lines as `drlf-view --help` prints them, each ending in a newline.
std::string KeyHelpText();

}  // namespace drlf::viewer
