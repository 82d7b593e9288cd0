rths_library(NAME matlab SOURCES mat_file.cc records.cc
  DEPS rths::core rths::excitation rths::damper_identification nlohmann_json::nlohmann_json fmt::fmt
       rths::matio)
rths_test(NAME matlab_test SOURCES test/mat_file_test.cc DEPS rths::matlab rths::dampers rths_testing)
if(TARGET matlab_test)
  target_compile_definitions(matlab_test PRIVATE RTHS_PYTHON="${RTHS_PYTHON}")
endif()
