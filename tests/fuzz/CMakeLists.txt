# libFuzzer targets (AOAS_FUZZ=ON, clang): the style loader, and the editor's recovery and
# settings readers. Each ctest entry replays every regression input kept in
# regressions/NAME/ and then fuzzes for a fixed time from the seeds (labels: fuzz).
set(AOAS_FUZZ_SECONDS_STYLE 40 CACHE STRING "Seconds the style fuzzer runs under ctest")
set(AOAS_FUZZ_SECONDS_EDITOR 15 CACHE STRING "Seconds the editor-files fuzzer runs under ctest")

add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/style.dict
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/make_dict.py ${PROJECT_SOURCE_DIR}/styles/aoas-style.schema.json
          ${CMAKE_CURRENT_BINARY_DIR}/style.dict
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/make_dict.py ${PROJECT_SOURCE_DIR}/styles/aoas-style.schema.json)
add_custom_target(aoas_fuzz_dict ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/style.dict)

add_executable(aoas_fuzz_style fuzz_style.cpp)
target_link_libraries(aoas_fuzz_style PRIVATE sky::core sky::warnings)
target_link_options(aoas_fuzz_style PRIVATE -fsanitize=fuzzer)
add_executable(aoas_fuzz_editor_files fuzz_editor_files.cpp)
target_link_libraries(aoas_fuzz_editor_files PRIVATE sky::editor_model sky::warnings)
target_link_options(aoas_fuzz_editor_files PRIVATE -fsanitize=fuzzer)

add_test(NAME fuzz_style
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:aoas_fuzz_style> style
                 ${AOAS_FUZZ_SECONDS_STYLE} ${CMAKE_CURRENT_BINARY_DIR}/work-style
                 -dict=${CMAKE_CURRENT_BINARY_DIR}/style.dict
                 ${PROJECT_SOURCE_DIR}/styles ${PROJECT_SOURCE_DIR}/tests/bad_styles ${PROJECT_SOURCE_DIR}/tests/old_styles)
add_test(NAME fuzz_editor_files
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:aoas_fuzz_editor_files> editor_files
                 ${AOAS_FUZZ_SECONDS_EDITOR} ${CMAKE_CURRENT_BINARY_DIR}/work-editor
                 -dict=${CMAKE_CURRENT_BINARY_DIR}/style.dict ${CMAKE_CURRENT_SOURCE_DIR}/seeds/editor_files)
set_tests_properties(fuzz_style fuzz_editor_files PROPERTIES LABELS fuzz TIMEOUT 600)
