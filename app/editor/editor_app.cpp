#include "editor/editor_app.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <variant>
#include <vector>

#include "editor/accuracy_monitor.h"
#include "editor/dialogs.h"
#include "editor/document.h"
#include "editor/editor_state.h"
#include "editor/export_job.h"
#include "editor/key_presses.h"
#include "editor/panels.h"
#include "editor/preview_window.h"
#include "editor/recovery.h"
#include "editor/screenshot.h"
#include "editor/script.h"
#include "editor/settings.h"
#include "editor/sky_preview.h"
#include "sky_core/staged_write.h"
#include "sky_core/style_json.h"
#include "sky_export/exporter.h"

namespace sky::editor {
namespace {
namespace fs = std::filesystem;

constexpr const char* kAppName = "AOAS Sky Studio";
constexpr double kAccuracySettleSeconds = 0.4;    // after the last change, before measuring
constexpr double kIdleFrameSeconds = 1.0 / 30.0;  // frame rate while nothing moves
constexpr float kStylePanelWidth = 440.0f;
constexpr int kMaxScreenshotWaitFrames = 3000;
constexpr const char* kUiFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr float kUiFontPixels = 15.0f;

// key_presses.h speaks GLFW's numbers without including GLFW.
static_assert(kKeyLeftShift == GLFW_KEY_LEFT_SHIFT && kKeyLeftControl == GLFW_KEY_LEFT_CONTROL &&
              kKeyLeftAlt == GLFW_KEY_LEFT_ALT);
static_assert(kModShift == GLFW_MOD_SHIFT && kModControl == GLFW_MOD_CONTROL && kModAlt == GLFW_MOD_ALT);
static_assert(GLFW_KEY_A == 'A' && GLFW_KEY_Z == 'Z' && GLFW_KEY_0 == '0' && GLFW_KEY_9 == '9');

KeyAction keyAction(int glfwAction) {
  if (glfwAction == GLFW_PRESS) return KeyAction::Press;
  return glfwAction == GLFW_REPEAT ? KeyAction::Repeat : KeyAction::Release;
}

int glfwAction(KeyAction action) {
  switch (action) {
    case KeyAction::Press: return GLFW_PRESS;
    case KeyAction::Repeat: return GLFW_REPEAT;
    case KeyAction::Release: return GLFW_RELEASE;
  }
  return GLFW_RELEASE;
}

// ---- Documents: what the artist asked for, applied after the frame.
struct NewDocument {};
// Opening loads the file first: a file that does not load is reported at once, before
// anything is asked or discarded.
struct OpenDocument {
  std::string path;
  Style style;
  std::vector<std::string> warnings;
};
struct QuitEditor {};
using DocumentAction = std::variant<NewDocument, OpenDocument, QuitEditor>;

const char* describeForQuestion(const DocumentAction& action) {
  if (std::holds_alternative<NewDocument>(action)) return "starting a new style";
  if (std::holds_alternative<OpenDocument>(action)) return "opening another file";
  return "quitting";
}

std::string joinLines(const std::vector<std::string>& lines) {
  std::string all;
  for (const std::string& line : lines) all += (all.empty() ? "" : "\n") + line;
  return all;
}

// The document `aoas edit STYLE` starts with, and what to tell the artist about it.
struct InitialDocument {
  StyleDocument document;
  std::string messageTitle;  // a dialog, with these lines
  std::vector<std::string> messageLines;
  std::string status;  // a note in the status line
};

InitialDocument initialDocument(const std::string& path) {
  if (path.empty()) return {};
  std::error_code ec;
  if (!fs::exists(path, ec))
    return {StyleDocument(defaultStyle(), path), "", {}, path + " does not exist yet: Save (Ctrl+S) creates it."};
  StyleLoadResult loaded = loadStyleFile(path);
  if (!loaded.ok())
    return {StyleDocument(), "Could not open " + path + "; the default style is shown instead:", loaded.errors, ""};
  InitialDocument initial{StyleDocument(std::move(*loaded.style), path), "", {}, ""};
  if (!loaded.warnings.empty()) {
    initial.messageTitle = "Opened " + path + " with warnings:";
    initial.messageLines = loaded.warnings;
  }
  return initial;
}

// No display: export the style as `aoas export` would with its defaults.
EditorExit exportWithoutDisplay(const EditorOptions& options, const std::string& why) {
  Style style = defaultStyle();
  if (!options.stylePath.empty()) {
    StyleLoadResult loaded = loadStyleFile(options.stylePath);
    for (const std::string& w : loaded.warnings) std::cerr << "aoas edit: warning: " << w << "\n";
    if (!loaded.ok()) return {1, joinLines(loaded.errors)};
    style = std::move(*loaded.style);
  }
  std::cerr << "aoas edit: no display (" << why << "); exporting the style to " << options.fallbackOutputDir
            << " instead\n";
  ExportOptions exportOptions;
  exportOptions.outputDir = options.fallbackOutputDir;
  // The fallback's files are named after the style: running it again replaces its own
  // previous export (atomically, as every export writes), so the README's first command
  // can be run twice.
  exportOptions.force = true;
  const ExportResult result = exportSky(style, exportOptions);
  for (const std::string& w : result.warnings) std::cerr << "aoas edit: warning: " << w << "\n";
  if (!result.ok()) return {1, describeExportError(*result.error, kCommandLineWords)};
  std::cerr << "aoas edit: exported " << result.files.size() << " files in " << result.seconds << " s ("
            << result.backendDescription << "):\n";
  for (const std::string& f : result.files) std::cerr << "  " << f << "\n";
  return {};
}

// ---- The window: GLFW, a GL 4.5 (or 3.3) core context, Dear ImGui and its backends.
std::string lastGlfwError() {
  const char* description = nullptr;
  glfwGetError(&description);
  return description ? description : "no reason given";
}

class EditorWindow {
 public:
  static std::unique_ptr<EditorWindow> open(const EditorSettings& settings, const std::string& iniFile,
                                            std::string* error) {
    if (!glfwInit()) {
      *error = "glfwInit failed: " + lastGlfwError();
      return nullptr;
    }
    std::unique_ptr<EditorWindow> w(new EditorWindow());
    w->iniFile_ = iniFile;
    int width = settings.windowWidth, height = settings.windowHeight;
    if (const GLFWvidmode* mode = glfwGetVideoMode(glfwGetPrimaryMonitor())) {
      width = std::min(width, mode->width);
      height = std::min(height, mode->height);
    }
    for (const auto& [major, minor] : {std::pair{4, 5}, std::pair{3, 3}}) {
      glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, major);
      glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, minor);
      glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
      glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
      w->window_ = glfwCreateWindow(width, height, kAppName, nullptr, nullptr);
      if (w->window_) break;
    }
    if (!w->window_) {
      *error = "cannot create an OpenGL 3.3 window: " + lastGlfwError();
      return nullptr;
    }
    glfwMakeContextCurrent(w->window_);
    glfwSwapInterval(1);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    w->imguiCreated_ = true;
    ImGuiIO& io = ImGui::GetIO();
    // The layout file is read and written here, not by ImGui (whose writer checks nothing):
    // written through the staged write when ImGui asks (saveLayout) and at the end.
    io.IniFilename = nullptr;
    if (!w->iniFile_.empty()) {
      std::ifstream in(w->iniFile_, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      const std::string ini = text.str();
      if (!ini.empty()) ImGui::LoadIniSettingsFromMemory(ini.data(), ini.size());
    }
    std::error_code ec;
    if (fs::exists(kUiFont, ec)) io.Fonts->AddFontFromFileTTF(kUiFont, kUiFontPixels);
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 0.0f;
    ImGui_ImplGlfw_InitForOpenGL(w->window_, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    w->backendsReady_ = true;
    return w;
  }

  ~EditorWindow() {
    if (imguiCreated_) {
      ImGui::GetIO().WantSaveIniSettings = true;
      if (const std::string error = saveLayout(); !error.empty()) std::cerr << "aoas edit: " << error << "\n";
    }
    if (backendsReady_) {
      ImGui_ImplOpenGL3_Shutdown();
      ImGui_ImplGlfw_Shutdown();
    }
    if (imguiCreated_) ImGui::DestroyContext();
    if (window_) glfwDestroyWindow(window_);
    glfwTerminate();
  }
  EditorWindow(const EditorWindow&) = delete;
  EditorWindow& operator=(const EditorWindow&) = delete;

  GLFWwindow* handle() const { return window_; }

  // The window layout (ImGui's ini text), when ImGui says it changed: "" or the error.
  std::string saveLayout() {
    ImGuiIO& io = ImGui::GetIO();
    if (iniFile_.empty() || !io.WantSaveIniSettings) return "";
    io.WantSaveIniSettings = false;
    std::size_t size = 0;
    const char* ini = ImGui::SaveIniSettingsToMemory(&size);
    const std::string reason = writeFileStaged(iniFile_, std::string_view(ini, size));
    return reason.empty() ? "" : "cannot write the window layout " + iniFile_ + ": " + reason;
  }

 private:
  EditorWindow() = default;
  GLFWwindow* window_ = nullptr;
  std::string iniFile_;  // ImGui keeps the pointer: it must live as long as the context
  bool imguiCreated_ = false;
  bool backendsReady_ = false;
};

// ---- The editor.
struct ConfigFiles {
  std::string folder;
  std::string settings;
  std::string imguiIni;
};

ConfigFiles configFiles() {
  ConfigFiles files;
  files.folder = configDirectory();
  if (files.folder.empty()) return files;
  std::error_code ec;
  fs::create_directories(files.folder, ec);
  if (ec) {
    std::cerr << "aoas edit: warning: cannot create " << files.folder << " (" << ec.message()
              << "); settings, layout and recovery are off\n";
    return {};
  }
  const fs::path folder(files.folder);
  files.settings = (folder / "editor-settings.json").string();
  files.imguiIni = (folder / "imgui.ini").string();
  return files;
}

class EditorApp final : public ScriptHost {
 public:
  EditorApp(EditorWindow& window, const ConfigFiles& files, EditorSettings settings, InitialDocument initial,
            std::optional<ScriptRunner> script)
      : window_(window),
        files_(files),
        settings_(std::move(settings)),
        document_(std::move(initial.document)),
        script_(std::move(script)),
        scripted_(script_.has_value()),
        status_(std::move(initial.status)) {
    if (!initial.messageTitle.empty()) showMessage(message_, initial.messageTitle, initial.messageLines);
    if (!document_.untitled() && fs::exists(document_.path())) remember(document_.path());
    presets_ = findPresets({AOAS_SOURCE_DIR, fs::current_path().string()});
    std::string error;
    preview_ = SkyPreview::create(document_.style(), &error);
    if (!preview_) rendererError_ = "No GPU preview: " + error;
    claimRecoveryFiles();
    offerNextRecoveryFile();
    glfwSetWindowUserPointer(window_.handle(), this);
    glfwSetDropCallback(window_.handle(), [](GLFWwindow* w, int count, const char** paths) {
      if (count > 0) static_cast<EditorApp*>(glfwGetWindowUserPointer(w))->requestOpen(paths[0]);
    });
    // In front of the callback ImGui's backend installed, handing every event on to it (text
    // fields, navigation).
    imguiKeyCallback_ =
        glfwSetKeyCallback(window_.handle(), [](GLFWwindow* w, int key, int scancode, int action, int mods) {
          static_cast<EditorApp*>(glfwGetWindowUserPointer(w))->keyEvent(w, key, scancode, action, mods);
        });
  }

