# Native side: adapters to libraries that stay native (niftiio, giftiio, CGAL,
# Draco, tinygltf) and the `brainforest` command-line program.
include(${PROJECT_SOURCE_DIR}/cmake/NiftiGiftiLibraries.cmake)

# CGAL 5.5 is header-only; exact predicates bring GMP/MPFR with CGAL::CGAL.
find_package(CGAL REQUIRED)

# Surface .glb (io/gltf_writer): Debian's libdraco-dev ships a CMake config
# (draco::draco); libtinygltf-dev builds tinygltf as a shared library with a
# CMake config (TinyGLTF::TinyGLTF), so no TINYGLTF_IMPLEMENTATION here.
find_package(draco CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)

file(GLOB BF_NATIVE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
file(GLOB BF_NATIVE_RECONSTRUCT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reconstruct/*.cpp)
file(GLOB BF_NATIVE_ANATOMY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/anatomy/*.cpp)
file(GLOB BF_NATIVE_MACRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/macro/*.cpp)
file(GLOB BF_NATIVE_ELEMENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/elements/*.cpp)
file(GLOB BF_NATIVE_NEURONS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/neurons/*.cpp)
add_library(bf_native STATIC ${BF_NATIVE_IO_SOURCES} ${BF_NATIVE_RECONSTRUCT_SOURCES} ${BF_NATIVE_ANATOMY_SOURCES}
            ${BF_NATIVE_MACRO_SOURCES} ${BF_NATIVE_ELEMENTS_SOURCES} ${BF_NATIVE_NEURONS_SOURCES})
target_include_directories(bf_native PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${NIFTI_INCLUDE_DIR} ${GIFTI_INCLUDE_DIR})
target_link_libraries(bf_native PUBLIC bf_core PRIVATE CGAL::CGAL draco::draco TinyGLTF::TinyGLTF ${GIFTI_LIBRARY} ${NIFTI_LIBRARY} ${ZNZ_LIBRARY} ZLIB::ZLIB m)
target_compile_options(bf_native PRIVATE -Wall -Wextra -Wno-unused-parameter -Werror
  # GCC reports maybe-uninitialized inside inlined CGAL, boost::optional and Eigen code at -O1 (false positives
  # in dependency headers, e.g. CGAL's Point_inside_vertical_ray_cast): a warning, not an error.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-error=maybe-uninitialized>)

file(GLOB BF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(brainforest ${BF_CLI_SOURCES})
target_link_libraries(brainforest PRIVATE bf_native)
target_compile_definitions(brainforest PRIVATE BF_VERSION="${PROJECT_VERSION}")
target_compile_options(brainforest PRIVATE -Wall -Wextra -Wno-unused-parameter -Werror
  # GCC reports maybe-uninitialized inside inlined CGAL, boost::optional and Eigen code at -O1 (false positives
  # in dependency headers, e.g. CGAL's Point_inside_vertical_ray_cast): a warning, not an error.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-error=maybe-uninitialized>)
