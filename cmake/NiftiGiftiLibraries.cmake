# niftiio (+ znz, zlib) and giftiio, the C libraries behind the NIfTI and GIFTI readers (native/io), found
# once for the program (native/) and the fuzz tree (tests/fuzz/): NIFTI_INCLUDE_DIR, NIFTI_LIBRARY,
# ZNZ_LIBRARY, ZLIB::ZLIB, GIFTI_INCLUDE_DIR, GIFTI_LIBRARY.
find_path(NIFTI_INCLUDE_DIR nifti1_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI_LIBRARY niftiio REQUIRED)
find_library(ZNZ_LIBRARY znz REQUIRED)
find_package(ZLIB REQUIRED)
find_path(GIFTI_INCLUDE_DIR gifti_io.h PATH_SUFFIXES gifti REQUIRED)
find_library(GIFTI_LIBRARY giftiio REQUIRED)