  ~EditorApp() override {
    glfwSetKeyCallback(window_.handle(), imguiKeyCallback_);
    glfwSetDropCallback(window_.handle(), nullptr);
  }

  EditorExit run() {
    while (running_) frame();
    finish();
    return exit_;
  }

  // ScriptHost
  StyleDocument& document() override { return document_; }
  std::string newDocument() override {
    replaceDocument(StyleDocument());
    return "";
  }
  std::string openFile(const std::string& path) override {
    StyleLoadResult loaded = loadStyleFile(path);
    if (!loaded.ok()) return joinLines(loaded.errors);
    openDocument({path, std::move(*loaded.style), std::move(loaded.warnings)});
    return "";
  }
  std::string saveFile(const std::string& path) override {
    return path.empty() ? saveDocument() : saveDocumentAs(path);
  }
  std::string requestScreenshot(const std::string& path) override {
    screenshotPath_ = path;
    return "";
  }
  bool busy() const override {
    return screenshotPath_.has_value() || !scriptedTaps_.empty() || recoveryOffer_.answer.has_value();
  }
  void showView(PreviewView view) override { view_.view = view; }
  void setCamera(const Camera& camera) override { view_.camera = camera; }
  void tapKeys(const std::vector<KeyChord>& chords) override {
    scriptedTaps_.insert(scriptedTaps_.end(), chords.begin(), chords.end());
  }
  std::string answerRecovery(bool recover) override {
    if (!offered_ || recoveryOffer_.answer) return "recovery: no recovery file is offered";
    recoveryOffer_.answer = recover ? RecoveryChoice::Recover : RecoveryChoice::Discard;
    return "";
  }
  void quit() override { queued_.push_back(QuitEditor{}); }

