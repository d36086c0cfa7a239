// The document the editor works on: a style, the file it belongs to, whether it has unsaved
// changes, and undo/redo as whole-style snapshots (a style is a few kilobytes; snapshots are
// simple and cannot drift out of step the way inverse operations can). The UI never edits the
// style in place: it hands the document the next style, and the document decides what becomes
// an undo step. Window-less, unit-tested (tests/test_editor.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "editor/shape_editing.h"
#include "sky_core/style.h"

namespace sky::editor {

// Two styles the same file would hold (and the same tier, which the file may not record).
bool sameStyle(const Style& a, const Style& b);

class StyleDocument {
 public:
  // An untitled document holding the built-in default style.
  StyleDocument();
  // A document holding `style`, saved as `path` ("" = untitled): no unsaved changes.
  explicit StyleDocument(Style style, std::string path = {});
  // A document brought back from a recovery file: its changes are unsaved.
  static StyleDocument recovered(Style style, std::string path);

  const Style& style() const { return style_; }
  const std::string& path() const { return path_; }
  bool untitled() const { return path_.empty(); }
  // The file's name without its folder, or "Untitled".
  std::string displayName() const;
  // True when the style differs from what was last saved (or loaded).
  bool dirty() const;
  // Changes whenever style() changes (edits, undo, redo), unique across all documents of the
  // process: what caches (the preview, autosave) compare.
  std::uint64_t revision() const { return revision_; }

  // Continuous edits: update() shows `next` at once and opens an edit (if none is open); the
  // undo step is made by commitEdit(), so a whole slider drag is one step.
  void update(const Style& next);
  bool editOpen() const { return editBase_.has_value(); }
  void commitEdit();
  // Back to the style from before the open edit.
  void cancelEdit();
  // A discrete edit: update() then commitEdit().
  void apply(const Style& next);

  // An open edit is committed first, so undo() undoes it.
  bool canUndo() const { return editOpen() || !undo_.empty(); }
  bool canRedo() const { return !editOpen() && !redo_.empty(); }
  bool undo();
  bool redo();
  std::size_t undoSteps() const { return undo_.size() + (editOpen() ? 1 : 0); }
  std::size_t redoSteps() const { return redo_.size(); }
  // Oldest steps are forgotten beyond this many.
  static constexpr std::size_t kMaxUndoSteps = 500;

  // Writes the style atomically (sky::saveStyleFile); "" on success, else the reason. Saving
  // as another path makes it the document's path. The undo history survives.
  std::string save();
  std::string saveAs(const std::string& path);

  // Cloud-shape edits (shape_editing.h), each one undo step except movePoint, which joins the
  // open edit (a drag of a control point becomes one step when it is committed).
  std::optional<int> addShape(CloudShapeKind kind, const std::vector<SkyPoint>& points);
  bool deleteShape(int shape);
  std::optional<int> addPoint(int shape, const SkyPoint& point);
  bool movePoint(int shape, int point, const SkyPoint& to);
  PointRemoval deletePoint(int shape, int point);
  bool setSplineClosed(int shape, bool closed);
  bool setSplineFilled(int shape, bool fill);

 private:
  struct Snapshot {
    Style style;
    std::uint64_t state;
  };
  void show(Style next);
  template <class Edit>
  auto editCopy(Edit&& edit, bool commit);

  Style style_;
  std::string path_;
  std::uint64_t state_;       // the committed state style_ belongs to (when no edit is open)
  std::uint64_t savedState_;  // the state last saved or loaded (0: none)
  std::uint64_t revision_;
  std::optional<Style> editBase_;  // the committed style an open edit started from
  std::vector<Snapshot> undo_, redo_;
};

}  // namespace sky::editor
