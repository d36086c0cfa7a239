add_library(aoas_export
  src/image_io.cpp
)
add_library(sky::export ALIAS aoas_export)
target_include_directories(aoas_export PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aoas_export
  PUBLIC sky::core
  PRIVATE PkgConfig::OpenImageIO sky::warnings)
