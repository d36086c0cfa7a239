// The editor's dialogs, drawn with Dear ImGui (no native dialogs): file paths typed or
// picked from the folder's styles, the unsaved-changes question, error messages, the
// crash-recovery offer, and the export window that follows a background export. Each keeps
// its state in a struct the app owns and reports the artist's answer to the caller, which acts
// on it after the frame.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "editor/export_job.h"
#include "sky_export/exporter.h"

namespace sky::editor {

// ---- A file path: Open or Save As.
enum class FilePurpose { Open, SaveAs };
struct FileDialogState {
  FilePurpose purpose = FilePurpose::Open;
  bool openRequested = false;
  std::string path;
  std::string error;  // shown under the path (a failed open or save)
  bool confirmingOverwrite = false;
  bool cursorToEnd = false;  // the typing point goes after the suggested path, once
  std::string listedFolder;  // the folder whose styles are listed
  std::vector<std::string> listing;
};
void openFileDialog(FileDialogState& dialog, FilePurpose purpose, const std::string& initialPath);
struct FileDialogAnswer {
  std::optional<std::string> path;  // confirmed (Save As adds .json when it has no extension)
  bool cancelled = false;
};
// Draws the dialog while it is open; the artist's answer on the frame it is given.
FileDialogAnswer drawFileDialog(FileDialogState& dialog);
// Keeps the dialog open with this error (the caller could not use the path).
void rejectFileDialogPath(FileDialogState& dialog, const std::string& error);

// ---- Unsaved changes before New, Open or Quit.
enum class UnsavedChoice { Pending, Save, Discard, Cancel };
struct UnsavedChangesState {
  bool openRequested = false;
  std::string documentName;
  std::string actionName;  // "closing", "opening another file", ...
};
UnsavedChoice drawUnsavedChangesDialog(UnsavedChangesState& dialog);

// ---- A message (the loader's errors: file, field, value).
struct MessageState {
  bool openRequested = false;
  std::string title;
  std::vector<std::string> lines;
};
void showMessage(MessageState& dialog, const std::string& title, std::vector<std::string> lines);
void drawMessageDialog(MessageState& dialog);

// ---- Recovery after a crash.
enum class RecoveryChoice { Pending, Recover, Discard };
struct RecoveryOfferState {
  bool openRequested = false;
  std::string documentName;
  std::string recoveryFile;
  std::size_t more = 0;                 // other recovery files, offered after this one
  std::optional<RecoveryChoice> answer;  // given by a script: the dialog closes with it
};
RecoveryChoice drawRecoveryDialog(RecoveryOfferState& dialog);

// ---- Export: target, layout, format, size, folder; progress, cancel, the result.
struct ExportDialogState {
  bool visible = false;
  EngineTarget target = EngineTarget::OpenGL;
  std::optional<CubeLayout> layout;   // none: the target's default
  std::optional<ImageFormat> format;  // none: the target's default
  int size = 512;
  std::string outputDir = ".";
  std::string baseName;
  bool gpu = true;
  bool force = false;
};
void drawExportDialog(ExportDialogState& dialog, ExportJob& job, const Style& style);

}  // namespace sky::editor
