cmake_minimum_required(VERSION 3.22)
project(mpc-planner VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MPC_WERROR "Treat warnings as errors" OFF)
option(MPC_BUILD_GUI "Build the Qt/OpenSceneGraph planner" ON)
option(MPC_BUILD_TESTS "Build the tests" ON)
option(MPC_BUILD_BENCH "Build the Google Benchmark suite" OFF)
option(MPC_BUILD_FUZZ "Build the libFuzzer targets (clang; preset fuzz)" OFF)

add_library(mpc_warnings INTERFACE)
target_compile_options(mpc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  $<$<BOOL:${MPC_WERROR}>:-Werror>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt 2.7 REQUIRED)
find_package(Qt6 REQUIRED COMPONENTS Core)
# Debian's libgeographiclib-dev ships a pkg-config file (its FindGeographicLib.cmake is not on
# CMake's module path).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GeographicLib REQUIRED IMPORTED_TARGET geographiclib>=1.50)

add_subdirectory(core)
if(MPC_BUILD_GUI)
  find_package(Qt6 REQUIRED COMPONENTS Widgets OpenGLWidgets OpenGL Charts Svg)
  find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgViewer osgGA osgUtil osgText osgDB)
  add_subdirectory(ui)
endif()
add_subdirectory(app)

if(MPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MPC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MPC_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
