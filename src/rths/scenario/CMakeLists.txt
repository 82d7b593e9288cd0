rths_library(NAME scenario
  SOURCES table_reader.cc scenario.cc damper_params.cc failsafe_keys.cc build.cc rig_config.cc run.cc table.cc kinds.cc characterization.cc
          blade_config.cc blade_structure_config.cc blade_aero_config.cc rotor_stability.cc rotor_steady_state.cc sweep.cc rotor_rtds.cc rail_hil.cc modes.cc
  DEPS rths::hybrid rths::excitation rths::matlab rths::analysis rths::runtime rths::lablink rths::transfer_identification
       tomlplusplus::tomlplusplus
       nlohmann_json::nlohmann_json)
target_compile_definitions(rths_scenario PRIVATE RTHS_VERSION="${PROJECT_VERSION}")
rths_test(NAME scenario_test SOURCES test/table_reader_test.cc test/benchmark_validation_test.cc test/build_test.cc test/characterization_test.cc test/blade_config_test.cc test/blade_structure_config_test.cc test/blade_aero_config_test.cc test/rotor_stability_test.cc test/rotor_rtds_scenario_test.cc test/rail_hil_scenario_test.cc test/rail_composition_test.cc test/bmm_params_test.cc test/live_gains_scenario_test.cc test/rail_hil_live_test.cc test/failsafe_scenarios_test.cc test/rotor_critical_delay_test.cc test/rotor_crossing_check_test.cc test/kinds_test.cc DEPS rths::scenario rths_testing)
rths_test(NAME building_relief_rig_test SOURCES test/building_relief_rig_test.cc DEPS rths::scenario rths_testing)
