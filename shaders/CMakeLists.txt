# The sky model, written once in a GLSL subset that also compiles as C++ (sky_model.glsl).
# sky::shaders gives C++ targets the include path to the .glsl files and, for the GPU
# renderer, a generated header embedding every source (aoas_embedded_shaders.h).
set(AOAS_SHADER_FILES
  kGlslPrelude=${CMAKE_CURRENT_SOURCE_DIR}/glsl_prelude.glsl
  kSkyTypes=${CMAKE_CURRENT_SOURCE_DIR}/sky_types.glsl
  kSkyModel=${CMAKE_CURRENT_SOURCE_DIR}/sky_model.glsl
  kTonemap=${CMAKE_CURRENT_SOURCE_DIR}/tonemap.glsl
  kProjection=${CMAKE_CURRENT_SOURCE_DIR}/projection.glsl
  kPatternTypes=${CMAKE_CURRENT_SOURCE_DIR}/pattern_types.glsl
  kPattern=${CMAKE_CURRENT_SOURCE_DIR}/pattern.glsl
  kSkyPass=${CMAKE_CURRENT_SOURCE_DIR}/sky_pass.frag.glsl
  kGpuTables=${CMAKE_CURRENT_SOURCE_DIR}/gpu_tables.glsl
  kTransmittanceBake=${CMAKE_CURRENT_SOURCE_DIR}/transmittance_bake.frag.glsl
  kViewTableBake=${CMAKE_CURRENT_SOURCE_DIR}/view_table_bake.frag.glsl
  kMultipleScatteringBake=${CMAKE_CURRENT_SOURCE_DIR}/multiple_scattering_bake.frag.glsl
  kMultipleScatteringOrderBake=${CMAKE_CURRENT_SOURCE_DIR}/multiple_scattering_order_bake.frag.glsl
  kPreviewTable=${CMAKE_CURRENT_SOURCE_DIR}/preview_table.frag.glsl
)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/generated/aoas_embedded_shaders.h)
set(depends "")
foreach(entry IN LISTS AOAS_SHADER_FILES)
  string(REPLACE "=" ";" parts "${entry}")
  list(GET parts 1 path)
  list(APPEND depends ${path})
endforeach()
string(REPLACE ";" "|" files_arg "${AOAS_SHADER_FILES}")  # a ';' would split the command
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded} -DNAMESPACE=aoas::shaders "-DFILES=${files_arg}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${depends} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding shader sources"
  VERBATIM)
# SkyParams' fields, read from the struct itself (the host's one list of them).
set(sky_params_fields ${CMAKE_CURRENT_BINARY_DIR}/generated/aoas_sky_params_fields.h)
add_custom_command(
  OUTPUT ${sky_params_fields}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/sky_types.glsl -DOUTPUT=${sky_params_fields}
          -P ${PROJECT_SOURCE_DIR}/cmake/SkyParamsFields.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sky_types.glsl ${PROJECT_SOURCE_DIR}/cmake/SkyParamsFields.cmake
  COMMENT "Listing SkyParams' fields"
  VERBATIM)
add_custom_target(aoas_embed_shaders DEPENDS ${embedded} ${sky_params_fields})

add_library(aoas_shaders INTERFACE)
target_include_directories(aoas_shaders INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(aoas_shaders aoas_embed_shaders)
add_library(sky::shaders ALIAS aoas_shaders)