 private:
  // ---- One frame.
  void frame() {
    waitForEvents();
    tapScriptedKeys();
    if (glfwWindowShouldClose(window_.handle())) {
      glfwSetWindowShouldClose(window_.handle(), GLFW_FALSE);
      requestGuarded(QuitEditor{});
    }
    const double now = glfwGetTime();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();

    // The shortcuts first: a scripted tap (delivered before this frame began) acts before the
    // script's next command.
    handleShortcuts();
    runScriptStep();
    drawMenuBar();
    drawStyleWindow();
    placePreviewWindowFirstTime();
    previewWindow_.draw(document_, view_, tools_, preview_.get(), rendererError_, now);
    drawExportDialog(exportDialog_, exportJob_, document_.style());
    drawModalDialogs();
    // An edit stays open while its widget is held (a slider drag, a handle drag, typing) and
    // becomes one undo step when it is let go.
    if (document_.editOpen() && !ImGui::IsAnyItemActive()) document_.commitEdit();

    ImGui::Render();
    if (const std::string error = window_.saveLayout(); !error.empty()) status_ = error;
    int width = 0, height = 0;
    glfwGetFramebufferSize(window_.handle(), &width, &height);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width, height);
    glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    takeRequestedScreenshot(width, height);
    glfwSwapBuffers(window_.handle());

