cmake_minimum_required(VERSION 3.25)
project(aoas_sky_studio VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Every dependency is a Debian 12 package; nothing is vendored or downloaded.
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(CLI11 REQUIRED)
# Debian 12's OpenImageIOConfig.cmake names /usr/include/opencv4 (absent without OpenCV),
# which CMake rejects; its pkg-config file is clean.
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(doctest REQUIRED)
# The GPU renderer and the editor: headless EGL + libepoxy, GLFW, Dear ImGui (1.86, with
# its GLFW and OpenGL3 backends inside libimgui.a).
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(Threads REQUIRED)

# AOAS_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer for every target (the
# sanitized build, scripts/sanitized-tests.sh; docs/reliability.md). Any report fails the
# test that made it. Mesa's software GL driver leaks two small blocks per process and is
# unloaded before the leak check; sanitizer_support.cpp keeps it loaded so that the one
# suppression (tests/sanitizers/lsan.supp) can name it: leaks of the project's own code are
# still reported.
option(AOAS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# AOAS_FUZZ (clang): libFuzzer targets for the file readers (tests/fuzz).
option(AOAS_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(AOAS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AOAS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT AOAS_SANITIZE)
    message(FATAL_ERROR "AOAS_FUZZ needs clang (libFuzzer) and AOAS_SANITIZE (the fuzzers run under the sanitizers): "
                        "CXX=clang++ cmake -DAOAS_SANITIZE=ON -DAOAS_FUZZ=ON ... (scripts/sanitized-tests.sh)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Warnings for our own targets only.
add_library(aoas_warnings INTERFACE)
target_compile_options(aoas_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  # The embedded shader sources are one literal per file (sky_model.glsl is over 64 KiB, the
  # minimum the standard asks compilers to support); gcc and clang take far longer ones.
  $<$<CXX_COMPILER_ID:Clang>:-Wno-overlength-strings>)
add_library(sky::warnings ALIAS aoas_warnings)

enable_testing()

add_subdirectory(shaders)
add_subdirectory(sky_core)
add_subdirectory(export)
add_subdirectory(bench)
add_subdirectory(app)
add_subdirectory(tests)

if(AOAS_SANITIZE)
  find_file(AOAS_MESA_DRIVER swrast_dri.so PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/dri /usr/lib/dri NO_DEFAULT_PATH)
  add_library(aoas_sanitizer_support OBJECT tests/sanitizers/sanitizer_support.cpp)
  target_compile_definitions(aoas_sanitizer_support PRIVATE
    AOAS_LSAN_SUPPRESSIONS="${PROJECT_SOURCE_DIR}/tests/sanitizers/lsan.supp"
    $<$<BOOL:${AOAS_MESA_DRIVER}>:AOAS_MESA_DRIVER="${AOAS_MESA_DRIVER}">)
  # Into every executable (a static library would drop the unreferenced object).
  function(aoas_link_sanitizer_support dir)
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t IN LISTS targets)
      get_target_property(type ${t} TYPE)
      if(type STREQUAL "EXECUTABLE")
        target_link_libraries(${t} PRIVATE aoas_sanitizer_support ${CMAKE_DL_LIBS})
      endif()
    endforeach()
    get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
    foreach(sub IN LISTS subdirs)
      aoas_link_sanitizer_support(${sub})
    endforeach()
  endfunction()
  aoas_link_sanitizer_support(${PROJECT_SOURCE_DIR})
endif()
