#include "editor/dialogs.h"

#include <algorithm>
#include <filesystem>
#include <system_error>
#include <utility>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "editor/widgets.h"

namespace sky::editor {
namespace {
namespace fs = std::filesystem;

constexpr const char* kFileDialogId = "File###file-dialog";
constexpr const char* kUnsavedId = "Unsaved changes###unsaved";
constexpr const char* kMessageId = "Message###message";
constexpr const char* kRecoveryId = "Recover unsaved changes?###recovery";

// The folder a typed path points into (the path itself when it is a folder).
std::string folderOf(const std::string& path) {
  std::error_code ec;
  if (!path.empty() && fs::is_directory(path, ec)) return path;
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

void listStyles(FileDialogState& dialog) {
  const std::string folder = folderOf(dialog.path);
  if (folder == dialog.listedFolder) return;
  dialog.listedFolder = folder;
  dialog.listing.clear();
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".json") dialog.listing.push_back(it->path().filename().string());
  std::sort(dialog.listing.begin(), dialog.listing.end());
}

std::string withJsonExtension(const std::string& path) {
  return fs::path(path).has_extension() ? path : path + ".json";
}

// Opens a requested modal once no other popup is open (ImGui keeps one popup per level: a
// second one opened at once would close the first), so requests queue up instead.
void openWhenFree(bool& requested, const char* id) {
  if (!requested || ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId)) return;
  ImGui::OpenPopup(id);
  requested = false;
}

void centreNextWindow() {
  const ImVec2 centre = ImGui::GetMainViewport()->GetCenter();
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
}

// Puts the typing point after the text (instead of selecting it all) the first time.
int cursorToEndOnce(ImGuiInputTextCallbackData* data) {
  auto* dialog = static_cast<FileDialogState*>(data->UserData);
  if (dialog->cursorToEnd) {
    data->CursorPos = data->SelectionStart = data->SelectionEnd = data->BufTextLen;
    dialog->cursorToEnd = false;
  }
  return 0;
}

bool wideButton(const char* label) { return ImGui::Button(label, ImVec2(ImGui::GetFontSize() * 8.0f, 0.0f)); }

}  // namespace

void openFileDialog(FileDialogState& dialog, FilePurpose purpose, const std::string& initialPath) {
  dialog.purpose = purpose;
  dialog.path = initialPath;
  dialog.error.clear();
  dialog.confirmingOverwrite = false;
  dialog.listedFolder.clear();
  dialog.cursorToEnd = true;
  dialog.openRequested = true;
}

void rejectFileDialogPath(FileDialogState& dialog, const std::string& error) {
  dialog.error = error;
  dialog.confirmingOverwrite = false;
  dialog.openRequested = true;
}

