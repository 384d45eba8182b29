# Benchmarks of the core algorithms without process start or file formats
# (driven by the scripts beside them, e.g. splines.py).  Native only.
add_executable(spline_fit_bench ${CMAKE_CURRENT_SOURCE_DIR}/spline_fit_bench.cpp)
target_link_libraries(spline_fit_bench PRIVATE bf_native)
target_compile_options(spline_fit_bench PRIVATE -Wall -Wextra -Wno-unused-parameter)
add_executable(locate_bench ${CMAKE_CURRENT_SOURCE_DIR}/locate_bench.cpp)
target_link_libraries(locate_bench PRIVATE bf_core)
target_compile_options(locate_bench PRIVATE -Wall -Wextra -Wno-unused-parameter)
# Moved out of tests/native (they printed tables and asserted nothing); they include its test fixtures.
add_executable(curvature_accuracy ${CMAKE_CURRENT_SOURCE_DIR}/curvature_accuracy.cpp)
target_include_directories(curvature_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/tests/native)
target_link_libraries(curvature_accuracy PRIVATE bf_core)
target_compile_options(curvature_accuracy PRIVATE -Wall -Wextra -Wno-unused-parameter)
# Its fit table sets CGAL's degree-2 jet (Monge_via_jet_fitting, header-only, Eigen's SVD) on the same points.
find_package(CGAL QUIET)
if(CGAL_FOUND)
  target_link_libraries(curvature_accuracy PRIVATE CGAL::CGAL)
  target_compile_definitions(curvature_accuracy PRIVATE BF_WITH_CGAL_JET CGAL_EIGEN3_ENABLED)
endif()
add_executable(bvh_bench ${CMAKE_CURRENT_SOURCE_DIR}/bvh_bench.cpp)
target_include_directories(bvh_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/native)
target_link_libraries(bvh_bench PRIVATE bf_core)
target_compile_options(bvh_bench PRIVATE -Wall -Wextra -Wno-unused-parameter)
