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
  test_style_json.cpp
)
target_link_libraries(aoas_core_tests PRIVATE sky::core doctest::doctest sky::warnings)
target_compile_definitions(aoas_core_tests PRIVATE AOAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
doctest_discover_tests(aoas_core_tests)

# End-to-end tests of the aoas command line.
add_test(NAME cli COMMAND ${CMAKE_COMMAND} -E env AOAS=$<TARGET_FILE:aoas> SRC=${PROJECT_SOURCE_DIR}
         bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh)

# The shared model is valid GLSL 4.50 (glslang-tools).
add_test(NAME glsl_compiles COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/glsl_compile_test.sh ${PROJECT_SOURCE_DIR}/shaders)