    applyQueuedActions();
    offerNextRecoveryFile();
    updateTitle();
    keepRecoveryFile(now);
    measureAccuracyWhenSettled(now);
  }

  void waitForEvents() {
    const bool busy = (script_ && !script_->finished()) || !previewWindow_.settled() || frames_ < 3;
    ++frames_;
    if (busy)
      glfwPollEvents();
    else
      glfwWaitEventsTimeout(kIdleFrameSeconds);
  }

  void runScriptStep() {
    if (!script_ || script_->finished()) return;
    const std::string error = script_->step(*this);
    if (!error.empty()) failScript(error);
  }

  void failScript(const std::string& error) {
    exit_ = {1, error};
    script_.reset();
    queued_.push_back(QuitEditor{});
  }

  // A screenshot waits for the preview to finish refining (or, should it never settle, a while).
  void takeRequestedScreenshot(int width, int height) {
    if (!screenshotPath_) return;
    if (!previewWindow_.settled() && ++screenshotWaitFrames_ < kMaxScreenshotWaitFrames) return;
    screenshotWaitFrames_ = 0;
    const std::string error = saveScreenshot(*screenshotPath_, width, height);
    screenshotPath_.reset();
    if (!error.empty()) failScript(error);
  }

  // ---- Keys, shortcuts and menus.
  void keyEvent(GLFWwindow* window, int key, int scancode, int action, int mods) {
    if (imguiKeyCallback_) imguiKeyCallback_(window, key, scancode, action, mods);
    keyPresses_.record({key, keyAction(action), unsigned(mods)});
  }

  // A script's taps come through the key callback between two frames, as the window system's do.
  void tapScriptedKeys() {
    for (const KeyChord& chord : scriptedTaps_)
      for (const KeyEvent& event : tapEvents(chord))
        keyEvent(window_.handle(), event.key, glfwGetKeyScancode(event.key), glfwAction(event.action),
                 int(event.modifiers));
    scriptedTaps_.clear();
  }

  // Every press since the last frame, each once (the key may be up again by now).
  void handleShortcuts() {
    const std::vector<KeyPress> presses = keyPresses_.takeAll();
    // A modal dialog has the keyboard: presses made meanwhile are dropped, not run once it closes.
    if (ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId)) return;
    const bool typing = ImGui::GetIO().WantTextInput;
    for (const KeyPress& press : presses) {
      const Shortcut shortcut = shortcutFor(press);
      if (typing && textFieldsKeep(shortcut)) continue;
      runShortcut(shortcut);
      // The presses after one that opened a dialog were meant for the dialog.
      if (fileDialog_.openRequested || unsaved_.openRequested || message_.openRequested) break;
    }
  }

  void runShortcut(Shortcut shortcut) {
    switch (shortcut) {
      case Shortcut::New: requestGuarded(NewDocument{}); break;
      case Shortcut::Open: openFileDialog(fileDialog_, FilePurpose::Open, suggestedFolder()); break;
      case Shortcut::Save: saveOrAsk(); break;
      case Shortcut::SaveAs: askSaveAs(); break;
      case Shortcut::Export: exportDialog_.visible = true; break;
      case Shortcut::Quit: requestGuarded(QuitEditor{}); break;
      case Shortcut::Undo: undo(); break;
      case Shortcut::Redo: redo(); break;
      case Shortcut::None: break;
    }
  }