FileDialogAnswer drawFileDialog(FileDialogState& dialog) {
  openWhenFree(dialog.openRequested, kFileDialogId);
  centreNextWindow();
  ImGui::SetNextWindowSize(ImVec2(ImGui::GetFontSize() * 36.0f, 0.0f), ImGuiCond_Appearing);
  if (!ImGui::BeginPopupModal(kFileDialogId, nullptr, ImGuiWindowFlags_NoSavedSettings)) return {};
  const bool saving = dialog.purpose == FilePurpose::SaveAs;
  ImGui::TextUnformatted(saving ? "Save the style as:" : "Open a style file:");
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  ImGui::SetNextItemWidth(-1.0f);
  bool confirmed = ImGui::InputText("##path", &dialog.path,
                                    ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_CallbackAlways,
                                    cursorToEndOnce, &dialog);
  if (ImGui::IsItemEdited()) dialog.confirmingOverwrite = false;
  listStyles(dialog);
  ImGui::TextDisabled("Styles in %s:", dialog.listedFolder.c_str());
  if (ImGui::BeginListBox("##listing", ImVec2(-1.0f, ImGui::GetTextLineHeightWithSpacing() * 8.0f))) {
    for (const std::string& name : dialog.listing) {
      const std::string full = (fs::path(dialog.listedFolder) / name).string();
      if (ImGui::Selectable(name.c_str(), full == dialog.path, ImGuiSelectableFlags_AllowDoubleClick)) {
        dialog.path = full;
        dialog.confirmingOverwrite = false;
        confirmed |= ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left);
      }
    }
    ImGui::EndListBox();
  }
  if (!dialog.error.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", dialog.error.c_str());
    ImGui::PopTextWrapPos();
  }
  std::optional<std::string> result;
  bool cancelled = false;
  const std::string target = saving ? withJsonExtension(dialog.path) : dialog.path;
  std::error_code ec;
  if (dialog.confirmingOverwrite) {
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "%s exists. Replace it?", target.c_str());
    if (wideButton("Replace")) result = target;
    ImGui::SameLine();
    if (wideButton("Back")) dialog.confirmingOverwrite = false;
  } else {
    ImGui::BeginDisabled(dialog.path.empty());
    confirmed |= wideButton(saving ? "Save" : "Open");
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (wideButton("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
      cancelled = true;
      ImGui::CloseCurrentPopup();
    }
    if (!cancelled && confirmed && !dialog.path.empty()) {
      if (saving && fs::exists(target, ec))
        dialog.confirmingOverwrite = true;
      else
        result = target;
    }
  }
  if (result) {
    dialog.error.clear();
    dialog.confirmingOverwrite = false;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
  return {result, cancelled};
}

UnsavedChoice drawUnsavedChangesDialog(UnsavedChangesState& dialog) {
  openWhenFree(dialog.openRequested, kUnsavedId);
  centreNextWindow();
  if (!ImGui::BeginPopupModal(kUnsavedId, nullptr,
                              ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings))
    return UnsavedChoice::Pending;
  ImGui::Text("%s has unsaved changes.", dialog.documentName.c_str());
  ImGui::Text("Save them before %s?", dialog.actionName.c_str());
  ImGui::Spacing();
  UnsavedChoice choice = UnsavedChoice::Pending;
  if (wideButton("Save")) choice = UnsavedChoice::Save;
  ImGui::SameLine();
  if (wideButton("Don't save")) choice = UnsavedChoice::Discard;
  ImGui::SameLine();
  if (wideButton("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) choice = UnsavedChoice::Cancel;
  if (choice != UnsavedChoice::Pending) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
  return choice;
}

void showMessage(MessageState& dialog, const std::string& title, std::vector<std::string> lines) {
  dialog.title = title;
  dialog.lines = std::move(lines);
  dialog.openRequested = true;
}

void drawMessageDialog(MessageState& dialog) {
  openWhenFree(dialog.openRequested, kMessageId);
  centreNextWindow();
  ImGui::SetNextWindowSize(ImVec2(ImGui::GetFontSize() * 40.0f, 0.0f), ImGuiCond_Appearing);
  if (!ImGui::BeginPopupModal(kMessageId, nullptr, ImGuiWindowFlags_NoSavedSettings)) return;
  ImGui::TextUnformatted(dialog.title.c_str());
  ImGui::Separator();
  const float height = std::min(ImGui::GetTextLineHeightWithSpacing() * float(dialog.lines.size() + 1),
                                ImGui::GetTextLineHeightWithSpacing() * 14.0f);
  if (ImGui::BeginChild("lines", ImVec2(0.0f, height), false, ImGuiWindowFlags_HorizontalScrollbar)) {
    for (const std::string& line : dialog.lines) ImGui::TextUnformatted(line.c_str());
  }
  ImGui::EndChild();
  if (wideButton("OK") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter)) ||
      ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)))
    ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

RecoveryChoice drawRecoveryDialog(RecoveryOfferState& dialog) {
  openWhenFree(dialog.openRequested, kRecoveryId);
  centreNextWindow();
  if (!ImGui::BeginPopupModal(kRecoveryId, nullptr,
                              ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings)) {
    if (!dialog.answer) return RecoveryChoice::Pending;
    dialog.openRequested = false;  // answered before it could open
    return *std::exchange(dialog.answer, std::nullopt);
  }
  ImGui::TextUnformatted("An editor session ended without saving its changes.");
  ImGui::Text("Recover the unsaved version of %s?", dialog.documentName.c_str());
  ImGui::TextDisabled("(kept in %s)", dialog.recoveryFile.c_str());
  if (dialog.more > 0)
    ImGui::TextDisabled("%zu more recovery file%s, offered after this one.", dialog.more, dialog.more == 1 ? "" : "s");
  ImGui::Spacing();
  RecoveryChoice choice = RecoveryChoice::Pending;
  if (wideButton("Recover")) choice = RecoveryChoice::Recover;
  ImGui::SameLine();
  if (wideButton("Discard")) choice = RecoveryChoice::Discard;
  if (dialog.answer) choice = *std::exchange(dialog.answer, std::nullopt);
  if (choice != RecoveryChoice::Pending) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
  return choice;
}

