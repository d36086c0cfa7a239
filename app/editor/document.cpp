#include "editor/document.h"

#include <atomic>
#include <filesystem>
#include <utility>

#include "sky_core/style_json.h"

namespace sky::editor {
namespace {

// Ids for committed states and revisions: unique in the process, never 0.
std::atomic<std::uint64_t> nextId{1};
std::uint64_t freshId() { return nextId.fetch_add(1); }

}  // namespace

bool sameStyle(const Style& a, const Style& b) {
  return a.render.model == b.render.model && styleToJson(a) == styleToJson(b);
}

StyleDocument::StyleDocument() : StyleDocument(defaultStyle()) {}

StyleDocument::StyleDocument(Style style, std::string path)
    : style_(std::move(style)), path_(std::move(path)), state_(freshId()), savedState_(state_), revision_(freshId()) {}

StyleDocument StyleDocument::recovered(Style style, std::string path) {
  StyleDocument d(std::move(style), std::move(path));
  d.savedState_ = 0;
  return d;
}

std::string StyleDocument::displayName() const {
  return untitled() ? "Untitled" : std::filesystem::path(path_).filename().string();
}

bool StyleDocument::dirty() const { return editOpen() || state_ != savedState_; }

void StyleDocument::show(Style next) {
  style_ = std::move(next);
  revision_ = freshId();
}

void StyleDocument::update(const Style& next) {
  if (sameStyle(next, style_)) return;
  if (!editBase_) editBase_ = style_;
  show(next);
}

void StyleDocument::commitEdit() {
  if (!editBase_) return;
  Style base = std::move(*editBase_);
  editBase_.reset();
  if (sameStyle(base, style_)) return;
  undo_.push_back({std::move(base), state_});
  if (undo_.size() > kMaxUndoSteps) undo_.erase(undo_.begin());
  redo_.clear();
  state_ = freshId();
}

void StyleDocument::cancelEdit() {
  if (!editBase_) return;
  Style base = std::move(*editBase_);
  editBase_.reset();
  show(std::move(base));
}

void StyleDocument::apply(const Style& next) {
  update(next);
  commitEdit();
}

bool StyleDocument::undo() {
  commitEdit();
  if (undo_.empty()) return false;
  redo_.push_back({style_, state_});
  state_ = undo_.back().state;
  show(std::move(undo_.back().style));
  undo_.pop_back();
  return true;
}

bool StyleDocument::redo() {
  if (editOpen() || redo_.empty()) return false;
  undo_.push_back({style_, state_});
  state_ = redo_.back().state;
  show(std::move(redo_.back().style));
  redo_.pop_back();
  return true;
}

std::string StyleDocument::save() {
  if (untitled()) return "the document has no file yet: use Save As";
  return saveAs(path_);
}

std::string StyleDocument::saveAs(const std::string& path) {
  commitEdit();
  const std::string error = saveStyleFile(style_, path);
  if (!error.empty()) return error;
  path_ = path;
  savedState_ = state_;
  return "";
}

// Runs edit(copy of the style) and, when it reports success, shows the copy (and commits it
// as one step when `commit`).
template <class Edit>
auto StyleDocument::editCopy(Edit&& edit, bool commit) {
  Style next = style_;
  auto result = edit(next);
  if (result) {
    update(next);
    if (commit) commitEdit();
  }
  return result;
}

std::optional<int> StyleDocument::addShape(CloudShapeKind kind, const std::vector<SkyPoint>& points) {
  return editCopy([&](Style& s) { return editor::addShape(s, kind, points); }, true);
}

bool StyleDocument::deleteShape(int shape) {
  return editCopy([&](Style& s) { return editor::deleteShape(s, shape); }, true);
}

std::optional<int> StyleDocument::addPoint(int shape, const SkyPoint& point) {
  return editCopy([&](Style& s) { return editor::addPoint(s, shape, point); }, true);
}

bool StyleDocument::movePoint(int shape, int point, const SkyPoint& to) {
  return editCopy([&](Style& s) { return editor::movePoint(s, shape, point, to); }, false);
}

PointRemoval StyleDocument::deletePoint(int shape, int point) {
  PointRemoval removal = PointRemoval::Rejected;
  editCopy(
      [&](Style& s) {
        removal = editor::deletePoint(s, shape, point);
        return removal != PointRemoval::Rejected;
      },
      true);
  return removal;
}

bool StyleDocument::setSplineClosed(int shape, bool closed) {
  return editCopy([&](Style& s) { return editor::setSplineClosed(s, shape, closed); }, true);
}

bool StyleDocument::setSplineFilled(int shape, bool fill) {
  return editCopy([&](Style& s) { return editor::setSplineFilled(s, shape, fill); }, true);
}

}  // namespace sky::editor
