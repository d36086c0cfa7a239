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

# Warnings for our own targets only.
add_library(aoas_warnings INTERFACE)
target_compile_options(aoas_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
add_library(sky::warnings ALIAS aoas_warnings)

enable_testing()

add_subdirectory(shaders)
add_subdirectory(sky_core)
add_subdirectory(export)
add_subdirectory(app)
add_subdirectory(tests)
add_subdirectory(bench)
