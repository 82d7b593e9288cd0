# rths_library(NAME concept SOURCES ... DEPS ...)
#   Builds the static library rths_<concept> from sources in src/rths/<concept>; headers are
#   included as "rths/<concept>/file.h".
function(rths_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_library(rths_${ARG_NAME} STATIC ${ARG_SOURCES})
  target_include_directories(rths_${ARG_NAME} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(rths_${ARG_NAME} PUBLIC ${ARG_DEPS})
  add_library(rths::${ARG_NAME} ALIAS rths_${ARG_NAME})
endfunction()

# Unity builds (docs/performance.md, "Build and test from a fresh clone"). RTHS_UNITY_BUILD
# (ON) compiles the sources of each library in batches of RTHS_UNITY_BATCH and those of each test
# executable in batches of RTHS_UNITY_TEST_BATCH (CMake UNITY_BUILD): the headers (Eigen,
# gtest, fmt, toml++, nlohmann-json) are parsed, and their shared templates instantiated and
# compiled, once per batch instead of once per file. It pays on a fresh build (make demo, make
# test, CI); a developer editing one file and rebuilding may prefer -DRTHS_UNITY_BUILD=OFF. Every
# file's own helpers therefore live in a namespace of their own: in test files a namespace named
# after the file, in library files names that say what they are.
option(RTHS_UNITY_BUILD "Compile library and test sources in unity batches (faster fresh builds)" ON)
set(RTHS_UNITY_BATCH 16 CACHE STRING "Library sources compiled together per unity batch")
set(RTHS_UNITY_TEST_BATCH 8 CACHE STRING "Test sources compiled together per unity batch")
if(RTHS_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE ${RTHS_UNITY_BATCH})
endif()

# rths_test_build_settings(target)
#   How test code is compiled: in unity batches of RTHS_UNITY_TEST_BATCH (above), and at
#   RTHS_TEST_OPT (-O1): the compile time of a test file is template instantiation (gtest, Eigen)
#   and code generation, not parsing; -O1 compiles 15-40 % faster than -O3 and the libraries under
#   test keep the build type's flags.
set(RTHS_TEST_OPT "-O1" CACHE STRING "Optimisation of test code in optimised builds (empty: the build type's)")
function(rths_test_build_settings target)
  if(RTHS_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD_BATCH_SIZE ${RTHS_UNITY_TEST_BATCH})
  endif()
  if(RTHS_TEST_OPT)
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:${RTHS_TEST_OPT}>)
  endif()
endfunction()

# rths_program_build_settings(target)
#   The command-line programs' own sources (rths, train_tf_bpnn, identify_mr200kn,
#   calibrate_bmm_fig9, compare_mr_models) parse arguments with CLI11, which is header-only: a file
#   with one CLI11 option compiles in 8.0 s at -O3 and 4.9 s at -O1 (user time, GCC 12). The
#   programs call the libraries, compiled at the build type's flags, for every computation, so
#   their own code is compiled at RTHS_PROGRAM_OPT (-O1).
set(RTHS_PROGRAM_OPT "-O1" CACHE STRING "Optimisation of the command-line programs' own sources (empty: the build type's)")
function(rths_program_build_settings target)
  set_target_properties(${target} PROPERTIES RTHS_STATIC_HDF5 ${RTHS_STATIC_HDF5})
  if(RTHS_PROGRAM_OPT)
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:${RTHS_PROGRAM_OPT}>)
  endif()
endfunction()

# rths_test(NAME test_name SOURCES ... DEPS ...)
#   One GoogleTest executable, registered with ctest test by test. Tests know where the source
#   tree is through RTHS_SOURCE_DIR (the committed data: data/, scenarios/) and the build tree
#   through RTHS_BINARY_DIR; nothing outside the checkout is read.
function(rths_test)
  if(NOT RTHS_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  rths_test_build_settings(${ARG_NAME})
  target_compile_definitions(${ARG_NAME} PRIVATE
    RTHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RTHS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  include(GoogleTest)
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# rths_define_hdf5_targets()
#   rths::hdf5 and rths::matio, what rths::runtime (signals.h5) and rths::matlab (.mat) link.
#   Debian's libhdf5_serial.so needs libcurl and libcrypto for its read-only S3 driver; loading
#   them maps 34 libraries and runs their constructors (GnuTLS, Kerberos, LDAP, OpenSSL): an empty
#   program linked with libhdf5_serial.so starts in 5.5 ms, against 2.1 ms for one linked with the
#   static libhdf5.a from the same package (libhdf5-dev), which brings in only the objects it
#   calls and no S3 driver (docs/performance.md). So a target whose property RTHS_STATIC_HDF5 is
#   true (the command-line programs, rths_program_build_settings) links the static archives of
#   HDF5 and matio (libmatio-dev); every other target (tests, the Python module, which must be
#   position-independent and may share the process with h5py's HDF5) links the shared ones.
#   The choice is a generator expression evaluated for the target being linked.
function(rths_define_hdf5_targets)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
  set(static_hdf5 "")
  set(static_matio "")
  if(RTHS_STATIC_HDF5)
    foreach(lib ${HDF5_C_LIBRARIES})
      if(lib MATCHES "/libhdf5\\.so$")
        string(REGEX REPLACE "\\.so$" ".a" candidate "${lib}")
        if(EXISTS "${candidate}")
          set(static_hdf5 "${candidate}")
        endif()
      endif()
    endforeach()
    find_library(RTHS_MATIO_STATIC NAMES libmatio.a HINTS ${MATIO_LIBRARY_DIRS})
    if(static_hdf5 AND RTHS_MATIO_STATIC)
      set(static_matio "${RTHS_MATIO_STATIC}")
    else()
      message(STATUS "rths: no static HDF5/matio archive found: the programs link the shared libraries")
      set(static_hdf5 "")
    endif()
  endif()
  set(is_static "$<BOOL:$<TARGET_PROPERTY:RTHS_STATIC_HDF5>>")
  if(NOT static_hdf5)
    set(is_static "0")
  endif()
  add_library(rths_hdf5 INTERFACE)
  target_include_directories(rths_hdf5 INTERFACE ${HDF5_INCLUDE_DIRS})
  foreach(lib ${HDF5_C_LIBRARIES})
    target_link_libraries(rths_hdf5 INTERFACE "$<$<NOT:${is_static}>:${lib}>")
  endforeach()
  if(static_hdf5)
    # What libhdf5.a itself needs without the S3 driver (libhdf5.settings: "Extra libraries").
    foreach(lib "${static_hdf5}" ${HDF5_C_LIBRARY_sz} ${HDF5_C_LIBRARY_z} ${CMAKE_DL_LIBS} m)
      target_link_libraries(rths_hdf5 INTERFACE "$<${is_static}:${lib}>")
    endforeach()
  endif()
  add_library(rths::hdf5 ALIAS rths_hdf5)

  add_library(rths_matio INTERFACE)
  target_include_directories(rths_matio INTERFACE ${MATIO_INCLUDE_DIRS})
  target_link_libraries(rths_matio INTERFACE "$<$<NOT:${is_static}>:PkgConfig::MATIO>")
  if(static_matio)
    target_link_libraries(rths_matio INTERFACE "$<${is_static}:${static_matio}>")
  endif()
  target_link_libraries(rths_matio INTERFACE rths::hdf5)
  add_library(rths::matio ALIAS rths_matio)
endfunction()
