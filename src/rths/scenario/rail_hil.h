// rths scenario: the rail-vehicle MR-damper hardware-in-the-loop test of seed 003 Sec. 4
// ("Test for inverse MR damper model", Eq. 19–21, Table 5), `kind = "rail_hil"` — every key is
// documented in docs/scenarios.md; the loop is hybrid/hybrid_test.h with the vehicle as its
// substructure (hybrid/rail_substructure.h) and the skyhook chain (hybrid/semi_active_chain.h).
//
// A run: the track input (a 1.5–2 Hz, 4 mm linear sweep as in the seed, or the FRA class-5
// alignment irregularity of excitation/track_irregularity.h) drives the half-vehicle model; the
// emulated servo motor (first-order lag + pure delay, REPRESENTATIVE: τ = 5 ms, 2 ms delay, not
// given by the seed) imposes the secondary-suspension stroke on the specimen (default the BMM of
// dampers/bmm_damper.h at `temperature_C`); skyhook (Eq. 20) through the chosen inverse model
// (`inverse` = "lookup" | "tf_bpnn", loaded from a model file) and the fuzzy PI current loop sets
// the coil current. summary.json `tracking`: κ of Eq. (21) and the RMSE of F_m − F_d (N,
// damper side, before the ×6) from `settle_s` on; `carbody`: RMS of the true and estimated
// velocity and of the acceleration.
//
// Compositions (docs/scenarios.md, "rail_hil"): `control` chooses the semi-active chain — seed
// 003's skyhook chain (default) or a ControllerChain around the rail clipped-optimal LQG of
// control/rail_clipped_optimal.h (its design numbers from a data file) or a passive current;
// `vehicle.stroke_scale` is the interface's displacement scale; `servo.model = "lehigh"` is the
// Lehigh transfer system of seed 002 (actuators::LehighActuatorParams) with its inverse
// compensation (`servo.compensation`); any [damper] model of BuildDamper is the specimen.
//
// RunRailHilTable: `rths table` for this kind (its entry in scenario/kinds.cc): one row per
// variant with κ and RMSE, laid out as seed 003 Table 5 when `temperature_C` and `inverse` are
// varied (rows temperature, columns inverse model).
#pragma once

#include <string>
#include <vector>

#include "rths/excitation/track_irregularity.h"
#include "rths/control/fuzzy_pi_current.h"
#include "rths/control/rail_clipped_optimal.h"
#include "rths/control/skyhook.h"
#include "rths/dampers/coil.h"
#include "rths/hybrid/hybrid_test.h"
#include "rths/hybrid/rail_substructure.h"
#include "rths/hybrid/rail_tracking.h"
#include "rths/hybrid/semi_active_chain.h"
#include "rths/structures/rail_vehicle.h"
#include "rths/scenario/modes.h"
#include "rths/scenario/run.h"
#include "rths/scenario/table.h"

namespace rths::scenario {

bool IsRailHil(const Scenario& s);

struct RailHilSetup {
  Scenario scenario;
  double rate_hz = 1000.0, duration_s = 30.0, settle_s = 2.0;
  std::string inverse;          // "lookup" | "tf_bpnn"
  std::string inverse_file;     // resolved path of the chosen model file
  double temperature_C = 45.0;  // specimen (BMM) fluid temperature
  std::string specimen_model;
  std::string specimen_parameters;  // damper.parameters (bmm: "seed003_documented" or a file)
  int specimen_substeps = 1;
  // track
  std::string track_input = "sweep";  // "sweep" | "fra"
  double sweep_f0_hz = 1.5, sweep_f1_hz = 2.0, sweep_amplitude_m = 4e-3;
  excitation::TrackIrregularitySpec fra;
  structures::RailVehicleParams vehicle;
  control::SkyhookParams skyhook;
  // The semi-active chain: "skyhook" (seed 003) | "clipped_optimal" (control/rail_clipped_optimal.h)
  // | "passive_off" | "passive_on" (a constant current, ControllerChain).
  std::string control = "skyhook";
  std::string clipped_design_file;  // [clipped_optimal] design: resolved path of the LQG data file
  control::RailLqgSpec lqg;         // its [lqg] weights and noise; vehicle, force scale, dt: this test's
  double max_current_A = 2.5;       // clipped-optimal i_max and the passive_on current
  std::string servo_model = "first_order_delay";  // | "lehigh" | "none"
  double servo_tau_s = 5e-3, servo_delay_s = 2e-3;
  std::string compensation = "none";  // | "lehigh_inverse" (with an actuator)
  double alpha_delay_s = 29.0 / 1024.0;  // Lehigh inverse compensation's delay constant (seed 002 Eq. 17)
  double load_cell_noise_N = 1.0, accelerometer_noise_m_s2 = 0.005;
  std::uint64_t noise_seed = 1;
  control::FuzzyPiCurrentParams current_controller;
  dampers::CoilParams coil;
  hybrid::FailsafeConfig failsafe;
  // vehicle.force_scale: the ×6, vehicle per damper force; vehicle.stroke_scale: damper stroke per
  // vehicle stroke (seed 003: 1, the servo imposes the stroke 1:1).
  hybrid::InterfaceScaling scaling{1.0, 6.0};
  // True when the test uses a part seed 003 does not have (its summary then gets a
  // `composition` block; the seed-003 summaries keep their keys).
  bool composed() const {
    return control != "skyhook" || servo_model == "lehigh" || compensation != "none" || scaling.displacement != 1.0;
  }

  // A fresh test (loads the model file, builds the specimen): the loop's parts, with observers
  // into them (valid while the parts live, also inside a HybridTest).
  struct Built {
    hybrid::TestParts parts;
    control::Skyhook* skyhook = nullptr;
    const inverse::InverseModel* inverse = nullptr;  // null unless control = "skyhook"
    control::Controller* controller = nullptr;         // null when control = "skyhook"
  };
  Built MakeParts() const;
};

RailHilSetup ReadRailHil(const Scenario& s);
RunResult RunRailHil(const Scenario& s, const RunOptions& o);
// `rths lab` for this kind (Kind::lab_rig): the emulated servo, specimen and load cell.
LabRig RailHilLabRig(const Scenario& s);

TableResult RunRailHilTable(const std::string& path, const std::vector<Vary>& varies,
                            const std::vector<std::string>& common_overrides, const TableOptions& o);

}  // namespace rths::scenario
