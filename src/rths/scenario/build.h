// rths scenario: turning a scenario into a ready-to-step hybrid test.
//
// The scenario reference (every key, its unit, default and allowed values) is docs/scenarios.md;
// this is the code that reads it. Every key is checked: unknown keys, wrong types, values out of
// range and missing files are ConfigErrors naming the file, the key and the value.
#pragma once

#include <string>
#include <vector>

#include "rths/hybrid/building_substructure.h"
#include "rths/hybrid/gamma_blend.h"
#include "rths/hybrid/hybrid_test.h"
#include "rths/hybrid/semi_active_chain.h"
#include "rths/scenario/scenario.h"
#include "rths/scenario/table_reader.h"

namespace rths::scenario {

// What the run reports about the test it built (summary.json "test" and "excitation").
struct TestInfo {
  std::string control;      // uncontrolled | passive_off | passive_on | clipped_optimal_* | odbd_*
  std::string setup;        // "sim" (direct coupling) or the name of a [lab.NAME] table
  std::string integrator;   // rk4 | exact_zoh | exact_foh | newmark | cr | kr_alpha
  std::string damper;       // damper model name, "" when none
  std::string actuator;     // "" for direct coupling
  std::string compensation; // "" for none
  double rate_hz = 0;
  double duration_s = 0;
  std::string excitation_source;  // "record" | "synthetic"
  std::string excitation_file;    // resolved path of the record ("" for synthetic)
  std::string excitation_description;
  double excitation_pga_g = 0;
  double excitation_dt_s = 0;     // the record's own sample interval
  std::string resample;
  // compensation = "first_order_inverse": the model (s + p)/g inverts, identified (seed 000
  // Step 2, with its R²) or given.
  bool identified = false;
  double identification_r_squared = 0, compensator_gain_1_s = 0, compensator_pole_1_s = 0;
  // The γ blend (top-level [gamma] and [numerical_damper]): "" when the force fed back is the
  // measured one.
  std::string numerical_damper;
  double gamma_start_s = 0, gamma_ramp_s = 0;
};

struct BuiltTest {
  hybrid::TestParts parts;
  TestInfo info;
  // Observers into `parts` (they stay valid when the parts move into a HybridTest): the
  // building substructure, and the controller of its semi-active chain (null: uncontrolled).
  hybrid::BuildingSubstructure* building = nullptr;
  control::Controller* controller = nullptr;
  hybrid::GammaBlend* blend = nullptr;  // the γ blend (null: none)
};

// The control names of seed 002 Table 1, in table order.
const std::vector<std::string>& ControlNames();

BuiltTest BuildTest(const Scenario& s);

// The specimen of the [damper] table `d` (every model of docs/scenarios.md); sets its model name
// and substep count.
std::unique_ptr<dampers::Damper> BuildDamper(const Scenario& s, TableReader d, std::string* model_name,
                                             int* substeps);

}  // namespace rths::scenario