  void drawMenuBar() {
    if (!ImGui::BeginMainMenuBar()) return;
    if (ImGui::BeginMenu("File")) {
      if (ImGui::MenuItem("New", "Ctrl+N")) requestGuarded(NewDocument{});
      if (ImGui::MenuItem("Open...", "Ctrl+O")) openFileDialog(fileDialog_, FilePurpose::Open, suggestedFolder());
      drawRecentFilesMenu();
      ImGui::Separator();
      if (ImGui::MenuItem("Save", "Ctrl+S")) saveOrAsk();
      if (ImGui::MenuItem("Save As...", "Ctrl+Shift+S")) askSaveAs();
      ImGui::Separator();
      if (ImGui::MenuItem("Export...", "Ctrl+E")) exportDialog_.visible = true;
      ImGui::Separator();
      if (ImGui::MenuItem("Quit", "Ctrl+Q")) requestGuarded(QuitEditor{});
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
      if (ImGui::MenuItem("Undo", "Ctrl+Z", false, document_.canUndo())) undo();
      if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z", false, document_.canRedo())) redo();
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
      if (ImGui::MenuItem("Camera", nullptr, view_.view == PreviewView::Camera)) view_.view = PreviewView::Camera;
      if (ImGui::MenuItem("Dome", nullptr, view_.view == PreviewView::Dome)) view_.view = PreviewView::Dome;
      if (ImGui::MenuItem("Cube cross", nullptr, view_.view == PreviewView::CubeCross))
        view_.view = PreviewView::CubeCross;
      ImGui::Separator();
      if (ImGui::MenuItem("Reset camera")) view_.camera = ViewState{}.camera;
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Presets")) {
      if (presets_.empty()) ImGui::TextDisabled("No styles/ folder found");
      for (const Preset& preset : presets_)
        if (ImGui::MenuItem(preset.name.c_str())) loadPreset(preset);
      ImGui::EndMenu();
    }
    ImGui::TextDisabled("   %s%s   %zu undo / %zu redo", document_.displayName().c_str(), document_.dirty() ? " *" : "",
                        document_.undoSteps(), document_.redoSteps());
    ImGui::EndMainMenuBar();
  }

  void drawRecentFilesMenu() {
    if (!ImGui::BeginMenu("Open Recent", !settings_.recentFiles.empty())) return;
    std::optional<std::string> chosen;
    for (const std::string& file : settings_.recentFiles)
      if (ImGui::MenuItem(file.c_str())) chosen = file;
    ImGui::Separator();
    if (ImGui::MenuItem("Clear the list")) {
      settings_.recentFiles.clear();
      persistSettings();
    }
    ImGui::EndMenu();
    if (chosen) requestOpen(*chosen);
  }

  // The area below the main menu bar. (The viewport's work area only learns of the menu bar
  // at the end of the first frame, too late for first-use placement.)
  static std::pair<ImVec2, ImVec2> areaBelowMenuBar() {
    const ImGuiViewport* viewport = ImGui::GetMainViewport();
    const float menuBar = ImGui::GetFrameHeight();
    return {ImVec2(viewport->Pos.x, viewport->Pos.y + menuBar), ImVec2(viewport->Size.x, viewport->Size.y - menuBar)};
  }

  void drawStyleWindow() {
    const auto [origin, size] = areaBelowMenuBar();
    ImGui::SetNextWindowPos(origin, ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(kStylePanelWidth, size.y), ImGuiCond_FirstUseEver);
    const std::string title = "Style - " + document_.displayName() + (document_.dirty() ? " *" : "") + "###style";
    if (ImGui::Begin(title.c_str())) {
      Style draft = document_.style();
      if (stylePanels(draft, tools_, renderReadout())) document_.update(draft);
      if (!status_.empty()) {
        ImGui::Separator();
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextDisabled("%s", status_.c_str());
        ImGui::PopTextWrapPos();
      }
    }
    ImGui::End();
  }

  // The preview fills the rest of the window the first time (imgui.ini remembers it after).
  static void placePreviewWindowFirstTime() {
    const auto [origin, size] = areaBelowMenuBar();
    ImGui::SetNextWindowPos(ImVec2(origin.x + kStylePanelWidth, origin.y), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(size.x - kStylePanelWidth, size.y), ImGuiCond_FirstUseEver);
  }

  RenderReadout renderReadout() const {
    const PreviewStats& stats = previewWindow_.stats();
    RenderReadout r;
    r.frameMs = 1000.0 / std::max(double(ImGui::GetIO().Framerate), 1e-3);
    r.skyPassMs = stats.fullPassMs;
    r.timingSource = stats.timingSource;
    r.previewWidth = stats.fullSize.x;
    r.previewHeight = stats.fullSize.y;
    r.previewScale = stats.shownScale;
    r.accuracy = accuracy_.latest();
    r.accuracyCurrent = r.accuracy && r.accuracy->styleRevision == document_.revision();
    return r;
  }

