# The core: standard library + Eigen only, compiled natively and to WebAssembly.
# Sources are globbed so that each algorithm is one file and adding one needs no edit here.
file(GLOB_RECURSE BF_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(bf_core STATIC ${BF_CORE_SOURCES})
target_include_directories(bf_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bf_core PUBLIC Eigen3::Eigen)
if(NOT EMSCRIPTEN)
  find_package(Threads REQUIRED)  # core/parallel.h
  target_link_libraries(bf_core PUBLIC Threads::Threads)
endif()
target_compile_options(bf_core PRIVATE -Wall -Wextra -Wno-unused-parameter -Werror
  # GCC reports maybe-uninitialized inside inlined CGAL, boost::optional and Eigen code at -O1 (false positives
  # in dependency headers, e.g. CGAL's Point_inside_vertical_ray_cast): a warning, not an error.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-error=maybe-uninitialized>)
if(EMSCRIPTEN)
  target_compile_options(bf_core PUBLIC -msimd128)
endif()
