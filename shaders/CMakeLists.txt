# The sky model, written once in a GLSL subset that also compiles as C++ (sky_model.glsl).
# sky::shaders gives C++ targets the include path to the .glsl files.
add_library(aoas_shaders INTERFACE)
target_include_directories(aoas_shaders INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
add_library(sky::shaders ALIAS aoas_shaders)

set(AOAS_SHADER_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/sky_types.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/sky_model.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/tonemap.glsl
  CACHE INTERNAL "Shared model sources")
