include(${doctest_DIR}/doctest.cmake)

# sky_core's suites: no GL, no images.
add_executable(aoas_core_tests
  test_main.cpp
  test_model_numerics.cpp
  test_phase.cpp
  test_tiers.cpp
  test_extremes.cpp
  test_dome.cpp
  test_tonemap.cpp
  test_pattern.cpp
  test_cloud_layer.cpp
  test_cloud_shadows.cpp
  test_cloud_reference.cpp
  test_cloud_tiers.cpp
  test_cloud_noise.cpp
  test_style_json.cpp
  test_lut.cpp
  test_multiple_scattering.cpp
  test_property.cpp
  test_staged_write.cpp
)
target_link_libraries(aoas_core_tests PRIVATE sky::core doctest::doctest sky::warnings)
target_compile_definitions(aoas_core_tests PRIVATE AOAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
doctest_discover_tests(aoas_core_tests PROPERTIES LABELS unit)

# End-to-end tests of the aoas command line.
# AOAS_SANITIZED=1 (the sanitized build) leaves out the bench smoke runs: the same model code is
# under the sanitizers in the unit suites, and the bench's quick run takes minutes there.
add_test(NAME cli COMMAND ${CMAKE_COMMAND} -E env AOAS=$<TARGET_FILE:aoas> SRC=${PROJECT_SOURCE_DIR}
         AOAS_SANITIZED=$<BOOL:${AOAS_SANITIZE}> bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh)

# The shared model is valid GLSL 4.50 (glslang-tools).
add_test(NAME glsl_compiles COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/glsl_compile_test.sh ${PROJECT_SOURCE_DIR}/shaders)

# The style schema: every preset validates with ajv (Node; ajv is installed into the build tree
# on first use); exits 77, reported as skipped, when node or npm is missing.
add_test(NAME style_schema
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/schema_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/node)
set_tests_properties(style_schema PROPERTIES SKIP_RETURN_CODE 77)

# The pattern layer (ambiguity + clouds) is valid GLSL 4.50 after the model, in every variant.
add_test(NAME glsl_pattern_compiles
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/glsl_pattern_compile_test.sh ${PROJECT_SOURCE_DIR}/shaders)

# The GPU renderer (headless EGL) against the CPU, each engine target's orientation, seams,
# every file format read back, the sidecar and half overflow. Needs EGL: fails, with
# a message, where no context can be made.
add_executable(aoas_export_tests test_main.cpp test_gpu_renderer.cpp test_preview.cpp test_layouts.cpp
               test_export_files.cpp test_engines.cpp)
target_link_libraries(aoas_export_tests PRIVATE sky::export sky::core doctest::doctest PkgConfig::OpenImageIO
                      sky::warnings)
target_compile_definitions(aoas_export_tests PRIVATE AOAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
doctest_discover_tests(aoas_export_tests PROPERTIES LABELS unit)

# The editor's window-less logic (document, undo, picking, scripts, recovery, jobs).
add_executable(aoas_editor_tests
  test_main.cpp
  test_editor.cpp
)
target_link_libraries(aoas_editor_tests PRIVATE sky::editor_model doctest::doctest sky::warnings)
target_compile_definitions(aoas_editor_tests PRIVATE AOAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
doctest_discover_tests(aoas_editor_tests PROPERTIES LABELS unit)

# `aoas edit` end to end under a virtual X display (the script runs xvfb-run -a itself, so that
# it can also run the editor without any display): a scripted session (screenshots, edit, undo,
# redo, save, quit), a failing script, and the no-display fallback export. Skipped (77) without
# xvfb-run.
add_test(NAME editor_e2e
         COMMAND ${CMAKE_COMMAND} -E env AOAS=$<TARGET_FILE:aoas> SRC=${PROJECT_SOURCE_DIR}
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/editor_e2e_test.sh)
set_tests_properties(editor_e2e PROPERTIES SKIP_RETURN_CODE 77)

# `aoas export` end to end: names, summary, every error message and what a failure leaves
# behind; `aoas render` / `aoas sample` on the GPU against the CPU.
add_test(NAME export_cli COMMAND ${CMAKE_COMMAND} -E env AOAS=$<TARGET_FILE:aoas> SRC=${PROJECT_SOURCE_DIR}
         bash ${CMAKE_CURRENT_SOURCE_DIR}/export_cli_test.sh)

# Every preset exported on the GPU and the CPU, its bytes against the checksums stored in
# tests/data/export-checksums.txt: a change not meant to change the look leaves them all equal
# (the script's --update regenerates them when a change is meant to).
add_test(NAME export_checksums COMMAND ${CMAKE_COMMAND} -E env AOAS=$<TARGET_FILE:aoas> SRC=${PROJECT_SOURCE_DIR}
         bash ${CMAKE_CURRENT_SOURCE_DIR}/export_checksums_test.sh)

# A real consumer: three.js's HDRLoader, EXRLoader and HDRCubeTextureLoader parse our exports in
# Node (three pinned in tests/threejs/package.json, installed into the build tree on first use
# from the npm registry). Fails, with a message, without node/npm.
add_test(NAME threejs_loaders
         COMMAND ${CMAKE_COMMAND} -E env AOAS=$<TARGET_FILE:aoas>
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/threejs/run.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/node-three)

# A real consumer: Babylon.js (@babylonjs/core from npm, pinned by tests/babylon/package-lock.json,
# installed into the build tree on first use) loads our --target babylon exports in Node through
# its own CubeTexture face loading and its own panorama-to-cube conversion.
add_test(NAME babylon_loaders
         COMMAND ${CMAKE_COMMAND} -E env AOAS=$<TARGET_FILE:aoas>
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/babylon/run.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/node-babylon)

# A real consumer: Blender (Debian's blender, headless) renders a tiny view towards the style's sun
# with our --target blender EXR as the World's Environment Texture. Skipped (77) only
# where blender is not installed.
add_test(NAME blender_world
         COMMAND ${CMAKE_COMMAND} -E env AOAS=$<TARGET_FILE:aoas>
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/blender/run.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(blender_world PROPERTIES SKIP_RETURN_CODE 77)

# The three.js runtime (runtime/three): its generated programs compile as GLSL ES 3.00,
# and in Debian's chromium (headless, SwiftShader) it draws every preset as `aoas sample` does
# (three and puppeteer-core pinned by tests/runtime/package-lock.json, installed into the build
# tree). Skipped (77) only where no chromium is installed.
add_test(NAME runtime_glsl_es COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runtime_glsl_es_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME runtime_browser
         COMMAND ${CMAKE_COMMAND} -E env AOAS=$<TARGET_FILE:aoas>
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/runtime/run.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/node-runtime)
set_tests_properties(runtime_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
# The runtime's host packing against aoas params on 40 seeded random styles from the schema's
# whole range (Node only).
add_test(NAME runtime_params
         COMMAND ${CMAKE_COMMAND} -E env AOAS=$<TARGET_FILE:aoas>
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/runtime/params_test.sh ${PROJECT_SOURCE_DIR} 40 1)
# The runtime's style reading against hostile input: set()'s pointers resolved against the
# schema (RFC 6901, own properties only), "__proto__" keys in JSON, a polluted Object.prototype
# (Node only).
add_test(NAME runtime_style_pointers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runtime/style_pointers_test.sh ${PROJECT_SOURCE_DIR})

# The sanitized build (scripts/sanitized-tests.sh) runs the unit suites and these.
set_tests_properties(cli export_cli editor_e2e PROPERTIES LABELS "cli;slow")


# doctest_discover_tests splits a test's name at ';' into several ctest filters that match
# nothing, and ctest then reports the never-run test as passed: no test name may hold one.
add_test(NAME test_names_run_under_ctest
         COMMAND bash -c "! grep -n 'TEST_CASE(\"[^\"]*;' ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")

# `ctest -L quick`: the unit cases not labelled slow (quick_labels.cmake, read once ctest has
# discovered them) and these checks; the rest (the browser, Blender, Node loaders, the bench's
# smoke runs, the editor under X, every preset's export) carry "slow".
set_tests_properties(glsl_compiles glsl_pattern_compiles style_schema runtime_glsl_es runtime_params
                     runtime_style_pointers test_names_run_under_ctest PROPERTIES LABELS quick)
set_tests_properties(runtime_browser blender_world threejs_loaders babylon_loaders export_checksums
                     PROPERTIES LABELS slow)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/quick_labels.cmake)

if(AOAS_FUZZ)
  add_subdirectory(fuzz)
endif()

if(AOAS_SANITIZE)
  add_executable(aoas_leak_probe sanitizers/leak_probe.cpp)
  target_link_libraries(aoas_leak_probe PRIVATE sky::export sky::core sky::warnings)
  add_test(NAME sanitizer_leak_check
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/leak_probe_test.sh $<TARGET_FILE:aoas_leak_probe>)
  set_tests_properties(sanitizer_leak_check PROPERTIES LABELS unit)
endif()
