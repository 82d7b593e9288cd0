#include "rths/scenario/rig_config.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "rths/core/time.h"
#include "rths/core/units.h"

namespace rths::scenario {

using units::kKN;
using units::kMm;

RigConfig ReadRigParams(TableReader& act, double stroke_m, double force_N, double velocity_mps) {
  RigConfig out;
  for (const char* k : {"valve_flow_lpm", "supply_bar", "area_cm2"}) act.Accept(k);  // read when present
  auto& g = out.params;
  g = actuators::InstronRigParams();
  g.SetRating(force_N, velocity_mps);
  g.stroke_m = stroke_m;
  g.p_gain_db = act.Number("p_db", g.p_gain_db, -100.0, 200.0);
  g.i_gain_per_s = act.Number("i_per_s", g.i_gain_per_s, 0.0, 1e4);
  g.d_time_s = act.Number("d_ms", g.d_time_s * 1e3, 0.0, 1e3) * 1e-3;
  g.full_scale_m = act.Number("full_scale_mm", g.full_scale_m / kMm, 1e-3, 1e5) * kMm;
  g.valves = static_cast<int>(act.Integer("valves", g.valves, 1, 16));
  if (act.Has("valve_flow_lpm")) g.valve_flow_m3s = act.Number("valve_flow_lpm", 0.0, 1e-6, 1e6) / 6e4;
  g.valve_time_constant_s = act.Number("valve_time_constant_ms", g.valve_time_constant_s * 1e3, 1e-3, 1e3) * 1e-3;
  if (act.Has("supply_bar")) {
    g.supply_pressure_pa = act.Number("supply_bar", 0.0, 1e-3, 1e4) * 1e5;
    g.SetRating(force_N, velocity_mps);  // the rating keeps A P_s and Q_max / A
  }
  g.leakage_m3_per_s_pa = act.Number("leakage_m3_per_s_pa", g.leakage_m3_per_s_pa, 0.0, 1e-6);
  if (act.Has("area_cm2")) g.area_m2 = act.Number("area_cm2", 0.0, 1e-3, 1e5) * 1e-4;
  g.oil_volume_m3 = act.Number("oil_volume_l", g.oil_volume_m3 * 1e3, 1e-3, 1e4) * 1e-3;
  g.bulk_modulus_pa = act.Number("bulk_modulus_MPa", g.bulk_modulus_pa * 1e-6, 1.0, 1e5) * 1e6;
  g.piston_mass_kg = act.Number("piston_mass_kg", g.piston_mass_kg, 1e-3, 1e5);
  g.yoke_mass_kg = act.Number("yoke_mass_kg", g.yoke_mass_kg, 0.0, 1e5);
  g.viscous_friction = act.Number("viscous_friction_N_s_per_m", g.viscous_friction, 0.0, 1e9);
  g.coulomb_friction_n = act.Number("coulomb_friction_N", g.coulomb_friction_n, 0.0, 1e7);
  g.breakaway_friction_n = act.Number("breakaway_friction_N", g.breakaway_friction_n, 0.0, 1e7);
  g.stribeck_velocity = act.Number("stribeck_velocity_mm_s", g.stribeck_velocity / kMm, 1e-6, 1e5) * kMm;
  g.specimen_damping = act.Number("specimen_damping_N_s_per_m", g.specimen_damping, 0.0, 1e10);
  g.max_substep = act.Number("max_substep_s", g.max_substep, 1e-7, 1e-2);
  out.cosimulate = act.Bool("cosimulate_specimen", true);
  return out;
}

identification::SineSweepSpec RigSweep::Spec() const {
  identification::SineSweepSpec spec;
  spec.f0_hz = f0_hz;
  spec.f1_hz = f1_hz;
  spec.duration_s = duration_s;
  spec.amplitude_m = amplitude_m;
  spec.taper_s = std::min(1.0, 0.1 * spec.duration_s);
  return spec;
}

RigSweep ReadRigSweep(TableReader& id, double rate_hz) {
  RigSweep w;
  w.skip = id.Bool("skip", false);
  w.f0_hz = id.Number("f0_hz", 0.0, 0.0, 1e3);
  w.f1_hz = id.Number("f1_hz", 10.0, 1e-3, 1e3);
  if (w.f1_hz <= w.f0_hz) id.Fail("f1_hz", fmt::format("must exceed f0_hz = {}", w.f0_hz));
  if (w.f1_hz >= 0.5 * rate_hz) id.Fail("f1_hz", fmt::format("must be below the Nyquist frequency {} Hz", 0.5 * rate_hz));
  w.duration_s = id.Number("duration_s", 60.0, 1.0, 3600.0);
  w.amplitude_m = id.Number("amplitude_mm", 5.0, 1e-3, 1e3) * kMm;
  return w;
}

identification::FirstOrderFit IdentifyOnRig(const RigSweep& sweep, actuators::Actuator& actuator,
                                            dampers::Damper* specimen, actuators::DisplacementSensor* lvdt,
                                            double rate_hz, const std::string& file, const std::string& prefix) {
  const identification::SineSweepSpec spec = sweep.Spec();
  const TimeBase tb(rate_hz);
  spec.Validate(file, prefix, tb.dt());
  return identification::IdentifyTransferSystem(actuator, specimen, lvdt, spec, tb.dt());
}

hybrid::GammaRamp ReadGammaRamp(TableReader gm, const hybrid::GammaRamp& defaults) {
  hybrid::GammaRamp g;
  g.start_s = gm.Number("start_s", defaults.start_s, 0.0, 1e6);
  g.ramp_s = gm.Number("ramp_s", defaults.ramp_s, 0.0, 1e6);
  gm.CheckUnknown();
  return g;
}

void DeclareLiveGamma(hybrid::GammaBlend& blend, runtime::ParameterRegistry& params) {
  blend.SetOverride(params.Add("gamma", "1",
                               "γ of the blend F_fb = (1 − γ) F_num + γ F_meas; null follows the scenario's γ-ramp",
                               std::nan(""), 0.0, 1.0, /*allow_nan=*/true));
}

}  // namespace rths::scenario
