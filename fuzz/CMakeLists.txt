# Fuzz targets (docs/lab-link.md, "Fuzzing").
#
#   wire_decode_fuzz  the lab-link datagram decoder (Decode, DecodeValues, DecodeLayout)
#   scenario_fuzz     the scenario parser (LoadScenario and the reader of the scenario's kind)
#
# With RTHS_FUZZ=ON (clang) they are libFuzzer programs (`make fuzz` builds and runs them).
# In every build with tests, the same entry points are linked to replay_main.cc and the saved
# corpora in fuzz/corpus/<target>/ are replayed as ordinary ctest tests.
set(_fuzz_targets wire_decode scenario)
set(_fuzz_deps_wire_decode rths::lablink)
set(_fuzz_deps_scenario rths::scenario)

foreach(t ${_fuzz_targets})
  if(RTHS_FUZZ)
    add_executable(${t}_fuzz ${t}_fuzz.cc)
    target_link_libraries(${t}_fuzz PRIVATE ${_fuzz_deps_${t}})
    target_link_options(${t}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
  if(RTHS_BUILD_TESTS)
    add_executable(${t}_replay ${t}_fuzz.cc replay_main.cc)
    target_link_libraries(${t}_replay PRIVATE ${_fuzz_deps_${t}})
    add_test(NAME fuzz_replay_${t} COMMAND ${t}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    set_tests_properties(fuzz_replay_${t} PROPERTIES TIMEOUT 120)
  endif()
endforeach()
