// calibrate_bmm_fig9 — the BMM of seed 003 with its τ1(I) cubic scaled so that the simulated
// steady force at the Fig. 9 operating point (0.4 A, 0.01 m/s triangular motion, 10 mm, 45 °C)
// is the seed's ≈ 500 N (identification/bmm_calibration.h). Writes a BMM parameter file
// (scenario/damper_params.h) that scenarios select with damper.parameters = "<file>".
//   calibrate_bmm_fig9 [--out data/dampers/bmm_seed003_fig9.toml] [--target 500] [--current 0.4]
//                      [--velocity 0.01] [--amplitude 0.01] [--max-evaluations 40] [--tolerance 0.01]
// Exit status: 0 written, 1 the target is not reached within the scale range or the budget
// (nothing written), 2 bad input.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <iostream>

#include "rths/core/error.h"
#include "rths/identification/bmm_calibration.h"
#include "rths/scenario/damper_params.h"

int main(int argc, char** argv) {
  using namespace rths;
  CLI::App app{"Calibrate the scale of the seed-003 BMM's tau1(I) cubic to the Fig. 9 force level"};
  identification::Fig9OperatingPoint op;
  identification::YieldScaleCalibrationOptions o;
  std::string out = "data/dampers/bmm_seed003_fig9.toml";
  app.add_option("--out", out, "Parameter file to write")->capture_default_str();
  app.add_option("--target", op.target_force_N, "Steady force to reach, N (seed 003 Fig. 9: about 500)")
      ->capture_default_str();
  app.add_option("--current", op.current_A, "Coil current, A")->capture_default_str();
  app.add_option("--velocity", op.velocity_m_s, "Triangular-motion speed, m/s")->capture_default_str();
  app.add_option("--amplitude", op.amplitude_m, "Triangular-motion amplitude, m")->capture_default_str();
  app.add_option("--max-evaluations", o.max_evaluations, "Simulations allowed")->capture_default_str();
  app.add_option("--tolerance", o.force_tolerance_N, "Force tolerance, N")->capture_default_str();
  app.add_option("--max-scale", o.max_scale, "Largest tau1 scale tried")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const dampers::BmmParams base = dampers::Seed003BmmParams();
    const auto r = identification::CalibrateYieldStressScale(base, op, o);
    for (const auto& [s, f] : r.history) std::fprintf(stderr, "  scale %10.6f  steady force %9.3f N\n", s, f);
    const auto& p = r.params;
    std::printf("tau1 scale %.6f (%d simulations): steady force %.3f N (mean |F|; outward %.3f N, inward %.3f N), "
                "target %.1f N\n",
                r.scale, r.evaluations, r.force.mean_abs_N, r.force.up_N, r.force.down_N, op.target_force_N);
    std::printf("tau1 at 0.4 A: %.0f Pa (documented %.1f Pa); at 1 A: %.0f Pa (documented %.1f Pa)\n",
                p.YieldStressAt(0.4), base.YieldStressAt(0.4), p.YieldStressAt(1.0), base.YieldStressAt(1.0));
    if (!r.bracketed || !r.converged) {
      std::fprintf(stderr,
                   "calibrate_bmm_fig9: a single tau1 scale in [%g, %g] does not give %.1f N within %.3g N "
                   "(best %.3f N at scale %g after %d simulations); nothing written\n",
                   o.initial_scale, o.max_scale, op.target_force_N, o.force_tolerance_N, r.force.mean_abs_N,
                   r.scale, r.evaluations);
      return 1;
    }
    scenario::BmmCalibrationRecord rec;
    rec.method = "calibrate_bmm_fig9: tau1 cubic scaled (shape kept) so the simulated mean |F| over the "
                 "constant-velocity parts of the triangular motion equals the target (Illinois regula falsi)";
    rec.yield_stress_scale = r.scale;
    rec.target_steady_force_N = op.target_force_N;
    rec.steady_force_N = r.force.mean_abs_N;
    rec.steady_force_up_N = r.force.up_N;
    rec.steady_force_down_N = r.force.down_N;
    rec.current_A = op.current_A;
    rec.velocity_m_s = op.velocity_m_s;
    rec.amplitude_m = op.amplitude_m;
    rec.temperature_C = base.temperature_C;
    rec.evaluations = r.evaluations;
    const auto doc = identification::SimulateTriangularSteadyForce(base, op);
    const std::string description = fmt::format(
        "Seed-003 BMM calibrated to the Fig. 9 force level for the HIL emulation: Table 1 and the identified "
        "averages of Seed003BmmParams, with the tau1(I) cubic x {:.6f} so that 0.4 A under the 0.01 m/s "
        "triangular motion gives {:.1f} N mean |F| (by construction; the documented set's {:.1f} N mean |F| / "
        "{:.1f} N outward stays the validation figure). Written by calibrate_bmm_fig9 --target {} --current {} "
        "--velocity {} --amplitude {}.",
        r.scale, r.force.mean_abs_N, doc.mean_abs_N, doc.up_N, op.target_force_N, op.current_A, op.velocity_m_s, op.amplitude_m);
    scenario::WriteBmmParams(out, p, description, rec);
    // Read back: the file must give the same parameters.
    const dampers::BmmParams back = scenario::ReadBmmParams(out);
    if (back.yield_stress_cubic != p.yield_stress_cubic) {
      std::fprintf(stderr, "calibrate_bmm_fig9: %s does not read back the written cubic\n", out.c_str());
      return 1;
    }
    std::printf("wrote %s\n", out.c_str());
  } catch (const ConfigError& e) {
    std::cerr << "calibrate_bmm_fig9: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