  void drawModalDialogs() {
    switch (drawUnsavedChangesDialog(unsaved_)) {
      case UnsavedChoice::Save: saveThenContinue(); break;
      case UnsavedChoice::Discard: queueAwaited(); break;
      case UnsavedChoice::Cancel: awaited_.reset(); break;
      case UnsavedChoice::Pending: break;
    }
    const FileDialogAnswer answer = drawFileDialog(fileDialog_);
    if (answer.cancelled) afterSaveAs_.reset();
    if (answer.path) fileChosen(*answer.path);
    drawMessageDialog(message_);
    switch (drawRecoveryDialog(recoveryOffer_)) {
      case RecoveryChoice::Recover: recover(); break;
      case RecoveryChoice::Discard: discardRecovery(); break;
      case RecoveryChoice::Pending: break;
    }
  }

  // ---- Documents.
  void undo() {
    if (!document_.undo()) status_ = "Nothing to undo.";
  }
  void redo() {
    if (!document_.redo()) status_ = "Nothing to redo.";
  }

  std::string suggestedFolder() const {
    const fs::path folder = document_.untitled() ? fs::current_path() : fs::path(document_.path()).parent_path();
    return (folder / "").string();
  }

  void requestGuarded(const DocumentAction& action) {
    if (!document_.dirty()) {
      queued_.push_back(action);
      return;
    }
    awaited_ = action;
    unsaved_.documentName = document_.displayName();
    unsaved_.actionName = describeForQuestion(action);
    unsaved_.openRequested = true;
  }

  void requestOpen(const std::string& path) {
    StyleLoadResult loaded = loadStyleFile(path);
    if (!loaded.ok()) {
      // The current style stays as it is.
      showMessage(message_, "Could not open " + path + ":", loaded.errors);
      return;
    }
    requestGuarded(OpenDocument{path, std::move(*loaded.style), std::move(loaded.warnings)});
  }

  void queueAwaited() {
    if (awaited_) queued_.push_back(*awaited_);
    awaited_.reset();
  }

  void saveThenContinue() {
    if (document_.untitled()) {
      afterSaveAs_ = awaited_;
      awaited_.reset();
      askSaveAs();
      return;
    }
    const std::string error = saveDocument();
    if (!error.empty()) {
      awaited_.reset();
      showMessage(message_, "Could not save:", {error});
      return;
    }
    queueAwaited();
  }

  void saveOrAsk() {
    if (document_.untitled()) return askSaveAs();
    const std::string error = saveDocument();
    if (!error.empty()) showMessage(message_, "Could not save:", {error});
  }

  void askSaveAs() {
    const std::string initial =
        document_.untitled() ? suggestedFolder() + safeFileStem(document_.style().name) + ".json" : document_.path();
    openFileDialog(fileDialog_, FilePurpose::SaveAs, initial);
  }

  void fileChosen(const std::string& path) {
    if (fileDialog_.purpose == FilePurpose::Open) {
      requestOpen(path);
      return;
    }
    const std::string error = saveDocumentAs(path);
    if (!error.empty()) {
      rejectFileDialogPath(fileDialog_, error);
      return;
    }
    if (afterSaveAs_) queued_.push_back(*afterSaveAs_);
    afterSaveAs_.reset();
  }

  std::string saveDocument() {
    const std::string error = document_.save();
    if (error.empty()) savedStatus();
    return error;
  }

  std::string saveDocumentAs(const std::string& path) {
    const std::string error = document_.saveAs(path);
    if (error.empty()) savedStatus();
    return error;
  }

  void savedStatus() {
    remember(document_.path());
    status_ = "Saved " + document_.path();
  }

  void remember(const std::string& path) {
    rememberRecentFile(settings_, path);
    persistSettings();
  }

  void persistSettings() {
    if (files_.settings.empty()) return;
    if (const std::string error = saveSettings(settings_, files_.settings); !error.empty())
      std::cerr << "aoas edit: warning: " << error << "\n";
  }

  void loadPreset(const Preset& preset) {
    StyleLoadResult loaded = loadStyleFile(preset.path);
    if (!loaded.ok()) {
      showMessage(message_, "Could not load the preset " + preset.path + ":", loaded.errors);
      return;
    }
    // A starting point: an undoable edit of this document, so no preset file is ever saved over.
    document_.apply(*loaded.style);
    status_ = "Preset " + preset.name + " loaded (Ctrl+Z to go back).";
  }

  void replaceDocument(StyleDocument next) {
    document_ = std::move(next);
    tools_.selection = {};
    tools_.drawing.splineStart.reset();
  }

