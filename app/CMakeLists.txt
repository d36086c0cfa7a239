# The editor's window-less logic (document, undo, picking, scripts, recovery, background
# jobs): unit-tested by aoas_editor_tests without a display.
add_library(aoas_editor_model STATIC
  editor/picking.cpp
  editor/shape_editing.cpp
  editor/document.cpp
  editor/recovery.cpp
  editor/settings.cpp
  editor/script.cpp
  editor/preview_schedule.cpp
  editor/accuracy_monitor.cpp
  editor/export_job.cpp
  editor/key_presses.cpp
)
add_library(sky::editor_model ALIAS aoas_editor_model)
target_include_directories(aoas_editor_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aoas_editor_model PUBLIC sky::core sky::export Threads::Threads PRIVATE sky::warnings)

# `aoas edit`: the GLFW window, Dear ImGui and the GPU preview over the model above.
add_library(aoas_editor STATIC
  editor/widgets.cpp
  editor/panels.cpp
  editor/gpu_timer.cpp
  editor/sky_preview.cpp
  editor/preview_window.cpp
  editor/dialogs.cpp
  editor/screenshot.cpp
  editor/editor_app.cpp
)
add_library(sky::editor ALIAS aoas_editor)
target_include_directories(aoas_editor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aoas_editor
  PUBLIC sky::editor_model
  PRIVATE glfw PkgConfig::IMGUI PkgConfig::EPOXY PkgConfig::OpenImageIO sky::warnings)
# Presets are found in the source tree's styles/ (and the current folder's).
target_compile_definitions(aoas_editor PRIVATE AOAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(aoas
  main.cpp
)
target_link_libraries(aoas PRIVATE sky::core sky::export sky::bench sky::editor CLI11::CLI11 sky::warnings)
