#pragma once
// Scripted input for drlf-view (--script actions.json): a list of drags, scrolls, key presses,
// clicks, drops and waits, expanded into the low-level events that the GLFW callbacks deliver, so
// a script drives the same input handlers as a person does (docs/viewer.md has the format).

#include <filesystem>
#include <string>
#include <vector>

namespace drlf::viewer {

struct ScriptEvent {
  enum class Type {
    kPress,
    kMove,
    kRelease,
    kScroll,
    kKey,
    kDrop,
    kWaitMs,
    kWaitExact,
    kSet,
    kWidget
  };
  Type type = Type::kWaitExact;
  double x = 0, y = 0;             // cursor position (window pixels) for mouse events
  int button = 0;                  // GLFW_MOUSE_BUTTON_*
  int mods = 0;                    // GLFW_MOD_* bits
  int key = 0;                     // GLFW_KEY_*
  double scroll = 0;               // wheel steps, positive away from the user
  double ms = 0;                   // kWaitMs
  std::vector<std::string> paths;  // kDrop; kSet: the view field's path; kWidget: its name
  std::string value;               // kSet, kWidget: the value, as JSON text
  int action = 0;  // index of the action in the file this event comes from, for messages
};

// Reads and expands a script. InputError naming the file and the action ("actions.json: [2].key:
// unknown key 'Foo'") for anything malformed.
std::vector<ScriptEvent> ReadScript(const std::filesystem::path& file);
// The same from JSON text; `name` stands for the file in messages.
std::vector<ScriptEvent> ParseScript(const std::string& text, const std::string& name);

// GLFW key code of a key name ("W", "F1", "Left", "PageUp", "Tab", "Escape", "Space", "Enter",
// "Plus", "Minus", "0".."9"); -1 when unknown.
int KeyFromName(const std::string& name);

}  // namespace drlf::viewer