namespace {

ExportOptions exportOptionsFrom(const ExportDialogState& dialog) {
  ExportOptions options;
  options.outputDir = dialog.outputDir;
  options.baseName = dialog.baseName;
  options.size = dialog.size;
  options.target = dialog.target;
  options.layout = dialog.layout;
  options.format = dialog.format;
  options.backend = dialog.gpu ? Backend::Gpu : Backend::Cpu;
  options.force = dialog.force;
  return options;
}

void exportSettings(ExportDialogState& dialog) {
  const TargetConvention& convention = targetConvention(dialog.target);
  if (ImGui::BeginCombo("target", convention.displayName.c_str())) {
    for (EngineTarget t : {EngineTarget::OpenGL, EngineTarget::Unity, EngineTarget::Unreal, EngineTarget::Godot,
                           EngineTarget::ThreeJs, EngineTarget::Babylon, EngineTarget::Blender}) {
      if (ImGui::Selectable(targetConvention(t).displayName.c_str(), t == dialog.target) && t != dialog.target) {
        dialog.target = t;
        dialog.layout.reset();
        dialog.format.reset();
      }
    }
    ImGui::EndCombo();
  }
  const TargetConvention& current = targetConvention(dialog.target);
  const CubeLayout layout = dialog.layout.value_or(current.defaultLayout);
  if (ImGui::BeginCombo("layout", toString(layout))) {
    for (CubeLayout l : current.layouts)
      if (ImGui::Selectable(toString(l), l == layout)) dialog.layout = l;
    ImGui::EndCombo();
  }
  const ImageFormat format = dialog.format.value_or(current.defaultFormat);
  if (ImGui::BeginCombo("format", toString(format))) {
    for (ImageFormat f : {ImageFormat::Exr, ImageFormat::Hdr, ImageFormat::Png})
      if (ImGui::Selectable(toString(f), f == format)) dialog.format = f;
    ImGui::EndCombo();
  }
  ImGui::InputInt("size", &dialog.size, 64, 256);
  dialog.size = std::clamp(dialog.size, 1, kMaxExportSize);
  ImGui::SameLine();
  ui::helpMarker("The face edge in pixels; a panorama is 2 x size wide.");
  ImGui::InputText("folder", &dialog.outputDir);
  ImGui::InputTextWithHint("name", "from the style's name", &dialog.baseName);
  ImGui::Checkbox("GPU (headless EGL)", &dialog.gpu);
  ImGui::SameLine();
  ImGui::Checkbox(kOverwriteFilesLabel, &dialog.force);
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextDisabled("%s", current.howToLoad.c_str());
  ImGui::PopTextWrapPos();
}

void exportResult(const ExportResult& result, const ExportOptions& options) {
  if (!result.ok()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "Export failed: %s",
                       describeExportError(*result.error, kEditorExportWords).c_str());
    ImGui::PopTextWrapPos();
    return;
  }
  std::error_code ec;
  const std::string folder = fs::absolute(options.outputDir, ec).lexically_normal().string();
  ImGui::TextColored(ImVec4(0.5f, 1.0f, 0.5f, 1.0f), "Exported %zu files in %.1f s to", result.files.size(),
                     result.seconds);
  ImGui::TextUnformatted(folder.c_str());
  ImGui::TextDisabled("%s", result.backendDescription.c_str());
  for (const std::string& f : result.files) ImGui::BulletText("%s", fs::path(f).filename().string().c_str());
  for (const std::string& w : result.warnings) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "%s", w.c_str());
}

}  // namespace

void drawExportDialog(ExportDialogState& dialog, ExportJob& job, const Style& style) {
  if (!dialog.visible) return;
  centreNextWindow();
  ImGui::SetNextWindowSizeConstraints(ImVec2(ImGui::GetFontSize() * 30.0f, 0.0f),
                                      ImVec2(ImGui::GetFontSize() * 30.0f, 1e6f));
  if (!ImGui::Begin("Export", &dialog.visible, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return;
  }
  const bool running = job.running();
  ImGui::BeginDisabled(running);
  exportSettings(dialog);
  if (ImGui::Button("Export")) job.start(style, exportOptionsFrom(dialog));
  ImGui::EndDisabled();
  if (running) {
    const ExportProgress progress = job.progress();
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) job.cancel();
    ImGui::ProgressBar(float(progress.fraction), ImVec2(-1.0f, 0.0f));
    ImGui::TextDisabled("%s", progress.stage.c_str());
  } else if (const auto result = job.result()) {
    ImGui::Separator();
    exportResult(*result, job.options());
  }
  ImGui::End();
}

}  // namespace sky::editor
