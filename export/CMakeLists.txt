add_library(aoas_export
  src/image_io.cpp
  src/gl_context.cpp
  src/shader_assembly.cpp
  src/cpu_renderer.cpp
  src/gpu_renderer.cpp
  src/targets.cpp
  src/exporter.cpp
  src/irradiance_sh.cpp
)
add_library(sky::export ALIAS aoas_export)
target_include_directories(aoas_export PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aoas_export
  PUBLIC sky::core
  PRIVATE PkgConfig::OpenImageIO PkgConfig::EPOXY PkgConfig::EGL sky::warnings)