  void applyQueuedActions() {
    std::vector<DocumentAction> actions;
    actions.swap(queued_);
    for (DocumentAction& action : actions) {
      if (std::holds_alternative<QuitEditor>(action))
        running_ = false;
      else if (std::holds_alternative<NewDocument>(action))
        replaceDocument(StyleDocument());
      else
        openDocument(std::get<OpenDocument>(std::move(action)));
    }
  }

  void openDocument(OpenDocument opened) {
    replaceDocument(StyleDocument(std::move(opened.style), opened.path));
    remember(opened.path);
    status_ = "Opened " + opened.path;
    if (!opened.warnings.empty())
      showMessage(message_, "Opened " + opened.path + " with warnings:", std::move(opened.warnings));
  }

  void updateTitle() {
    const std::string title = document_.displayName() + (document_.dirty() ? " *" : "") + " - " + kAppName;
    if (title == title_) return;
    title_ = title;
    glfwSetWindowTitle(window_.handle(), title.c_str());
  }

  // ---- Recovery.
  // This editor's own recovery file, and those of editors that ended without a clean quit.
  void claimRecoveryFiles() {
    if (files_.folder.empty()) return;
    std::string error;
    ownRecovery_ = claimRecoveryFile(files_.folder, &error);
    if (!error.empty()) std::cerr << "aoas edit: warning: " << error << "; recovery is off\n";
    std::vector<std::string> warnings;
    orphans_ = findOrphanedRecoveryFiles(files_.folder, &warnings);
    for (const std::string& warning : warnings) std::cerr << "aoas edit: warning: " << warning << "\n";
  }

  // One file at a time, and only while the document has no unsaved changes: recovering replaces
  // the document, and must not replace the unsaved changes recovered from the file before.
  void offerNextRecoveryFile() {
    while (!offered_ && !orphans_.empty() && !document_.dirty()) {
      RecoveryFileLock file = std::move(orphans_.front());
      orphans_.erase(orphans_.begin());
      RecoveryReadResult read = readRecoveryFile(file.recoveryFile());
      if (!read.session) {  // damaged, or removed meanwhile
        if (!read.error.empty()) std::cerr << "aoas edit: warning: " << read.error << "; removing it\n";
        file.removeFiles();
        continue;
      }
      recoveryOffer_.documentName =
          read.session->documentPath.empty() ? std::string("an untitled style") : read.session->documentPath;
      recoveryOffer_.recoveryFile = file.recoveryFile();
      recoveryOffer_.more = orphans_.size();
      recoveryOffer_.openRequested = true;
      offered_ = RecoveryOffer{std::move(file), std::move(*read.session)};
    }
  }

  void recover() {
    if (!offered_) return;
    RecoveryOffer offer = std::move(*offered_);
    offered_.reset();
    replaceDocument(StyleDocument::recovered(std::move(offer.session.style), offer.session.documentPath));
    status_ = "Recovered the unsaved changes: save them to keep them.";
    if (!orphans_.empty())
      status_ += " The next of " + std::to_string(orphans_.size()) + " more recovery files is offered once they are.";
    // The changes move to this editor's own recovery file before the other one goes.
    if (!ownRecovery_.locked()) {
      status_ += " (" + offer.file.recoveryFile() + " is kept: this editor has no recovery file of its own.)";
      return;
    }
    if (const std::string error = writeOwnRecoveryFile(glfwGetTime()); !error.empty()) {
      status_ = error + "; " + offer.file.recoveryFile() + " is kept";
      return;
    }
    if (const std::string error = offer.file.removeFiles(); !error.empty())
      std::cerr << "aoas edit: warning: " << error << "\n";
  }

  void discardRecovery() {
    if (!offered_) return;
    if (const std::string error = offered_->file.removeFiles(); !error.empty())
      std::cerr << "aoas edit: warning: " << error << "\n";
    offered_.reset();
  }

  std::string writeOwnRecoveryFile(double now) {
    const std::string error = writeRecoveryFile(ownRecovery_.recoveryFile(), document_);
    autosave_.written(now, document_.revision());
    return error;
  }

  void keepRecoveryFile(double now) {
    if (!ownRecovery_.locked()) return;
    switch (autosave_.next(now, document_.revision(), document_.dirty())) {
      case RecoveryAction::Write:
        if (const std::string error = writeOwnRecoveryFile(now); !error.empty()) status_ = error;
        break;
      case RecoveryAction::Remove:
        removeRecoveryFile(ownRecovery_.recoveryFile());
        autosave_.removed();
        break;
      case RecoveryAction::None: break;
    }
  }

