# BrainForest: from a brain MRI to a navigable hexahedral finite-element model.
# One C++ core (shared/) built natively (native/, tests/) and to WebAssembly (wasm/).
cmake_minimum_required(VERSION 3.21)
project(BrainForest VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Several build trees (native, sanitizers, WASM, developers' own, CI's fresh clones) compile the
# same sources: a compiler cache shares the work between them. Paths are hashed relative to the
# checkout and the working directory is left out, so a clone in another folder hits the cache
# that an earlier clone filled (a cold build of all three trees is most of CI's 90 minutes).
find_program(BF_CCACHE ccache)
if(BF_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER
      ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${BF_CCACHE})
endif()

option(BF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(BF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(EMSCRIPTEN)
  # Debian's Eigen has no config that the Emscripten sysroot can see; the headers are plain.
  add_library(Eigen3::Eigen INTERFACE IMPORTED)
  set_target_properties(Eigen3::Eigen PROPERTIES INTERFACE_INCLUDE_DIRECTORIES /usr/include/eigen3)
else()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()

# The fuzz tree (tools/fuzz.sh): clang's libFuzzer with ASan + UBSan, the core and the readers only.
option(BF_FUZZ "Build the libFuzzer targets of tests/fuzz (clang) instead of the program and its tests" OFF)
if(BF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BF_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(shared)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(shared)
if(EMSCRIPTEN)
  add_subdirectory(wasm)
else()
  add_subdirectory(native)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NOT EMSCRIPTEN)
  add_subdirectory(tools/bench)
endif()
