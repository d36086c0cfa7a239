// The editor's window-less logic: the document (undo, coalescing, dirty, saving), shape
// editing, picking round trips, the hue mapping, recovery, settings, scripts, key presses, the
// preview's resolution schedule and the background jobs. No display, no GL.
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

#include "editor/accuracy_monitor.h"
#include "editor/document.h"
#include "editor/export_job.h"
#include "editor/key_presses.h"
#include "sky_core/hue.h"
#include "editor/picking.h"
#include "editor/preview_schedule.h"
#include "editor/recovery.h"
#include "editor/script.h"
#include "editor/settings.h"
#include "editor/shape_editing.h"
#include "sky_core/sky_params.h"
#include "sky_core/style_json.h"

namespace fs = std::filesystem;
using namespace sky;
using namespace sky::editor;

namespace {

// A fresh folder under the system's temporary folder, removed at the end of the test.
class TempFolder {
 public:
  TempFolder() {
    static int counter = 0;
    path_ = fs::temp_directory_path() /
            ("aoas-editor-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

bool loadsBack(const Style& style) { return parseStyle(serializeStyle(style), "<test>").ok(); }

Style styleWithElevation(double elevationDeg) {
  Style s = defaultStyle();
  s.sun.elevationDeg = elevationDeg;
  return s;
}

// The angle between two directions, in degrees (atan2 keeps small angles exact, acos would not).
double angleDeg(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / M_PI;
}

// Directions spread over the whole sphere (a Fibonacci lattice).
std::vector<glm::dvec3> sphereDirections(int count) {
  std::vector<glm::dvec3> dirs;
  for (int i = 0; i < count; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / count, r = std::sqrt(1.0 - y * y), phi = i * 2.39996322972865332;
    dirs.emplace_back(r * std::cos(phi), y, r * std::sin(phi));
  }
  return dirs;
}

}  // namespace

// ---------------------------------------------------------------------------------------
TEST_CASE("hue: a coefficient is its colour (largest channel 1) times its strength") {
  const Rgb rayleigh{5.802e-3, 13.558e-3, 33.1e-3};
  const ColourStrength cs = colourStrengthFromCoefficient(rayleigh);
  CHECK(cs.strength == doctest::Approx(33.1e-3));
  CHECK(cs.colour[2] == doctest::Approx(1.0));
  CHECK(cs.colour[0] == doctest::Approx(5.802 / 33.1));
  const Rgb back = coefficientFromColourStrength(cs.colour, cs.strength);
  for (int c = 0; c < 3; ++c) CHECK(back[size_t(c)] == doctest::Approx(rayleigh[size_t(c)]).epsilon(1e-12));

  // A dimmer pick of the same hue is the same coefficient: brightness lives in the strength.
  const Rgb dim = coefficientFromColourStrength({0.1, 0.2, 0.4}, 0.02);
  CHECK(dim[2] == doctest::Approx(0.02));
  CHECK(dim[1] == doctest::Approx(0.01));
  CHECK(dim[0] == doctest::Approx(0.005));

  // Zero and black: no coefficient, and a white colour to start from.
  CHECK(colourStrengthFromCoefficient({0, 0, 0}).strength == 0.0);
  CHECK(colourStrengthFromCoefficient({0, 0, 0}).colour == Rgb{1, 1, 1});
  CHECK(coefficientFromColourStrength({0, 0, 0}, 1.0) == Rgb{0, 0, 0});
  CHECK(coefficientFromColourStrength({1, 0.5, 0}, 0.0) == Rgb{0, 0, 0});
}

// ---------------------------------------------------------------------------------------
TEST_CASE("picking: camera view round trips, centre, edges and behind") {
  const Camera camera{30.0, 15.0, 70.0};
  const ScreenRect area{{100.0, 40.0}, {800.0, 450.0}};
  const ViewProjection view = ViewProjection::camera(camera, area);

  // The centre looks along the camera's axis; the top edge's centre is fov/2 above it.
  const glm::dvec3 centre = *view.directionAt(area.min + 0.5 * area.size);
  CHECK(angleDeg(centre, directionFromAzimuthElevation(30.0, 15.0)) < 1e-9);
  const glm::dvec3 top = *view.directionAt({area.min.x + 0.5 * area.size.x, area.min.y});
  CHECK(angleDeg(top, centre) == doctest::Approx(35.0).epsilon(1e-9));
  CHECK(top.y > centre.y);

  // Screen -> direction -> screen over a grid, to a millionth of a pixel.
  for (double fx : {0.0, 0.1, 0.37, 0.5, 0.93, 1.0})
    for (double fy : {0.0, 0.25, 0.5, 0.81, 1.0}) {
      const glm::dvec2 p = area.min + glm::dvec2(fx, fy) * area.size;
      const auto back = view.screenPoint(*view.directionAt(p));
      REQUIRE(back);
      CHECK(glm::length(*back - p) < 1e-6);
    }
  // Agrees with the core's own pixel -> ray mapping (pixel centres).
  const glm::dvec3 ray = cameraRayDirection(camera, 10.0, 20.0, 800, 450);
  CHECK(angleDeg(*view.directionAt(area.min + glm::dvec2(10.5, 20.5)), ray) < 1e-9);

  // Behind the camera there is no screen point.
  CHECK_FALSE(view.screenPoint(-centre));
}

TEST_CASE("picking: dome view is the inverse of domeDirection") {
  const ScreenRect area{{0.0, 0.0}, {600.0, 400.0}};
  const ViewProjection dome = ViewProjection::dome(area);
  CHECK(dome.imageRect().size == glm::dvec2(400.0, 400.0));
  CHECK(dome.imageRect().min == glm::dvec2(100.0, 0.0));
  const glm::dvec2 centre = dome.imageRect().min + 200.0;
  CHECK(angleDeg(*dome.directionAt(centre), {0, 1, 0}) < 1e-9);
  // Azimuth 0 (-Z) at the top of the circle, 90 (+X) at its right, both on the horizon.
  CHECK(angleDeg(*dome.directionAt({centre.x, 0.0}), {0, 0, -1}) < 1e-9);
  CHECK(angleDeg(*dome.directionAt({500.0, centre.y}), {1, 0, 0}) < 1e-9);
  for (const glm::dvec3& d : sphereDirections(200)) {
    if (d.y < -0.99) continue;  // near the nadir the fisheye runs past the square's corners
    const auto p = dome.screenPoint(d);
    REQUIRE(p);
    CHECK(angleDeg(*dome.directionAt(*p), d) < 1e-7);
  }
}

TEST_CASE("picking: cube cross faces as the OpenGL target writes them") {
  const ScreenRect area{{10.0, 20.0}, {820.0, 600.0}};
  const ViewProjection cross = ViewProjection::cubeCross(area);
  CHECK(cross.crossCellSize() == 200.0);
  // +X sits in the middle row's third cell, and its centre looks along +X.
  const ScreenRect px = cross.crossCell(0);
  CHECK(px.min == cross.imageRect().min + glm::dvec2(400.0, 200.0));
  CHECK(angleDeg(*cross.directionAt(px.min + 100.0), {1, 0, 0}) < 1e-9);
  CHECK(angleDeg(*cross.directionAt(cross.crossCell(2).min + 100.0), {0, 1, 0}) < 1e-9);
  // The cells agree with the export's own face bases.
  for (int face = 0; face < 6; ++face) {
    const ViewBasis b = targetFaceBasis(targetConvention(EngineTarget::OpenGL), face);
    const glm::dvec2 p = cross.crossCell(face).min + glm::dvec2(30.0, 170.0);
    CHECK(angleDeg(*cross.directionAt(p), dbl::faceDirection(b.forward, b.right, b.down, 0.15, 0.85)) < 1e-9);
  }
  // Empty cells see nothing; every direction has a point that maps back to it.
  CHECK_FALSE(cross.directionAt(cross.imageRect().min + glm::dvec2(10.0, 10.0)));
  for (const glm::dvec3& d : sphereDirections(300)) {
    const auto p = cross.screenPoint(d);
    REQUIRE(p);
    CHECK(angleDeg(*cross.directionAt(*p), d) < 1e-7);
  }
}

TEST_CASE("picking: sky points, horizon paths and handles") {
  const SkyPoint p{-35.0, 20.0};
  const SkyPoint back = skyPointFromDirection(directionFromSkyPoint(p));
  CHECK(back.azimuthDeg == doctest::Approx(-35.0));
  CHECK(back.elevationDeg == doctest::Approx(20.0));
  CHECK(skyPointFromDirection({1, 0, 0}).azimuthDeg == doctest::Approx(90.0));

  // The camera sees the part of the horizon in front of it as one line across the view (looking
  // along azimuth 180, where the sampled loop does not start).
  const ScreenRect area{{0.0, 0.0}, {640.0, 360.0}};
  const ViewProjection behind = ViewProjection::camera({180.0, 0.0, 60.0}, area);
  const auto lines = projectPath(behind, horizonDirections(360), 1e9);
  REQUIRE(lines.size() == 1);
  for (const glm::dvec2& q : lines.front()) CHECK(q.y == doctest::Approx(180.0));
  const ViewProjection view = ViewProjection::camera({0.0, 0.0, 60.0}, area);
  // In the cross the horizon runs along the middle row's centre, unbroken at the seams the
  // layout keeps together; it breaks once, where the row wraps from -Z back to -X.
  const ViewProjection cross = ViewProjection::cubeCross(area);
  const auto crossLines = projectPath(cross, horizonDirections(360), 0.5 * cross.crossCellSize());
  CHECK(crossLines.size() == 2);
  for (const auto& line : crossLines)
    for (const glm::dvec2& q : line)
      CHECK(q.y == doctest::Approx(cross.imageRect().min.y + 1.5 * cross.crossCellSize()));

  Style style = defaultStyle();
  style.sun.azimuthDeg = 0.0;
  style.sun.elevationDeg = 10.0;
  addShape(style, CloudShapeKind::Points, {{5.0, 5.0}});
  const glm::dvec2 sunOnScreen = *view.screenPoint(directionFromAzimuthElevation(0.0, 10.0));
  CHECK(handleAt(style, view, sunOnScreen + glm::dvec2(3.0, 0.0), 8.0) == HandleRef{HandleKind::Sun});
  const glm::dvec2 pointOnScreen = *view.screenPoint(directionFromSkyPoint({5.0, 5.0}));
  CHECK(handleAt(style, view, pointOnScreen, 8.0) == HandleRef{HandleKind::ShapePoint, 0, 0});
  CHECK_FALSE(handleAt(style, view, {5.0, 5.0}, 8.0));
}

TEST_CASE("picking: dragging grabs the sky, the wheel zooms within limits") {
  const Camera c{0.0, 10.0, 60.0};
  const Camera right = orbitCamera(c, {100.0, 0.0}, 600.0);
  CHECK(right.yawDeg < 0.0);  // the sky follows the cursor: the view turns left
  CHECK(orbitCamera(c, {0.0, 100.0}, 600.0).pitchDeg > 10.0);
  CHECK(orbitCamera(c, {0.0, 1e6}, 600.0).pitchDeg == kMaxCameraPitchDeg);
  CHECK(orbitCamera({170.0, 0.0, 60.0}, {-1000.0, 0.0}, 600.0).yawDeg <= 180.0);
  CHECK(zoomCamera(c, 1.0).fovYDeg < 60.0);
  CHECK(zoomCamera(c, -100.0).fovYDeg == kMaxFieldOfViewDeg);
  CHECK(zoomCamera(c, 100.0).fovYDeg == kMinFieldOfViewDeg);
}

// ---------------------------------------------------------------------------------------
TEST_CASE("shapes: every edit keeps a style the loader accepts") {
  Style s = defaultStyle();
  CHECK_FALSE(addShape(s, CloudShapeKind::Spline, {{0, 10}}));  // a spline needs two points
  const auto blob = addShape(s, CloudShapeKind::Points, {{0, 10}});
  const auto stroke = addShape(s, CloudShapeKind::Spline, {{0, 20}, {10, 20}});
  REQUIRE(blob);
  REQUIRE(stroke);
  CHECK(loadsBack(s));
  CHECK_FALSE(setSplineClosed(s, *stroke, true));  // two points cannot close
  CHECK_FALSE(setSplineFilled(s, *stroke, true));  // nor fill while open
  CHECK(addPoint(s, *stroke, {10, 30}) == 2);
  CHECK(setSplineClosed(s, *stroke, true));
  CHECK(setSplineFilled(s, *stroke, true));
  CHECK(loadsBack(s));
  CHECK(movePoint(s, *stroke, 1, {370.0, 95.0}));
  CHECK(s.clouds.shapes[1].points[1] == SkyPoint{10.0, 90.0});  // wrapped and clamped
  CHECK_FALSE(movePoint(s, *stroke, 7, {0, 0}));

  // A closed spline at its minimum opens instead of dying; at an open minimum the shape goes.
  CHECK((deletePoint(s, *stroke, 0) == PointRemoval::SplineOpened));
  CHECK_FALSE(s.clouds.shapes[1].closed);
  CHECK_FALSE(s.clouds.shapes[1].fill);
  CHECK(loadsBack(s));
  CHECK((deletePoint(s, *stroke, 0) == PointRemoval::ShapeRemoved));
  CHECK(s.clouds.shapes.size() == 1);
  CHECK(addPoint(s, *blob, {20, 20}) == 1);
  CHECK((deletePoint(s, *blob, 0) == PointRemoval::PointRemoved));
  CHECK((deletePoint(s, *blob, 5) == PointRemoval::Rejected));
  CHECK(loadsBack(s));

  // The format's limits.
  while (s.clouds.shapes.size() < kMaxCloudShapes) REQUIRE(addShape(s, CloudShapeKind::Points, {{0, 0}}));
  CHECK_FALSE(addShape(s, CloudShapeKind::Points, {{0, 0}}));
  while (s.clouds.shapes[0].points.size() < kMaxShapePoints) REQUIRE(addPoint(s, 0, {1, 1}));
  CHECK_FALSE(addPoint(s, 0, {1, 1}));
  CHECK(loadsBack(s));
}

// ---------------------------------------------------------------------------------------
TEST_CASE("document: a new document is clean, edits make it dirty and undoable") {
  StyleDocument doc;
  CHECK_FALSE(doc.dirty());
  CHECK(doc.untitled());
  CHECK(doc.displayName() == "Untitled");
  CHECK_FALSE(doc.canUndo());

  const auto before = doc.revision();
  doc.apply(styleWithElevation(12.0));
  CHECK(doc.dirty());
  CHECK(doc.revision() != before);
  CHECK(doc.undoSteps() == 1);
  CHECK(doc.undo());
  CHECK(doc.style().sun.elevationDeg == 30.0);
  CHECK_FALSE(doc.dirty());  // back at the state it was loaded in
  CHECK(doc.redo());
  CHECK(doc.style().sun.elevationDeg == 12.0);
  CHECK(doc.dirty());
  CHECK_FALSE(doc.redo());

  // A change to the same value is not a step.
  doc.apply(styleWithElevation(12.0));
  CHECK(doc.undoSteps() == 1);
}

TEST_CASE("document: a drag of many updates is one undo step") {
  StyleDocument doc;
  for (double e = 30.0; e >= 10.0; e -= 1.0) doc.update(styleWithElevation(e));
  CHECK(doc.editOpen());
  CHECK(doc.style().sun.elevationDeg == 10.0);
  CHECK(doc.dirty());
  doc.commitEdit();
  CHECK_FALSE(doc.editOpen());
  CHECK(doc.undoSteps() == 1);
  doc.undo();
  CHECK(doc.style().sun.elevationDeg == 30.0);

  // Undo during an open edit commits it first, then undoes it.
  doc.update(styleWithElevation(5.0));
  CHECK(doc.undo());
  CHECK(doc.style().sun.elevationDeg == 30.0);
  CHECK(doc.canRedo());

  // A drag that ends where it began leaves no step; cancel restores the start.
  StyleDocument other;
  other.update(styleWithElevation(20.0));
  other.update(defaultStyle());
  other.commitEdit();
  CHECK(other.undoSteps() == 0);
  CHECK_FALSE(other.dirty());
  other.update(styleWithElevation(20.0));
  other.cancelEdit();
  CHECK(other.style().sun.elevationDeg == 30.0);
  CHECK_FALSE(other.dirty());
}

TEST_CASE("document: a new edit after undo drops the redo branch") {
  StyleDocument doc;
  doc.apply(styleWithElevation(10.0));
  doc.apply(styleWithElevation(20.0));
  doc.undo();
  CHECK(doc.redoSteps() == 1);
  doc.apply(styleWithElevation(25.0));
  CHECK(doc.redoSteps() == 0);
  CHECK(doc.undoSteps() == 2);
}

TEST_CASE("document: the oldest steps are forgotten past the limit") {
  StyleDocument doc;
  for (std::size_t i = 0; i < StyleDocument::kMaxUndoSteps + 20; ++i)
    doc.apply(styleWithElevation(-80.0 + 0.1 * double(i)));
  CHECK(doc.undoSteps() == StyleDocument::kMaxUndoSteps);
}

TEST_CASE("document: saving is atomic, clears dirty, keeps the history") {
  TempFolder folder;
  StyleDocument doc;
  CHECK_FALSE(doc.save().empty());  // untitled: needs Save As
  doc.apply(styleWithElevation(12.0));
  const std::string file = folder.file("sky.json");
  CHECK(doc.saveAs(file) == "");
  CHECK(doc.path() == file);
  CHECK(doc.displayName() == "sky.json");
  CHECK_FALSE(doc.dirty());
  CHECK(loadStyleFile(file).style->sun.elevationDeg == 12.0);

  CHECK(doc.canUndo());  // history survives the save
  doc.undo();
  CHECK(doc.dirty());  // now differs from the file
  doc.redo();
  CHECK_FALSE(doc.dirty());

  // An open edit is committed by saving it.
  doc.update(styleWithElevation(14.0));
  CHECK(doc.save() == "");
  CHECK_FALSE(doc.editOpen());
  CHECK(loadStyleFile(file).style->sun.elevationDeg == 14.0);

  // A failed save leaves the document as it was, unsaved.
  doc.apply(styleWithElevation(15.0));
  CHECK_FALSE(doc.saveAs(folder.file("missing/sky.json")).empty());
  CHECK(doc.path() == file);
  CHECK(doc.dirty());
  for (const auto& entry : fs::directory_iterator(folder.path()))
    CHECK(entry.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("document: shape edits are undoable, a point drag is one step") {
  StyleDocument doc;
  const auto shape = doc.addShape(CloudShapeKind::Spline, {{0, 10}, {10, 10}});
  REQUIRE(shape);
  CHECK(doc.addPoint(*shape, {10, 20}) == 2);
  CHECK(doc.setSplineClosed(*shape, true));
  CHECK(doc.setSplineFilled(*shape, true));
  CHECK(doc.undoSteps() == 4);
  for (int i = 0; i < 10; ++i) CHECK(doc.movePoint(*shape, 2, {10.0 + i, 20.0 + i}));
  doc.commitEdit();
  CHECK(doc.undoSteps() == 5);
  CHECK(doc.style().clouds.shapes[0].points[2] == SkyPoint{19.0, 29.0});
  doc.undo();
  CHECK(doc.style().clouds.shapes[0].points[2] == SkyPoint{10.0, 20.0});
  CHECK((doc.deletePoint(*shape, 0) == PointRemoval::SplineOpened));
  CHECK(doc.deleteShape(*shape));
  CHECK(doc.style().clouds.shapes.empty());
  CHECK_FALSE(doc.deleteShape(0));
  while (doc.canUndo()) doc.undo();
  CHECK(doc.style().clouds.shapes.empty());
  CHECK_FALSE(doc.dirty());
}

TEST_CASE("document: a recovered document has unsaved changes") {
  StyleDocument doc = StyleDocument::recovered(styleWithElevation(3.0), "/somewhere/sky.json");
  CHECK(doc.dirty());
  CHECK(doc.displayName() == "sky.json");
  CHECK_FALSE(doc.canUndo());
}

// ---------------------------------------------------------------------------------------
TEST_CASE("recovery: a damaged file is refused with a message, never a crash (fuzzer regressions)") {
  // tests/fuzz/regressions/editor_files/recovery-format-not-a-string: json::value threw.
  for (const char* text : {R"({"format": {"format": "aoas-style"}, "style": {}})", R"({"format": 1, "style": {}})",
                           R"([1, 2])", R"({"format": "aoas-recovery", "style": []})", "\xff"}) {
    CAPTURE(text);
    const RecoveryReadResult r = parseRecoveryText(text, "recovery.json");
    CHECK_FALSE(r.session);
    CHECK(r.error == "recovery.json: not an AOAS recovery file");
  }
}

TEST_CASE("recovery: write, read back, remove") {
  TempFolder folder;
  const std::string file = folder.file("recovery.json");
  CHECK_FALSE(readRecoveryFile(file).session);
  CHECK(readRecoveryFile(file).error.empty());

  StyleDocument doc(defaultStyle(), "/tmp/some sky.json");
  Style edited = styleWithElevation(7.5);
  addShape(edited, CloudShapeKind::Points, {{1, 2}});
  doc.apply(edited);
  REQUIRE(writeRecoveryFile(file, doc) == "");
  const RecoveryReadResult read = readRecoveryFile(file);
  REQUIRE(read.session);
  CHECK(read.session->documentPath == "/tmp/some sky.json");
  CHECK(sameStyle(read.session->style, edited));
  CHECK(removeRecoveryFile(file) == "");
  CHECK_FALSE(fs::exists(file));
  CHECK(removeRecoveryFile(file) == "");

  std::ofstream(file) << "{\"format\": \"something else\"}";
  CHECK_FALSE(readRecoveryFile(file).session);
  CHECK_FALSE(readRecoveryFile(file).error.empty());
}

TEST_CASE("recovery: the schedule writes changes every few seconds and removes the file when clean") {
  AutosaveSchedule schedule(3.0);
  CHECK((schedule.next(0.0, 1, false) == RecoveryAction::None));
  CHECK((schedule.next(0.0, 2, true) == RecoveryAction::Write));
  schedule.written(0.0, 2);
  CHECK((schedule.next(1.0, 2, true) == RecoveryAction::None));  // nothing new
  CHECK((schedule.next(1.0, 3, true) == RecoveryAction::None));  // too soon
  CHECK((schedule.next(3.5, 3, true) == RecoveryAction::Write));
  schedule.written(3.5, 3);
  CHECK((schedule.next(4.0, 4, false) == RecoveryAction::Remove));  // saved
  schedule.removed();
  CHECK((schedule.next(5.0, 4, false) == RecoveryAction::None));
}

TEST_CASE("recovery: two editors write and remove only their own files") {
  TempFolder folder;
  std::string error;
  // Two claims in one process hold separate locks (flock locks belong to the open file), as two
  // editor processes do.
  RecoveryFileLock first = claimRecoveryFile(folder.path().string(), &error);
  RecoveryFileLock second = claimRecoveryFile(folder.path().string(), &error);
  REQUIRE(error == "");
  REQUIRE(first.locked());
  REQUIRE(second.locked());
  const std::string pid = std::to_string(::getpid());
  CHECK(fs::path(first.recoveryFile()).filename() == "recovery-" + pid + ".json");
  CHECK(fs::path(second.recoveryFile()).filename() == "recovery-" + pid + "-1.json");
  CHECK(fs::exists(recoveryLockFile(first.recoveryFile())));

  StyleDocument one, two;
  one.apply(styleWithElevation(11.0));
  two.apply(styleWithElevation(22.0));
  REQUIRE(writeRecoveryFile(first.recoveryFile(), one) == "");
  REQUIRE(writeRecoveryFile(second.recoveryFile(), two) == "");
  CHECK(readRecoveryFile(first.recoveryFile()).session->style.sun.elevationDeg == 11.0);
  CHECK(readRecoveryFile(second.recoveryFile()).session->style.sun.elevationDeg == 22.0);
  // Neither is offered while both are held.
  std::vector<std::string> warnings;
  CHECK(findOrphanedRecoveryFiles(folder.path().string(), &warnings).empty());
  CHECK(warnings.empty());

  // The second quits cleanly: its files go, the first's stay.
  CHECK(second.removeFiles() == "");
  CHECK_FALSE(second.locked());
  CHECK_FALSE(fs::exists(folder.file("recovery-" + pid + "-1.json")));
  CHECK_FALSE(fs::exists(folder.file("recovery-" + pid + "-1.lock")));
  CHECK(readRecoveryFile(first.recoveryFile()).session->style.sun.elevationDeg == 11.0);

  // A crashed editor that had this process id left recovery-<pid>.json: a new claim does not
  // reuse (and so overwrite) it.
  RecoveryFileLock held = std::move(first);
  CHECK_FALSE(first.locked());
  held = RecoveryFileLock();  // its editor is gone; its file stays
  CHECK(fs::exists(folder.file("recovery-" + pid + ".json")));
  RecoveryFileLock next = claimRecoveryFile(folder.path().string(), &error);
  REQUIRE(next.locked());
  CHECK(fs::path(next.recoveryFile()).filename() == "recovery-" + pid + "-1.json");
  CHECK(readRecoveryFile(folder.file("recovery-" + pid + ".json")).session->style.sun.elevationDeg == 11.0);

  // No folder: no claim, and a line that names the lock file and why.
  RecoveryFileLock none = claimRecoveryFile(folder.file("missing"), &error);
  CHECK_FALSE(none.locked());
  CHECK(error.find("cannot open the recovery lock file " + folder.file("missing")) == 0);
  CHECK(error.find("No such file or directory") != std::string::npos);
}

TEST_CASE("recovery: a running editor's file is not offered, and once it crashes it is") {
  TempFolder folder;
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t editor = ::fork();
  REQUIRE(editor >= 0);
  if (editor == 0) {  // a stand-in editor: claims, writes, then runs until it is killed
    ::close(ready[0]);
    std::string error;
    RecoveryFileLock own = claimRecoveryFile(folder.path().string(), &error);
    StyleDocument doc;
    doc.apply(styleWithElevation(13.0));
    const bool ok = own.locked() && writeRecoveryFile(own.recoveryFile(), doc).empty();
    const char answer = ok ? 'y' : 'n';
    if (::write(ready[1], &answer, 1) != 1) ::_exit(1);
    while (true) ::pause();
  }
  ::close(ready[1]);
  char answer = 0;
  REQUIRE(::read(ready[0], &answer, 1) == 1);
  ::close(ready[0]);
  REQUIRE(answer == 'y');
  const std::string file = folder.file("recovery-" + std::to_string(editor) + ".json");
  REQUIRE(fs::exists(file));

  std::vector<std::string> warnings;
  CHECK(findOrphanedRecoveryFiles(folder.path().string(), &warnings).empty());
  // Nor may this process claim its name.
  std::string error;
  CHECK_FALSE(RecoveryFileLock::tryLock(file, &error).locked());
  CHECK(error == "");

  ::kill(editor, SIGKILL);  // a crash: no clean quit removes the file, the lock goes with it
  int status = 0;
  REQUIRE(::waitpid(editor, &status, 0) == editor);
  std::vector<RecoveryFileLock> orphans = findOrphanedRecoveryFiles(folder.path().string(), &warnings);
  CHECK(warnings.empty());
  REQUIRE(orphans.size() == 1);
  CHECK(orphans[0].recoveryFile() == file);
  CHECK(readRecoveryFile(file).session->style.sun.elevationDeg == 13.0);
  // While this editor offers it, a third one starting does not offer it too.
  CHECK(findOrphanedRecoveryFiles(folder.path().string(), &warnings).empty());
  // Recovered or discarded: both files go.
  CHECK(orphans[0].removeFiles() == "");
  CHECK_FALSE(fs::exists(file));
  CHECK_FALSE(fs::exists(recoveryLockFile(file)));
  CHECK(findOrphanedRecoveryFiles(folder.path().string(), &warnings).empty());
}

TEST_CASE("recovery: every crashed editor's file is offered, newest first, the legacy recovery.json too") {
  TempFolder folder;
  StyleDocument doc;
  doc.apply(styleWithElevation(5.0));
  // recovery.json, from a version that kept one file for every editor, is the oldest.
  const auto now = fs::file_time_type::clock::now();
  const std::pair<const char*, int> files[] = {
      {"recovery.json", 300}, {"recovery-4242.json", 10}, {"recovery-4243-1.json", 100}};
  for (const auto& [name, ageSeconds] : files) {
    REQUIRE(writeRecoveryFile(folder.file(name), doc) == "");
    fs::last_write_time(folder.file(name), now - std::chrono::seconds(ageSeconds));
  }
  // Not recovery files: the settings, a temporary file a crash left mid-write, a stray lock.
  std::ofstream(folder.file("editor-settings.json")) << "{}";
  std::ofstream(folder.file("recovery-4242.json.tmp-4242")) << "{";
  std::ofstream(folder.file("recovery-77.lock"));

  std::vector<std::string> warnings;
  std::vector<RecoveryFileLock> orphans = findOrphanedRecoveryFiles(folder.path().string(), &warnings);
  CHECK(warnings.empty());
  REQUIRE(orphans.size() == 3);
  CHECK(orphans[0].recoveryFile() == folder.file("recovery-4242.json"));
  CHECK(orphans[1].recoveryFile() == folder.file("recovery-4243-1.json"));
  CHECK(orphans[2].recoveryFile() == folder.file("recovery.json"));
  CHECK(fs::exists(folder.file("recovery.lock")));
  for (const RecoveryFileLock& orphan : orphans) CHECK(orphan.locked());
  CHECK(readRecoveryFile(orphans[2].recoveryFile()).session->style.sun.elevationDeg == 5.0);
}

// ---------------------------------------------------------------------------------------
TEST_CASE("settings: config folder, round trip, recent files") {
  CHECK(configDirectoryFor("/x/config", "/home/a") == "/x/config/aoas");
  CHECK(configDirectoryFor(nullptr, "/home/a") == "/home/a/.config/aoas");
  CHECK(configDirectoryFor("relative", "/home/a") == "/home/a/.config/aoas");
  CHECK(configDirectoryFor(nullptr, nullptr) == "");

  TempFolder folder;
  const std::string file = folder.file("aoas/settings.json");
  EditorSettings s = loadSettings(file);
  CHECK(s.recentFiles.empty());
  for (int i = 0; i < 12; ++i) rememberRecentFile(s, "/styles/" + std::to_string(i) + ".json");
  rememberRecentFile(s, "/styles/5.json");
  CHECK(s.recentFiles.size() == kMaxRecentFiles);
  CHECK(s.recentFiles.front() == "/styles/5.json");
  CHECK(std::count(s.recentFiles.begin(), s.recentFiles.end(), "/styles/5.json") == 1);
  rememberRecentFile(s, "relative.json");
  CHECK(fs::path(s.recentFiles.front()).is_absolute());
  s.windowWidth = 1000;
  s.windowHeight = 700;
  REQUIRE(saveSettings(s, file) == "");
  const EditorSettings back = loadSettings(file);
  CHECK(back.recentFiles == s.recentFiles);
  CHECK(back.windowWidth == 1000);
  CHECK(back.windowHeight == 700);

  std::ofstream(file) << "not json";
  std::string warning;
  CHECK(loadSettings(file, &warning).recentFiles.empty());
  CHECK(warning.find("settings.json") != std::string::npos);
}

TEST_CASE("settings: presets are the styles/ folder's files, each once, without the schema") {
  const std::vector<Preset> presets = findPresets({AOAS_SOURCE_DIR, AOAS_SOURCE_DIR, "/nonexistent"});
  REQUIRE(presets.size() >= 5);
  CHECK(std::is_sorted(presets.begin(), presets.end(), [](auto& a, auto& b) { return a.name < b.name; }));
  bool hasPooh = false;
  for (const Preset& p : presets) {
    CHECK(p.name.find("schema") == std::string::npos);
    CHECK(loadStyleFile(p.path).ok());
    hasPooh = hasPooh || p.name == "winnie-the-pooh";
  }
  CHECK(hasPooh);
}

// ---------------------------------------------------------------------------------------
namespace {

// The shortcuts among the presses (a tap's modifier keys are presses too, and none).
std::vector<Shortcut> shortcutsOf(const std::vector<KeyPress>& presses) {
  std::vector<Shortcut> shortcuts;
  for (const KeyPress& press : presses)
    if (const Shortcut shortcut = shortcutFor(press); shortcut != Shortcut::None) shortcuts.push_back(shortcut);
  return shortcuts;
}

void recordAll(KeyPressQueue& queue, const std::vector<KeyEvent>& events) {
  for (const KeyEvent& event : events) queue.record(event);
}

}  // namespace

TEST_CASE("keys: a tap made and let go between two frames is one press, delivered once") {
  const KeyChord ctrlS{'S', kModControl};
  KeyPressQueue queue;
  // Ctrl down, S down and up, Ctrl up, all before the frame looks: a frame that asked which
  // keys are down would find none.
  recordAll(queue, tapEvents(ctrlS));
  CHECK(shortcutsOf(queue.takeAll()) == std::vector<Shortcut>{Shortcut::Save});
  CHECK(queue.takeAll().empty());

  // Two taps in one frame are two presses, in order.
  recordAll(queue, tapEvents(ctrlS));
  recordAll(queue, tapEvents({'Z', kModControl}));
  CHECK(shortcutsOf(queue.takeAll()) == std::vector<Shortcut>{Shortcut::Save, Shortcut::Undo});
  recordAll(queue, tapEvents({'Z', kModControl}));
  recordAll(queue, tapEvents({'Z', kModControl}));
  CHECK(shortcutsOf(queue.takeAll()) == std::vector<Shortcut>{Shortcut::Undo, Shortcut::Undo});

  // A held key: the press and the system's repeats are recorded; only the press is a shortcut,
  // so holding Ctrl+Z undoes once (as before), and never once more for the key still down.
  queue.record({kKeyLeftControl, KeyAction::Press, 0});
  queue.record({'Z', KeyAction::Press, kModControl});
  for (int i = 0; i < 5; ++i) queue.record({'Z', KeyAction::Repeat, kModControl});
  const std::vector<KeyPress> held = queue.takeAll();
  REQUIRE(held.size() == 7);
  CHECK(held[2].repeat);
  CHECK(shortcutsOf(held) == std::vector<Shortcut>{Shortcut::Undo});
  queue.record({'Z', KeyAction::Repeat, kModControl});  // still held in the next frame
  CHECK(queue.takeAll().size() == 1);
  queue.record({'Z', KeyAction::Repeat, kModControl});
  CHECK(shortcutsOf(queue.takeAll()).empty());
}

TEST_CASE("keys: the modifiers are those held when the key went down") {
  KeyPressQueue queue;
  // Ctrl let go before Z: still Ctrl+Z.
  queue.record({kKeyLeftControl, KeyAction::Press, 0});
  queue.record({'Z', KeyAction::Press, kModControl});
  queue.record({kKeyLeftControl, KeyAction::Release, kModControl});
  queue.record({'Z', KeyAction::Release, 0});
  // S first, Ctrl after: a plain S.
  queue.record({'S', KeyAction::Press, 0});
  queue.record({kKeyLeftControl, KeyAction::Press, 0});
  queue.record({'S', KeyAction::Release, kModControl});
  queue.record({kKeyLeftControl, KeyAction::Release, kModControl});
  recordAll(queue, tapEvents({'Z', kModControl | kModShift}));
  recordAll(queue, tapEvents({'S', kModControl | kModShift}));
  recordAll(queue, tapEvents({'S', kModControl | kModAlt}));
  std::vector<Shortcut> shortcuts;
  for (const KeyPress& press : queue.takeAll())
    if (press.key >= 'A' && press.key <= 'Z') shortcuts.push_back(shortcutFor(press));
  CHECK(shortcuts == std::vector<Shortcut>{Shortcut::Undo, Shortcut::None, Shortcut::Redo, Shortcut::SaveAs,
                                           Shortcut::None});

  const std::pair<KeyChord, Shortcut> table[] = {
      {{'N', kModControl}, Shortcut::New},    {{'O', kModControl}, Shortcut::Open},
      {{'S', kModControl}, Shortcut::Save},   {{'S', kModControl | kModShift}, Shortcut::SaveAs},
      {{'E', kModControl}, Shortcut::Export}, {{'Q', kModControl}, Shortcut::Quit},
      {{'Z', kModControl}, Shortcut::Undo},   {{'Z', kModControl | kModShift}, Shortcut::Redo},
      {{'Y', kModControl}, Shortcut::Redo},   {{'S', 0}, Shortcut::None},
      {{'Q', kModControl | kModShift}, Shortcut::None}};
  for (const auto& [chord, shortcut] : table) CHECK(shortcutFor({chord.key, chord.modifiers, false}) == shortcut);
  // Text fields keep their own undo; saving works while typing.
  CHECK(textFieldsKeep(Shortcut::Undo));
  CHECK(textFieldsKeep(Shortcut::Redo));
  CHECK_FALSE(textFieldsKeep(Shortcut::Save));
}

TEST_CASE("keys: chords as scripts write them, and the events of a tap") {
  CHECK(parseKeyChord("ctrl+s") == KeyChord{'S', kModControl});
  CHECK(parseKeyChord("Ctrl+Shift+z") == KeyChord{'Z', kModControl | kModShift});
  CHECK(parseKeyChord("alt+1") == KeyChord{'1', kModAlt});
  CHECK(parseKeyChord("q") == KeyChord{'Q', 0});
  for (const char* bad : {"", "ctrl+", "ctrl+ss", "hyper+s", "ctrl+-", "+s"}) CHECK_FALSE(parseKeyChord(bad));

  const std::vector<KeyEvent> events = tapEvents({'Z', kModControl | kModShift});
  REQUIRE(events.size() == 6);
  CHECK((events[0].key == kKeyLeftControl && events[0].action == KeyAction::Press && events[0].modifiers == 0));
  CHECK((events[1].key == kKeyLeftShift && events[1].action == KeyAction::Press && events[1].modifiers == kModControl));
  CHECK((events[2].key == 'Z' && events[2].action == KeyAction::Press &&
         events[2].modifiers == (kModControl | kModShift)));
  CHECK((events[3].key == 'Z' && events[3].action == KeyAction::Release));
  CHECK((events[5].key == kKeyLeftShift && events[5].action == KeyAction::Release && events[5].modifiers == kModShift));
}

// ---------------------------------------------------------------------------------------
TEST_CASE("script: parsing, with a line number on every error") {
  const ScriptParseResult ok = parseScript(
      "# a session\nframes 3\nset /sun/elevationDeg 12\n\nundo\nredo\nview dome\ncamera 10 5 60\n"
      "save /tmp/x.json\nscreenshot /tmp/a b.png\nquit\n",
      "s.txt");
  REQUIRE(ok.ok());
  REQUIRE(ok.commands.size() == 9);
  CHECK(ok.commands[0].frames == 3);
  CHECK(ok.commands[1].pointer == "/sun/elevationDeg");
  CHECK(ok.commands[1].value == "12");
  CHECK(ok.commands[1].where == "s.txt:3");
  CHECK((ok.commands[4].view == PreviewView::Dome));
  CHECK(ok.commands[5].camera.fovYDeg == 60.0);
  CHECK(ok.commands[7].value == "/tmp/a b.png");

  const ScriptParseResult bad = parseScript("jump\nframes -1\nset sun 3\nview sideways\nundo now\ncamera 1 2\n", "b");
  REQUIRE(bad.errors.size() == 6);
  CHECK(bad.errors[0].find("b:1: unknown command \"jump\"") == 0);
  CHECK(bad.errors[1].find("b:2: frames:") == 0);
  CHECK(bad.errors[2].find("b:3: set:") == 0);
  CHECK(bad.errors[3].find("b:4: view:") == 0);
  CHECK(bad.errors[4].find("b:5: undo: takes no arguments") == 0);
  CHECK(bad.errors[5].find("b:6: camera:") == 0);
}

TEST_CASE("script: set goes through the style loader") {
  const Style s = defaultStyle();
  SetResult r = applySetCommand(s, "/sun/elevationDeg", "12");
  REQUIRE(r.style);
  CHECK(r.style->sun.elevationDeg == 12.0);
  r = applySetCommand(s, "/ground/mode", "color");  // a bare word is a string
  REQUIRE(r.style);
  CHECK((r.style->ground.mode == GroundMode::Color));
  r = applySetCommand(s, "/scattering/rayleighPerKm", "[0.01, 0.02, 0.03]");
  REQUIRE(r.style);
  CHECK(r.style->scattering.rayleighPerKm[1] == 0.02);
  r = applySetCommand(s, "/render/viewSamples", "24");  // an optional key, absent until set
  REQUIRE(r.style);
  CHECK(r.style->render.viewSamples == 24);

  r = applySetCommand(s, "/sun/elevationDeg", "120");
  CHECK_FALSE(r.style);
  CHECK(r.error.find("/sun/elevationDeg: expected a number in [-90, 90], got 120") != std::string::npos);
  CHECK(applySetCommand(s, "/sun/elevation", "12").error.find("unknown key") != std::string::npos);
  CHECK(applySetCommand(s, "/nothing/here", "1").error.find("has no /nothing") != std::string::npos);
  CHECK_FALSE(applySetCommand(s, "", "1").style);
}

TEST_CASE("script: set refuses every pointer that names no field, with the pointer, before writing") {
  Style s = defaultStyle();
  s.clouds.shapes.push_back(CloudShape{});
  s.clouds.shapes.back().points = {{10.0, 20.0}};
  const std::string before = serializeStyle(s);
  const std::vector<std::pair<std::string, std::string>> hostile = {
      {"/__proto__/x", "set: /__proto__/x: the style has no /__proto__"},
      {"/constructor/prototype/x", "set: /constructor/prototype/x: the style has no /constructor"},
      {"/sun/__proto__/x", "set: /sun/__proto__/x: the style has no /sun/__proto__"},
      {"/clouds/shapes/999/x", "set: /clouds/shapes/999/x: index 999 is out of range (/clouds/shapes has 1 element)"},
      {"/clouds/shapes/1", "set: /clouds/shapes/1: index 1 is out of range"},
      // An index the array would have to grow to (nlohmann's operator[] would allocate it).
      {"/clouds/shapes/999999999", "set: /clouds/shapes/999999999: index 999999999 is out of range"},
      {"/clouds/shapes/4000000000", "set: /clouds/shapes/4000000000: \"4000000000\" is not an index of /clouds/shapes"},
      {"/clouds/shapes/-", "set: /clouds/shapes/-: \"-\" is not an index of /clouds/shapes"},
      {"/clouds/shapes/01", "set: /clouds/shapes/01: \"01\" is not an index"},
      {"/", "set /: /: unknown key"},
      {"", "set: \"\": the empty pointer names the whole style"},
      {"/sun/elevationDeg/extra", "set: /sun/elevationDeg/extra: /sun/elevationDeg is number, which has no field \"extra\""},
      {"/sun~1elevationDeg", "/sun~1elevationDeg: unknown key"},
      {"/sun/~2", "set: /sun/~2: not a JSON pointer"},
      {"sun/elevationDeg", "set: sun/elevationDeg: not a JSON pointer"},
      {"/scattering/rayleighPerKm/3", "set: /scattering/rayleighPerKm/3: index 3 is out of range (/scattering/rayleighPerKm has 3 elements)"},
  };
  for (const auto& entry : hostile) {
    const std::string& pointer = entry.first;  // (clang 14 cannot capture a structured binding)
    const std::string& message = entry.second;
    CAPTURE(pointer);
    const SetResult r = applySetCommand(s, pointer, "{\"polluted\": 1}");
    CHECK_FALSE(r.style);
    CHECK(r.error.find(message) != std::string::npos);
    CHECK(r.error.find('\n') == std::string::npos);
  }
  CHECK(serializeStyle(s) == before);
  // RFC 6901 escapes are decoded, left to right.
  CHECK(splitJsonPointer("/a~1b/m~0n/~01/~10") == std::vector<std::string>{"a/b", "m~n", "~1", "/0"});
  CHECK(splitJsonPointer("/") == std::vector<std::string>{""});
  CHECK_FALSE(splitJsonPointer(""));
  CHECK_FALSE(splitJsonPointer("/~"));
  CHECK(jsonPointerIndex("0") == 0u);
  CHECK(jsonPointerIndex("12") == 12u);
  for (const char* bad : {"", "-", "01", "1e1", "+1", " 1", "1234567890"}) CHECK_FALSE(jsonPointerIndex(bad));
  // Existing elements and fields through the same resolution.
  SetResult r = applySetCommand(s, "/clouds/shapes/0/points/0/azimuthDeg", "33");
  REQUIRE(r.style);
  CHECK(r.style->clouds.shapes[0].points[0].azimuthDeg == 33.0);
  r = applySetCommand(s, "/scattering/rayleighPerKm/2", "0.04");
  REQUIRE(r.style);
  CHECK(r.style->scattering.rayleighPerKm[2] == 0.04);
}

namespace {

// Records what a script asked of the editor.
class FakeHost final : public ScriptHost {
 public:
  StyleDocument& document() override { return doc; }
  std::string newDocument() override {
    doc = StyleDocument();
    return "";
  }
  std::string openFile(const std::string& path) override { return "cannot open " + path; }
  std::string saveFile(const std::string& path) override { return doc.saveAs(path.empty() ? doc.path() : path); }
  std::string requestScreenshot(const std::string& path) override {
    screenshots.push_back(path);
    return "";
  }
  bool busy() const override { return busyFrames > 0; }
  void showView(PreviewView v) override { view = v; }
  void setCamera(const Camera& c) override { camera = c; }
  void tapKeys(const std::vector<KeyChord>& chords) override {
    taps.insert(taps.end(), chords.begin(), chords.end());
  }
  std::string answerRecovery(bool recover) override {
    if (!recoveryOffered) return "recovery: no recovery file is offered";
    recoveryAnswers.push_back(recover);
    return "";
  }
  void quit() override { quitRequested = true; }

  StyleDocument doc;
  std::vector<std::string> screenshots;
  PreviewView view = PreviewView::Camera;
  Camera camera;
  std::vector<KeyChord> taps;
  bool recoveryOffered = false;
  std::vector<bool> recoveryAnswers;
  bool quitRequested = false;
  int busyFrames = 0;
};

}  // namespace

TEST_CASE("script: the runner runs one command per frame and stops at the first failure") {
  TempFolder folder;
  const std::string saved = folder.file("out.json");
  ScriptParseResult parsed = parseScript(
      "frames 2\nset /sun/elevationDeg 12\nset /sun/elevationDeg 20\nundo\n"
      "redo\nview cross\ncamera 45 10 50\nscreenshot shot.png\nsave " +
          saved + "\nquit\n",
      "t");
  REQUIRE(parsed.ok());
  ScriptRunner runner(parsed.commands);
  FakeHost host;
  int frames = 0;
  while (!runner.finished()) {
    REQUIRE(runner.step(host) == "");
    ++frames;
  }
  CHECK(frames == 11);  // frames 2 takes two, the other nine one each
  CHECK(host.quitRequested);
  CHECK((host.view == PreviewView::CubeCross));
  CHECK(host.camera.yawDeg == 45.0);
  CHECK(host.screenshots == std::vector<std::string>{"shot.png"});
  CHECK(loadStyleFile(saved).style->sun.elevationDeg == 20.0);
  CHECK_FALSE(host.doc.dirty());

  // A busy host holds the script back.
  ScriptRunner held(parseScript("set /sun/elevationDeg 5\n", "w").commands);
  FakeHost waiting;
  waiting.busyFrames = 1;
  CHECK(held.step(waiting) == "");
  CHECK(waiting.doc.style().sun.elevationDeg == 30.0);
  waiting.busyFrames = 0;
  CHECK(held.step(waiting) == "");
  CHECK(waiting.doc.style().sun.elevationDeg == 5.0);

  ScriptRunner failing(parseScript("undo\nquit\n", "f").commands);
  FakeHost other;
  CHECK(failing.step(other) == "f:1: undo: nothing to undo");
  ScriptRunner badSet(parseScript("set /sun/elevationDeg high\n", "g").commands);
  CHECK(badSet.step(other).find("g:1: set /sun/elevationDeg: /sun/elevationDeg: expected a number") == 0);
  ScriptRunner badOpen(parseScript("open nope.json\n", "h").commands);
  CHECK(badOpen.step(other) == "h:1: cannot open nope.json");
}

TEST_CASE("script: key taps chords through the host, recovery answers its offer") {
  const ScriptParseResult parsed =
      parseScript("key ctrl+z ctrl+z\nkey ctrl+shift+s\nrecovery recover\nrecovery discard\n", "k");
  REQUIRE(parsed.ok());
  REQUIRE(parsed.commands.size() == 4);
  CHECK(parsed.commands[0].chords == std::vector<KeyChord>{{'Z', kModControl}, {'Z', kModControl}});
  CHECK(parsed.commands[2].recover);
  CHECK_FALSE(parsed.commands[3].recover);
  ScriptRunner runner(parsed.commands);
  FakeHost host;
  host.recoveryOffered = true;
  while (!runner.finished()) REQUIRE(runner.step(host) == "");
  CHECK(host.taps == std::vector<KeyChord>{{'Z', kModControl}, {'Z', kModControl}, {'S', kModControl | kModShift}});
  CHECK(host.recoveryAnswers == std::vector<bool>{true, false});

  FakeHost nothingOffered;
  ScriptRunner answer(parseScript("recovery discard\n", "r").commands);
  CHECK(answer.step(nothingOffered) == "r:1: recovery: no recovery file is offered");

  const ScriptParseResult bad = parseScript("key\nkey ctrl+s hyper+s\nrecovery\nrecovery maybe\n", "b");
  REQUIRE(bad.errors.size() == 4);
  CHECK(bad.errors[0] == "b:1: key: expected chords such as ctrl+s or ctrl+shift+z");
  CHECK(bad.errors[1] == "b:2: key: expected chords such as ctrl+s or ctrl+shift+z, got \"hyper+s\"");
  CHECK(bad.errors[2] == "b:3: recovery: expected recover or discard, got \"\"");
  CHECK(bad.errors[3] == "b:4: recovery: expected recover or discard, got \"maybe\"");
}

// ---------------------------------------------------------------------------------------
TEST_CASE("preview schedule: full when affordable, drafts while interacting, refined in bands after") {
  PreviewSchedule schedule(25.0);
  PreviewKey key{1, PreviewView::Camera, {}, 800, 600};
  // The first image is rendered in full: it measures the cost.
  PreviewWork w = schedule.work(key, false);
  CHECK(w.renderScale == 1.0);
  CHECK_FALSE(w.refine);
  schedule.rendered(key, 1.0);
  schedule.measured(100.0, 800.0 * 600.0);  // a full pass costs 100 ms: over the 25 ms budget
  w = schedule.work(key, false);
  CHECK_FALSE(w.renderScale);
  CHECK_FALSE(w.refine);
  CHECK_FALSE(schedule.work(key, true).renderScale);  // nothing changed while holding a widget

  key.styleRevision = 2;  // a drag: a draft at the budget, sqrt(25/100) of the size
  w = schedule.work(key, true);
  REQUIRE(w.renderScale);
  CHECK(*w.renderScale == doctest::Approx(0.5));
  CHECK_FALSE(w.refine);
  schedule.rendered(key, *w.renderScale);
  CHECK_FALSE(schedule.work(key, true).renderScale);  // still holding, nothing new
  w = schedule.work(key, false);                      // released: refine in bands of a budget's worth of rows
  CHECK_FALSE(w.renderScale);
  CHECK(w.refine);
  CHECK(schedule.refinementRows(key) == 150);  // 25 ms of a 100 ms, 600-row image
  schedule.refined(key);
  CHECK(schedule.shownScale() == 1.0);
  w = schedule.work(key, false);
  CHECK_FALSE(w.renderScale);
  CHECK_FALSE(w.refine);

  key.styleRevision = 3;  // a discrete edit (undo, a checkbox): a draft now, then refinement
  w = schedule.work(key, false);
  CHECK(w.renderScale == doctest::Approx(0.5));
  CHECK(w.refine);

  key.camera.yawDeg = 10.0;  // the camera is part of the key
  schedule.rendered(key, 1.0);
  PreviewKey moved = key;
  moved.camera.yawDeg = 11.0;
  CHECK_FALSE(moved == key);
  PreviewKey dome = key;
  dome.view = PreviewView::Dome;
  PreviewKey dome2 = dome;
  dome2.camera.yawDeg = 20.0;  // but not for the dome
  CHECK(dome == dome2);

  PreviewSchedule cheap(25.0);
  cheap.measured(5.0, 800.0 * 600.0);
  CHECK(cheap.draftScale(key) == 1.0);  // fast enough: no draft needed
  CHECK(cheap.work(key, false).renderScale == 1.0);
  CHECK_FALSE(cheap.work(key, false).refine);
  PreviewSchedule slow(25.0);
  slow.measured(1e5, 800.0 * 600.0);
  CHECK(slow.draftScale(key) == PreviewSchedule::kMinDraftScale);
  CHECK(slow.refinementRows(key) == 8);  // never fewer rows than that per band
  // The cross shades half its cells.
  PreviewKey cross = key;
  cross.view = PreviewView::CubeCross;
  CHECK(*schedule.estimatedFullMs(cross) == doctest::Approx(0.5 * *schedule.estimatedFullMs(key)));
  CHECK_FALSE(PreviewSchedule().work({1, PreviewView::Camera, {}, 0, 600}, false).renderScale);
}

TEST_CASE("preview schedule: drafts that march the clouds cheaper are costed apart from the full image") {
  PreviewSchedule schedule(25.0);
  const PreviewKey key{1, PreviewView::Camera, {}, 800, 600};
  // Only a cheaper draft measured so far: the full image is estimated at 2.5x its cost per
  // pixel, and refined in bands of that (never a frame over the budget on a guess).
  schedule.measured(1.0, 100.0 * 75.0, PassCost::CheaperDraft);  // 1 ms for a 100 x 75 draft
  const double draftPerPixel = 1.0 / (100.0 * 75.0);
  REQUIRE(schedule.estimatedFullMs(key));
  CHECK(*schedule.estimatedFullMs(key) ==
        doctest::Approx(PreviewSchedule::kFullOverCheaperDraft * draftPerPixel * 800.0 * 600.0));
  // The draft is sized from the drafts' own cost: sqrt(25 / 64) of the size.
  CHECK(schedule.draftScale(key) == doctest::Approx(std::sqrt(25.0 / (draftPerPixel * 800.0 * 600.0))));
  PreviewWork w = schedule.work(key, true);
  REQUIRE(w.renderScale);
  CHECK(w.draft);
  // A full pass measured: its own cost from then on; the drafts keep theirs.
  schedule.measured(300.0, 800.0 * 600.0);
  CHECK(*schedule.estimatedFullMs(key) == doctest::Approx(300.0));
  CHECK(schedule.refinementRows(key) == 50);  // 25 ms of a 300 ms, 600-row image
  CHECK(schedule.draftScale(key) == doctest::Approx(std::sqrt(25.0 / 64.0)));
  w = schedule.work(key, false);
  CHECK(w.refine);
  CHECK(w.draft);  // the stale image is replaced by a draft at once, then refined
  // Where the full image fits the budget there is no draft, cheaper or not.
  PreviewSchedule cheap(25.0);
  cheap.measured(5.0, 800.0 * 600.0);
  cheap.measured(1.0, 800.0 * 600.0, PassCost::CheaperDraft);
  CHECK(cheap.draftScale(key) == 1.0);
  CHECK_FALSE(cheap.work(key, true).draft);
  CHECK_FALSE(cheap.work(key, false).draft);
}

TEST_CASE("preview schedule: an unmeasured first image is rendered once more to measure it") {
  PreviewSchedule schedule(25.0);
  const PreviewKey key{1, PreviewView::Camera, {}, 800, 600};
  REQUIRE(schedule.work(key, false).renderScale == 1.0);
  schedule.rendered(key, 1.0);
  CHECK_FALSE(schedule.work(key, false).renderScale);  // shown in full: nothing to do
  schedule.unmeasured();                               // but its pass compiled a shader
  CHECK(schedule.work(key, false).renderScale == 1.0);
  CHECK_FALSE(schedule.work(key, true).renderScale);   // a held widget still waits
  schedule.rendered(key, 1.0);
  CHECK_FALSE(schedule.work(key, false).renderScale);  // once: the timing comes when it comes
  schedule.measured(10.0, 800.0 * 600.0);
  schedule.unmeasured();  // a cost is known (a later shader, a new style's): no extra image
  CHECK_FALSE(schedule.work(key, false).renderScale);
  CHECK(*schedule.estimatedFullMs(key) == doctest::Approx(10.0));
}

// The cloud panorama: its bands sized by the budget from the last band's cost (the nadir's rows
// cost next to nothing, so a band grows at most twofold), and views from a complete panorama
// costed apart from the march, with no cheaper draft to fall back to.
TEST_CASE("preview schedule: the cloud panorama's bands fit the budget, and views read from it are costed apart") {
  PreviewSchedule schedule(25.0);
  const int width = 2048;
  CHECK(schedule.panoramaRows(width) == PreviewSchedule::kFirstPanoramaRows);  // unmeasured
  schedule.panoramaFilled(4);
  schedule.measured(0.2, 4.0 * width, PassCost::PanoramaFill);  // the nadir: cheap
  CHECK(schedule.panoramaRows(width) == 8);                      // the budget allows 500: twice the last
  schedule.panoramaFilled(8);
  schedule.measured(50.0, 8.0 * width, PassCost::PanoramaFill);  // the layer: 6.25 ms a row
  CHECK(schedule.panoramaRows(width) == 4);
  schedule.panoramaFilled(4);
  schedule.measured(1000.0, 4.0 * width, PassCost::PanoramaFill);  // slower than the budget: one row
  CHECK(schedule.panoramaRows(width) == 1);
  // The view: the march measured at 100 ms, a cheaper draft at 40.
  const PreviewKey key{1, PreviewView::Camera, {}, 800, 600};
  schedule.measured(100.0, 800.0 * 600.0);
  schedule.measured(40.0, 800.0 * 600.0, PassCost::CheaperDraft);
  CHECK(schedule.work(key, true).draft);
  // From a complete panorama: unknown until measured (rendered once in full), then its own cost.
  schedule.setFromPanorama(true);
  CHECK_FALSE(schedule.estimatedFullMs(key));
  CHECK(schedule.work(key, false).renderScale == 1.0);
  schedule.measured(10.0, 800.0 * 600.0, PassCost::FromPanorama);
  CHECK(*schedule.estimatedFullMs(key) == doctest::Approx(10.0));
  CHECK(schedule.work(key, true).renderScale == 1.0);  // a camera drag in full, every frame
  CHECK_FALSE(schedule.work(key, true).draft);
  schedule.measured(100.0, 800.0 * 600.0, PassCost::FromPanorama);
  CHECK_FALSE(schedule.work(key, true).draft);  // over the budget, but nothing marches cheaper
  CHECK(schedule.draftScale(key) == doctest::Approx(std::sqrt(25.0 / 37.0)));  // 0.7 x 10 + 0.3 x 100
  // An edit empties the panorama: the march's costs again, as measured before.
  schedule.setFromPanorama(false);
  CHECK(*schedule.estimatedFullMs(key) == doctest::Approx(100.0));
  CHECK(schedule.work(PreviewKey{2, PreviewView::Camera, {}, 800, 600}, true).draft);
}

// ---------------------------------------------------------------------------------------
TEST_CASE("accuracy: every tier against the reference, and auto's choice, on a background thread") {
  const AccuracyReport direct = measureAccuracy(defaultStyle(), 7, 48);
  REQUIRE(direct.tiers.size() == 3);
  CHECK((direct.tiers[0].tier == ModelTier::ONeil));
  CHECK((direct.tiers[1].tier == ModelTier::Lut));
  CHECK((direct.tiers[2].tier == ModelTier::Integrated));
  // The default style is auto with a 1 % budget: lut, whose measured error is within it.
  CHECK((direct.autoChoice.tier == ModelTier::Lut));
  CHECK(direct.tiers[1].error.rms < 0.01);
  CHECK(direct.autoChoice.reason.rfind("lut", 0) == 0);
  // and no cloud layer to measure the cloud tiers on.
  CHECK(direct.cloudAutoChoice.probeDirections == 0);
  for (const TierAccuracy& t : direct.tiers) {
    CHECK(t.error.count > 40);  // 48 sky directions, a few near the sun skipped at most
    CHECK(std::isfinite(t.error.rms));
    CHECK(t.error.max >= t.error.rms);
    CHECK(t.cpuMicrosecondsPerDirection > 0.0);
  }
  // The integrated tier is the accurate one (within 1 % of the double-precision reference on the default sky).
  CHECK(direct.tiers[2].error.max < 0.01);
  CHECK(direct.referenceMillisecondsPerDirection > 0.0);

  AccuracyMonitor monitor(16);
  CHECK_FALSE(monitor.latest());
  monitor.request(defaultStyle(), 1);
  monitor.request(styleWithElevation(5.0), 2);  // replaces the first unless it already started
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((!monitor.latest() || monitor.latest()->styleRevision != 2) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(monitor.latest());
  CHECK(monitor.latest()->styleRevision == 2);
  CHECK(monitor.latest()->directions == 16);
}

TEST_CASE("export job: runs beside the caller, reports progress, can be cancelled") {
  TempFolder folder;
  ExportOptions options;
  options.outputDir = folder.path().string();
  options.size = 8;
  options.backend = Backend::Cpu;
  options.baseName = "job";
  ExportJob job;
  REQUIRE(job.start(defaultStyle(), options));
  job.wait();
  const std::optional<ExportResult> finished = job.result();
  REQUIRE(finished);
  CHECK(finished->ok());
  CHECK(finished->files.size() == 7);  // six faces and the sidecar
  CHECK(job.progress().fraction == doctest::Approx(1.0));
  CHECK_FALSE(job.running());
  for (const std::string& f : finished->files) CHECK(fs::exists(f));

  // Cancelled before its first stage: an error, and nothing left behind.
  ExportOptions big = options;
  big.size = 512;
  big.baseName = "cancelled";
  REQUIRE(job.start(defaultStyle(), big));
  job.cancel();
  job.wait();
  const std::optional<ExportResult> cancelled = job.result();
  REQUIRE(cancelled);
  CHECK(cancelled->error->reason.find("cancelled") != std::string::npos);
  for (const auto& entry : fs::directory_iterator(folder.path()))
    CHECK(entry.path().filename().string().find("cancelled") == std::string::npos);
}

TEST_CASE("the editor says an export's errors in its own words, not the command line's") {
  ExportError exists{ExportOption::Overwrite, "/tmp/sky_px.exr", "exists"};
  CHECK(describeExportError(exists, kEditorExportWords) == "/tmp/sky_px.exr: exists (tick \"overwrite files\" to replace it)");
  CHECK(describeExportError(exists, kCommandLineWords) == "/tmp/sky_px.exr: exists (use --force to overwrite)");
  const ExportError tooBig{ExportOption::Size, "20000", "a cross image would need 4 GiB"};
  CHECK(describeExportError(tooBig, kEditorExportWords) == "size 20000: a cross image would need 4 GiB");
  CHECK(describeExportError(tooBig, kCommandLineWords) == "--size 20000: a cross image would need 4 GiB");
  CHECK(describeExportError({ExportOption::None, "", "cancelled"}, kEditorExportWords) == "cancelled");
}
