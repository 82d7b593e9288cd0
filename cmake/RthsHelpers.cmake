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

# rths_test_build_settings(target)
#   How test code is compiled (docs/performance.md, "Build and test from a fresh clone"):
#   RTHS_TEST_OPT (-O1): the compile time of a test file is template instantiation (gtest, Eigen)
#   and code generation, not parsing; -O1 compiles 15-40 % faster than -O3 and the libraries under
#   test keep the build type's flags. RTHS_TEST_UNITY_BATCH > 0 compiles the sources of one test
#   executable together in batches of that many (CMake unity build); off by default, since many
#   test files of one executable define the same constants (kPi, kDt, kG) in anonymous namespaces.
set(RTHS_TEST_UNITY_BATCH 0 CACHE STRING "Test sources compiled together per unity batch (0: unity build off)")
set(RTHS_TEST_OPT "-O1" CACHE STRING "Optimisation of test code in optimised builds (empty: the build type's)")
function(rths_test_build_settings target)
  if(RTHS_TEST_UNITY_BATCH GREATER 0)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${RTHS_TEST_UNITY_BATCH})
  endif()
  if(RTHS_TEST_OPT)
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:${RTHS_TEST_OPT}>)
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
