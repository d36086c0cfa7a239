add_library(aoas_sky_core
  src/style.cpp
  src/sky_params.cpp
  src/lut.cpp
  src/auto_tier.cpp
  src/model_float.cpp
  src/model_double.cpp
  src/pattern.cpp
  src/pattern_float.cpp
  src/pattern_double.cpp
  src/reference.cpp
  src/path_tracer.cpp
  src/evaluator.cpp
  src/camera.cpp
  src/hue.cpp
  src/accuracy.cpp
  src/style_json.cpp
  src/staged_write.cpp
)
add_library(sky::core ALIAS aoas_sky_core)
target_include_directories(aoas_sky_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aoas_sky_core
  PUBLIC sky::shaders glm::glm nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE sky::warnings)
# The model's C++ build must not turn float math into something the GPU would not do.
set_source_files_properties(src/model_float.cpp src/pattern_float.cpp PROPERTIES COMPILE_OPTIONS "-fno-fast-math;-ffp-contract=off;-fno-math-errno;-O3")
