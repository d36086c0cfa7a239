#include "editor/key_presses.h"

#include <cctype>
#include <string>
#include <utility>

namespace sky::editor {
namespace {

constexpr std::pair<std::string_view, unsigned> kModifierNames[] = {
    {"ctrl", kModControl}, {"shift", kModShift}, {"alt", kModAlt}};

constexpr std::pair<unsigned, int> kModifierKeys[] = {
    {kModControl, kKeyLeftControl}, {kModShift, kKeyLeftShift}, {kModAlt, kKeyLeftAlt}};

}  // namespace

void KeyPressQueue::record(const KeyEvent& event) {
  if (event.action == KeyAction::Release) return;
  presses_.push_back({event.key, event.modifiers, event.action == KeyAction::Repeat});
}

std::vector<KeyPress> KeyPressQueue::takeAll() {
  std::vector<KeyPress> taken;
  taken.swap(presses_);
  return taken;
}

std::optional<KeyChord> parseKeyChord(std::string_view text) {
  KeyChord chord;
  while (true) {
    const auto plus = text.find('+');
    if (plus == std::string_view::npos) break;
    std::string name(text.substr(0, plus));
    for (char& c : name) c = char(std::tolower(static_cast<unsigned char>(c)));
    bool known = false;
    for (const auto& [modifierName, bit] : kModifierNames)
      if (name == modifierName) {
        chord.modifiers |= bit;
        known = true;
      }
    if (!known) return std::nullopt;
    text.remove_prefix(plus + 1);
  }
  if (text.size() != 1 || !std::isalnum(static_cast<unsigned char>(text[0]))) return std::nullopt;
  chord.key = std::toupper(static_cast<unsigned char>(text[0]));
  return chord;
}

std::vector<KeyEvent> tapEvents(const KeyChord& chord) {
  std::vector<KeyEvent> events;
  unsigned held = 0;
  for (const auto& [bit, key] : kModifierKeys)
    if (chord.modifiers & bit) {
      events.push_back({key, KeyAction::Press, held});
      held |= bit;
    }
  events.push_back({chord.key, KeyAction::Press, held});
  events.push_back({chord.key, KeyAction::Release, held});
  for (const auto& [bit, key] : kModifierKeys)
    if (chord.modifiers & bit) {
      events.push_back({key, KeyAction::Release, held});
      held &= ~bit;
    }
  return events;
}

Shortcut shortcutFor(const KeyPress& press) {
  if (press.repeat || !(press.modifiers & kModControl) || (press.modifiers & kModAlt)) return Shortcut::None;
  const bool shift = press.modifiers & kModShift;
  switch (press.key) {
    case 'N': return shift ? Shortcut::None : Shortcut::New;
    case 'O': return shift ? Shortcut::None : Shortcut::Open;
    case 'S': return shift ? Shortcut::SaveAs : Shortcut::Save;
    case 'E': return shift ? Shortcut::None : Shortcut::Export;
    case 'Q': return shift ? Shortcut::None : Shortcut::Quit;
    case 'Z': return shift ? Shortcut::Redo : Shortcut::Undo;
    case 'Y': return shift ? Shortcut::None : Shortcut::Redo;
    default: return Shortcut::None;
  }
}

bool textFieldsKeep(Shortcut shortcut) { return shortcut == Shortcut::Undo || shortcut == Shortcut::Redo; }

}  // namespace sky::editor
