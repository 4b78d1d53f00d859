cmake_minimum_required(VERSION 3.25)
project(stonewalk VERSION 0.1.0 LANGUAGES C CXX)

# stonewalk: DURUS walking on stepping stones with a CLF-ECBF-QP controller
# (Nguyen, Hereid, Grizzle, Ames, Sreenath, CDC 2016) in MuJoCo 2.2.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STONEWALK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STONEWALK_TESTS "Build the tests" ON)

# Every dependency is a Debian bookworm package (.ci/install-deps.sh).
find_package(mujoco 2.2 REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio quality)
find_package(assimp REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(tomlplusplus 3 REQUIRED CONFIG)
find_package(CLI11 2 REQUIRED CONFIG)
find_package(MathGL2 REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# Video encoding (render/video_writer.cc): MP4 muxing, H.264 via libx264, BGR to YUV.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)

# Flags for the project's own targets only (not for imported ones).
add_library(stonewalk_flags INTERFACE)
target_compile_options(stonewalk_flags INTERFACE -Wall -Wextra -Wpedantic -Werror
                       -Wno-error=deprecated-declarations)
target_compile_definitions(stonewalk_flags INTERFACE
                           STONEWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           STONEWALK_VERSION="${PROJECT_VERSION}")
if(STONEWALK_SANITIZE)
  # GCC 12 with the sanitizers reports std::regex's own std::function members as "maybe
  # uninitialized" (a false positive inside libstdc++); keep it a warning there.
  target_compile_options(stonewalk_flags INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                         -Wno-error=maybe-uninitialized)
  target_link_options(stonewalk_flags INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(src)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(src/app)

if(STONEWALK_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