  void measureAccuracyWhenSettled(double now) {
    if (document_.revision() != lastRevision_) {
      lastRevision_ = document_.revision();
      lastRevisionChange_ = now;
    }
    if (document_.editOpen() || accuracyRevision_ == lastRevision_ ||
        now - lastRevisionChange_ < kAccuracySettleSeconds)
      return;
    accuracy_.request(document_.style(), lastRevision_);
    accuracyRevision_ = lastRevision_;
  }

  // A clean quit: this editor's recovery file goes (others' not yet offered or answered stay),
  // the window's size and the recent files stay.
  void finish() {
    if (scripted_) reportTimings();
    if (const std::string error = ownRecovery_.removeFiles(); !error.empty())
      std::cerr << "aoas edit: warning: " << error << "\n";
    if (exportJob_.running()) exportJob_.cancel();
    glfwGetWindowSize(window_.handle(), &settings_.windowWidth, &settings_.windowHeight);
    persistSettings();
  }

  // A scripted session ends with what the preview measured (the logs of tests and benchmarks).
  void reportTimings() const {
    const PreviewStats& stats = previewWindow_.stats();
    if (stats.fullPassMs)
      std::cerr << "aoas edit: sky pass " << *stats.fullPassMs << " ms at " << stats.fullSize.x << "x"
                << stats.fullSize.y << " (" << stats.timingSource << "); ";
    if (stats.panoramaHeight > 0)
      std::cerr << "cloud panorama " << stats.panoramaRows << " of " << stats.panoramaHeight << " rows; ";
    std::cerr << "frame " << 1000.0 / std::max(double(ImGui::GetIO().Framerate), 1e-3)
              << " ms (mean of recent frames); " << (preview_ ? preview_->description() : rendererError_) << "\n";
  }

  EditorWindow& window_;
  ConfigFiles files_;
  EditorSettings settings_;
  StyleDocument document_;
  std::optional<ScriptRunner> script_;
  bool scripted_;
  std::vector<Preset> presets_;
  std::unique_ptr<SkyPreview> preview_;
  std::string rendererError_;
  PreviewWindow previewWindow_;
  ViewState view_;
  EditingTools tools_;
  AccuracyMonitor accuracy_;
  ExportJob exportJob_;

  FileDialogState fileDialog_;
  UnsavedChangesState unsaved_;
  MessageState message_;
  RecoveryOfferState recoveryOffer_;
  ExportDialogState exportDialog_;

  KeyPressQueue keyPresses_;
  GLFWkeyfun imguiKeyCallback_ = nullptr;
  std::vector<KeyChord> scriptedTaps_;  // delivered at the start of the next frame

  struct RecoveryOffer {
    RecoveryFileLock file;
    RecoveredSession session;
  };
  RecoveryFileLock ownRecovery_;
  std::vector<RecoveryFileLock> orphans_;  // not offered yet, newest first
  std::optional<RecoveryOffer> offered_;

  std::vector<DocumentAction> queued_;
  std::optional<DocumentAction> awaited_;      // asked about unsaved changes
  std::optional<DocumentAction> afterSaveAs_;  // runs once Save As succeeds
  std::optional<std::string> screenshotPath_;
  int screenshotWaitFrames_ = 0;
  AutosaveSchedule autosave_;
  std::uint64_t lastRevision_ = 0;
  double lastRevisionChange_ = 0.0;
  std::uint64_t accuracyRevision_ = 0;
  std::string status_;
  std::string title_;
  long frames_ = 0;
  bool running_ = true;
  EditorExit exit_;
};

}  // namespace

EditorExit runEditor(const EditorOptions& options) {
  std::optional<ScriptRunner> script;
  if (!options.scriptPath.empty()) {
    ScriptParseResult parsed = loadScriptFile(options.scriptPath);
    if (!parsed.ok()) return {1, joinLines(parsed.errors)};
    script.emplace(std::move(parsed.commands));
  }
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) return exportWithoutDisplay(options, "DISPLAY is not set");

  const ConfigFiles files = configFiles();
  std::string warning;
  EditorSettings settings = loadSettings(files.settings, &warning);
  if (!warning.empty()) std::cerr << "aoas edit: warning: " << warning << "\n";
  std::string error;
  std::unique_ptr<EditorWindow> window = EditorWindow::open(settings, files.imguiIni, &error);
  if (!window) return exportWithoutDisplay(options, error);
  EditorApp app(*window, files, std::move(settings), initialDocument(options.stylePath), std::move(script));
  return app.run();
}

}  // namespace sky::editor
