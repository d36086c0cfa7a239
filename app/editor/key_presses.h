// Keyboard shortcuts from the window's key events. Dear ImGui 1.86 looks at which keys are
// down once per frame, so a key pressed and released between two frames (a quick Ctrl+S
// while a software-GL frame takes 70-350 ms) never reaches it. The window's key callback
// records every press as it arrives, with the modifiers held at that moment, and each frame
// takes the presses recorded since the last one, each once.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace sky::editor {

// GLFW's key codes and modifier bits, as its key callback gives them (editor_app.cpp checks
// them against glfw3.h). Letters and digits are their upper-case ASCII codes.
inline constexpr int kKeyLeftShift = 340;
inline constexpr int kKeyLeftControl = 341;
inline constexpr int kKeyLeftAlt = 342;
inline constexpr unsigned kModShift = 0x1;
inline constexpr unsigned kModControl = 0x2;
inline constexpr unsigned kModAlt = 0x4;

enum class KeyAction { Release, Press, Repeat };  // GLFW_RELEASE, GLFW_PRESS, GLFW_REPEAT

struct KeyEvent {
  int key = 0;
  KeyAction action = KeyAction::Press;
  unsigned modifiers = 0;  // held when the event happened (the key's own bit not included)
};

struct KeyPress {
  int key = 0;
  unsigned modifiers = 0;
  bool repeat = false;  // the key is held and the system repeats it
};

class KeyPressQueue {
 public:
  // From the key callback: presses and repeats are kept, releases are not needed.
  void record(const KeyEvent& event);
  // The presses since the last call, oldest first.
  std::vector<KeyPress> takeAll();

 private:
  std::vector<KeyPress> presses_;
};

// A key and the modifiers held with it: Ctrl+S, Ctrl+Shift+Z.
struct KeyChord {
  int key = 0;
  unsigned modifiers = 0;
  bool operator==(const KeyChord&) const = default;
};
// "ctrl+s", "ctrl+shift+z": any of ctrl, shift, alt, then one letter or digit (any case).
std::optional<KeyChord> parseKeyChord(std::string_view text);
// The events of a quick tap of the chord: the modifiers' keys down, the key down and up, the
// modifiers up.
std::vector<KeyEvent> tapEvents(const KeyChord& chord);

enum class Shortcut { None, New, Open, Save, SaveAs, Export, Quit, Undo, Redo };
// Ctrl+N, Ctrl+O, Ctrl+S, Ctrl+Shift+S, Ctrl+E, Ctrl+Q, Ctrl+Z, Ctrl+Shift+Z and Ctrl+Y; never
// with Alt. A repeat is no shortcut: holding Ctrl+Z undoes once.
Shortcut shortcutFor(const KeyPress& press);
// Text fields keep Ctrl+Z and Ctrl+Y for their own undo.
bool textFieldsKeep(Shortcut shortcut);

}  // namespace sky::editor
