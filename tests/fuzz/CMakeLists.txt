# libFuzzer targets for every reader of user files (tools/fuzz.sh builds this tree with clang:
# cmake -DBF_FUZZ=ON).  Each target feeds the fuzzer's bytes to one reader, which must return a value or
# an error and never crash, hang, leak or trip a sanitizer.  The native readers of file formats built on
# C libraries (GIFTI, NIfTI) take a path: their targets write the bytes to a file first.
include(${PROJECT_SOURCE_DIR}/cmake/NiftiGiftiLibraries.cmake)

set(BF_IO ${PROJECT_SOURCE_DIR}/native/io)
add_library(bf_fuzz_io STATIC ${BF_IO}/file_io.cpp ${BF_IO}/ply_io.cpp ${BF_IO}/obj_io.cpp ${BF_IO}/gifti_io.cpp ${BF_IO}/gifti_structure.cpp
            ${BF_IO}/nifti_io.cpp ${BF_IO}/mesh_writers.cpp ${BF_IO}/mesh_reader.cpp)
target_include_directories(bf_fuzz_io PUBLIC ${PROJECT_SOURCE_DIR}/native PRIVATE ${NIFTI_INCLUDE_DIR} ${GIFTI_INCLUDE_DIR})
target_link_libraries(bf_fuzz_io PUBLIC bf_core ${GIFTI_LIBRARY} ${NIFTI_LIBRARY} ${ZNZ_LIBRARY} ZLIB::ZLIB m)

set(BF_FUZZ_TARGETS contour_stack json grid_json points_json label_table anatomy_json ply obj gifti nifti points_csv
    macro_element_set model swc ntscable)
foreach(t ${BF_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE bf_fuzz_io)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_compile_options(fuzz_${t} PRIVATE -Wall -Wextra -Werror)
endforeach()

# Binary seeds (PLY, GIFTI, NIfTI) written by our own writers; the text seeds are in seeds/.
add_executable(fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE bf_fuzz_io)
