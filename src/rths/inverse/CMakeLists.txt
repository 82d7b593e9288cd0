# Inverse damper models (seed 003): look-up table and TF-BPNN, their training and model files.
rths_library(NAME inverse
  SOURCES lookup_table.cc mlp.cc tf_bpnn.cc model_file.cc
  DEPS rths::core rths::dampers rths::compensation Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json)
# GCC 12 reports a use-after-free inside Eigen's aligned_free (a false positive of the inlined
# resize-then-free in MeanSquaredError); silenced for this file only so real ones stay visible.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
  set_source_files_properties(mlp.cc PROPERTIES COMPILE_OPTIONS -Wno-use-after-free)
endif()

# Building the models from a specimen file (training.h), shared by train_tf_bpnn and the Python
# module. It links scenario for the [damper] table, so it is not part of rths_inverse (scenario
# is defined later; target names resolve at generate time).
add_library(rths_inverse_training STATIC training.cc)
target_include_directories(rths_inverse_training PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rths_inverse_training PUBLIC rths_inverse rths_scenario fmt::fmt)
add_library(rths::inverse_training ALIAS rths_inverse_training)

# train_tf_bpnn: builds data/inverse/*.json from an emulated specimen.
add_executable(train_tf_bpnn train_tf_bpnn_main.cc)
rths_program_build_settings(train_tf_bpnn)
target_link_libraries(train_tf_bpnn PRIVATE rths_inverse_training CLI11::CLI11)

rths_test(NAME inverse_test
  SOURCES test/lookup_table_test.cc test/mlp_test.cc test/tf_bpnn_test.cc test/model_file_test.cc
  DEPS rths::inverse rths_scenario rths_testing)
if(RTHS_BUILD_TESTS)
  # The program on a small budget (writes into the build tree).
  add_test(NAME train_tf_bpnn_small_budget
    COMMAND train_tf_bpnn --specimen ${PROJECT_SOURCE_DIR}/data/inverse/specimen_seed003_tanh.toml
            --out-dir ${PROJECT_BINARY_DIR}/inverse_small --epochs 2 --rows 200 --table-speeds 0.01,0.05
            --table-currents 0,0.5,1)
  # The same on the Fig. 9-calibrated BMM with the 10 mm minimum characterization stroke.
  add_test(NAME train_tf_bpnn_bmm_fig9_small_budget
    COMMAND train_tf_bpnn --specimen ${PROJECT_SOURCE_DIR}/data/inverse/specimen_bmm_fig9_45C.toml
            --out-dir ${PROJECT_BINARY_DIR}/inverse_small_fig9 --epochs 2 --rows 200 --table-speeds 0.005,0.05
            --table-currents 0,0.5,1 --table-min-amplitude 0.01)
  # The recipe of the committed tf_bpnn_bmm_fig9_45C.json (docs/dampers.md) on 40 epochs and 20
  # secondary neurons (about 2 s): the primary test MSE must stay within 4x seed 003 Table 4's
  # 0.0011 A^2 (measured 0.0023; the seed's recipe on this budget gives 0.0168 and fails).
  add_test(NAME train_tf_bpnn_bmm_fig9_recipe
    COMMAND train_tf_bpnn --specimen ${PROJECT_SOURCE_DIR}/data/inverse/specimen_bmm_fig9_45C.toml
            --out-dir ${PROJECT_BINARY_DIR}/inverse_recipe_fig9 --epochs 40 --secondary-hidden 20
            --table-speeds 0.005,0.05 --table-currents 0,0.5,1 --table-min-amplitude 0.01
            --force-follows-h --amplitudes-mm 2.5,3,5,7.5,10,12.5,15,20,25,30 --min-amplitude-mm 10
            --skip-after-reversal-mm 2 --secondary-velocity --max-primary-test-mse 0.0044)
endif()
