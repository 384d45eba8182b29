# Native test layer: GoogleTest through ctest.  Each tests/native/*.cpp mirrors a source file.
# The folded anatomy phantom (support/anatomy_phantom.h) written to files, for CLI, browser and bench tests.
add_executable(bf_anatomy_phantom support/make_anatomy_phantom.cpp)
target_link_libraries(bf_anatomy_phantom PRIVATE bf_native)
# The analytic macro-elements folder (support/analytic_macro_folder.h) written to files, for the element stage's
# benchmark (tools/bench/elements.py).
add_executable(bf_sector_macro_folder support/make_sector_macro_folder.cpp)
target_link_libraries(bf_sector_macro_folder PRIVATE bf_native)
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB BF_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/native/*.cpp)
add_executable(brainforest_tests ${BF_TEST_SOURCES})
target_link_libraries(brainforest_tests PRIVATE bf_native GTest::gtest_main)
target_compile_definitions(brainforest_tests PRIVATE
  BF_CLI="$<TARGET_FILE:brainforest>"
  BF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BF_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  BF_ANATOMY_PHANTOM="$<TARGET_FILE:bf_anatomy_phantom>")
add_dependencies(brainforest_tests brainforest bf_anatomy_phantom)
# 1800 s: BuildColin27 runs the whole pipeline on Colin27 (about 7 min alone with the anatomy stage, past 10 min
# beside the other tests on two cores); the others take seconds.
gtest_discover_tests(brainforest_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800)

# Peer test of the spline fits: `brainforest fit-surface` / `fit-curve` against
# Dierckx's FITPACK in Debian's scipy (needs /usr/bin/python3 with python3-scipy).
add_test(NAME peer_spline_fits_vs_scipy
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/peers/fit_cli_vs_scipy.py
                 $<TARGET_FILE:brainforest> ${CMAKE_CURRENT_BINARY_DIR}/tmp/peer_spline_fits)
set_tests_properties(peer_spline_fits_vs_scipy PROPERTIES TIMEOUT 300)
