// The composition scenarios/rail_mr200kn_clipped_optimal_lehigh.toml: the seed-003 rail vehicle
// with the seed-002 200 kN tanh MR damper under clipped-optimal control through the Lehigh
// transfer system, validated against its direct-coupling run (docs/validation.md).
//
//   - the controller's accelerometer reads Eq. (19)'s carbody row under the force in its y;
//   - the achieved stroke of the Lehigh run is the target through the actuator model (lag +
//     fractional delay on a held command) and the Eq. (18) inverse, written here from their
//     definitions; its residual eps (relative rms interface error) sets the tolerance;
//   - the Lehigh run agrees with the direct-coupling run (no actuator, same controller and
//     damper) within twice that predicted interface error;
//   - clipped-optimal lowers the carbody acceleration rms against passive-off and passive-on.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>

#include "rths/actuators/first_order_delay_actuator.h"
#include "rths/core/error.h"
#include "rths/scenario/rail_hil.h"

namespace rths::scenario {
namespace rail_composition_test {

const std::string kScenario = std::string(RTHS_SOURCE_DIR) + "/scenarios/rail_mr200kn_clipped_optimal_lehigh.toml";

struct CompositionRun {
  nlohmann::json summary;
  std::vector<double> target, achieved;  // d_target, d (damper side)
};

CompositionRun RunWith(const std::vector<std::string>& overrides) {
  CompositionRun out;
  RunOptions o;
  o.recording = [&](const Recording& rec, const runtime::SignalFileInfo&) {
    auto t = rec.data(rec.Find("d_target")), d = rec.data(rec.Find("d"));
    out.target.assign(t.begin(), t.end());
    out.achieved.assign(d.begin(), d.end());
  };
  RunResult r = RunRailHil(LoadScenario(kScenario, overrides), o);
  EXPECT_EQ(r.exit_code, 0);
  out.summary = r.summary;
  return out;
}

double Rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// The compensated Lehigh interface written from its definitions, target d_{k+1} -> measured
// x_{k+1}: the Eq. (18) inverse gives the command c_k = alpha d_{k+1} − (alpha − 1) d_k, held
// over [t_k, t_k+1); the actuator's pure delay tau_d = (m + f) dt makes its input c_{k−m−1} for
// the first f dt of the step and c_{k−m} for the rest, and its lag tau integrates each piece
// exactly: x_{k+1} = e1 e2 x_k + e2 (1 − e1) c_{k−m−1} + (1 − e2) c_{k−m},
// e1 = exp(−f dt/tau), e2 = exp(−(1 − f) dt/tau) (actuators::LehighActuatorParams: tau + tau_d =
// (alpha − 1/2)/1024 s, seed 002 Eq. 17's low-frequency delay).
std::vector<double> CompensatedLehigh(const std::vector<double>& target, double dt, double alpha) {
  const auto p = actuators::LehighActuatorParams();
  const double steps = p.delay / dt;
  const int m = static_cast<int>(std::floor(steps));
  const double f = steps - m;
  const double e1 = std::exp(-f * dt / p.tau), e2 = std::exp(-(1 - f) * dt / p.tau);
  const auto n = static_cast<long>(target.size());
  std::vector<double> c(target.size(), 0.0), x(target.size(), 0.0);
  for (long k = 0; k + 1 < n; ++k) c[k] = alpha * target[k + 1] - (alpha - 1.0) * target[k];
  auto held = [&](long i) { return i >= 0 ? c[i] : 0.0; };
  for (long k = 0; k + 1 < n; ++k) x[k + 1] = e1 * e2 * x[k] + e2 * (1 - e1) * held(k - m - 1) + (1 - e2) * held(k - m);
  return x;
}

// Its response at one frequency (the same recursion in z), for the residual's size per band.
std::complex<double> CompensatedLehighAt(double f_hz, double dt, double alpha) {
  const auto p = actuators::LehighActuatorParams();
  const int m = static_cast<int>(std::floor(p.delay / dt));
  const double f = p.delay / dt - m;
  const double e1 = std::exp(-f * dt / p.tau), e2 = std::exp(-(1 - f) * dt / p.tau);
  const std::complex<double> z = std::polar(1.0, 2 * std::numbers::pi * f_hz * dt);
  return z * (e2 * (1 - e1) * std::pow(z, -m - 1) + (1 - e2) * std::pow(z, -m)) / (z - e1 * e2) *
         (alpha - (alpha - 1.0) / z);
}

double RmsFrom(const std::vector<double>& x, std::size_t i0) {
  double s = 0;
  for (std::size_t i = i0; i < x.size(); ++i) s += x[i] * x[i];
  return std::sqrt(s / static_cast<double>(x.size() - i0));
}

TEST(RailComposition, ControllerAccelerometerReadsTheForceInItsY) {
  const RailHilSetup c = ReadRailHil(LoadScenario(kScenario, {"duration_s=3", "settle_s=1",
                                                               "sensors.accelerometer_noise_m_s2=0"}));
  hybrid::HybridTest test(c.MakeParts().parts);
  test.Run();
  const Recording& rec = test.recording();
  auto ch = [&](const char* n) { return rec.data(rec.Find(n)); };
  const auto a_s = ch("a_c_sensed"), a = ch("a_c"), yc = ch("y_c"), yf = ch("y_f"), fm = ch("f_measured");
  const double mc = c.vehicle.carbody_mass, ks = c.vehicle.secondary_stiffness, s = c.scaling.force;
  double worst_sensed = 0, worst_held = 0, shift = 0, scale = 0;
  for (std::size_t i = 1; i < a_s.size(); ++i) {
    // Eq. (19): m_c a_c = −k_s (y_c − y_f) + F_sd, F_sd = −s F_m (hybrid/rail_substructure.h).
    const double now = (-ks * (yc[i] - yf[i]) - s * fm[i]) / mc;
    const double held = (-ks * (yc[i] - yf[i]) - s * fm[i - 1]) / mc;
    worst_sensed = std::max(worst_sensed, std::abs(a_s[i] - now));
    worst_held = std::max(worst_held, std::abs(a[i] - held));
    shift = std::max(shift, std::abs(a_s[i] - a[i]));
    scale = std::max(scale, std::abs(now));
  }
  std::printf("a_c: max |sensed - Eq.19(F_k)| %.3g, max |recorded - Eq.19(F_k-1)| %.3g, max one-step shift %.3g m/s^2 (peak %.3g)\n",
              worst_sensed, worst_held, shift, scale);
  EXPECT_LT(worst_sensed, 1e-9 * scale);
  EXPECT_LT(worst_held, 1e-9 * scale);
  EXPECT_GT(shift, 1e-4 * scale);  // the two conventions do differ
}

TEST(RailComposition, LehighRunAgreesWithDirectCouplingWithinItsResidual) {
  const CompositionRun lehigh = RunWith({}), direct = RunWith({"servo.model=none"});
  const auto& L = lehigh.summary;
  const auto& D = direct.summary;
  const double rate = L["rate_hz"].get<double>(), dt = 1.0 / rate;
  const auto i0 = static_cast<std::size_t>(std::llround(L["tracking"]["window_start_s"].get<double>() * rate));
  const double alpha = rate * L["composition"]["alpha_delay_ms"].get<double>() * 1e-3;
  // The achieved stroke is the compensated actuator's response to the run's target, exactly.
  const std::vector<double> x = CompensatedLehigh(lehigh.target, dt, alpha);
  ASSERT_EQ(x.size(), lehigh.achieved.size());
  double worst = 0, peak = 0;
  std::vector<double> err(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    worst = std::max(worst, std::abs(x[i] - lehigh.achieved[i]));
    peak = std::max(peak, std::abs(x[i]));
    err[i] = x[i] - lehigh.target[i];
  }
  EXPECT_LT(worst, 1e-12 * peak);
  // eps: the residual's relative rms interface error on this target (from the model above).
  const double eps = RmsFrom(err, i0) / RmsFrom(lehigh.target, i0);
  const auto& st = L["composition"]["stroke_tracking"];
  const double measured = st["rmse_mm"].get<double>() / st["target_rms_mm"].get<double>();
  std::printf("residual |H - 1| of the compensated Lehigh system: %.4f at 0.62 Hz, %.4f at 2 Hz, %.4f at 6.4 Hz\n",
              std::abs(CompensatedLehighAt(0.62, dt, alpha) - 1.0), std::abs(CompensatedLehighAt(2.0, dt, alpha) - 1.0),
              std::abs(CompensatedLehighAt(6.4, dt, alpha) - 1.0));
  auto num = [](const nlohmann::json& j, const char* a, const char* b) { return j[a][b].get<double>(); };
  const double da = Rel(num(L, "carbody", "acceleration_rms_m_s2"), num(D, "carbody", "acceleration_rms_m_s2"));
  const double df = Rel(num(L["composition"], "peaks", "damper_force_kN"), num(D["composition"], "peaks", "damper_force_kN"));
  const double dd = Rel(num(L["composition"], "peaks", "stroke_mm"), num(D["composition"], "peaks", "stroke_mm"));
  std::printf("interface: kappa %.6f, rms error / target rms %.4f measured, %.4f from the residual model\n",
              st["kappa"].get<double>(), measured, eps);
  std::printf("a_c rms %.5f (Lehigh) vs %.5f m/s^2 (direct): %.4f; peak force %.2f vs %.2f kN: %.4f; peak stroke %.3f vs %.3f mm: %.4f\n",
              num(L, "carbody", "acceleration_rms_m_s2"), num(D, "carbody", "acceleration_rms_m_s2"), da,
              num(L["composition"], "peaks", "damper_force_kN"), num(D["composition"], "peaks", "damper_force_kN"), df,
              num(L["composition"], "peaks", "stroke_mm"), num(D["composition"], "peaks", "stroke_mm"), dd);
  EXPECT_NEAR(measured, eps, 1e-9 * eps);
  EXPECT_GT(st["kappa"].get<double>(), 1.0 - 2.0 * eps * eps);
  // The direct-coupling run is this one with the interface error removed: a relative stroke
  // error eps perturbs the damper force by at most about eps (the tanh force grows at most
  // linearly with the stroke rate) and the vehicle and controller respond to it once more
  // around the loop: 2 eps.
  EXPECT_LT(da, 2.0 * eps);
  EXPECT_LT(df, 2.0 * eps);
  EXPECT_LT(dd, 2.0 * eps);
}

TEST(RailComposition, ClippedOptimalLowersCarbodyAccelerationAgainstPassive) {
  double a[3];
  const char* controls[3] = {"clipped_optimal", "passive_off", "passive_on"};
  for (int i = 0; i < 3; ++i)
    a[i] = RunWith({std::string("control=") + controls[i]}).summary["carbody"]["acceleration_rms_m_s2"].get<double>();
  std::printf("a_c rms: clipped-optimal %.4f, passive-off %.4f, passive-on %.4f m/s^2\n", a[0], a[1], a[2]);
  EXPECT_LT(a[0], a[1]);
  EXPECT_LT(a[0], a[2]);
}

TEST(RailComposition, BadCompositionKeysAreRejected) {
  auto error_of = [](const std::vector<std::string>& ov) {
    try {
      ReadRailHil(LoadScenario(kScenario, ov));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto has = [](const std::string& msg, std::initializer_list<const char*> parts) {
    EXPECT_FALSE(msg.empty());
    for (const char* p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg << " lacks " << p;
  };
  has(error_of({"control=\"lqr\""}), {"control", "lqr", "clipped_optimal", "skyhook"});
  has(error_of({"servo.tau_ms=5"}), {"servo.tau_ms", "Lehigh"});
  has(error_of({"servo.compensation=\"ats\""}), {"servo.compensation", "ats", "lehigh_inverse"});
  has(error_of({"clipped_optimal.design=\"missing.toml\""}), {"clipped_optimal.design", "missing.toml", "not found"});
  has(error_of({"vehicle.stroke_scale=0"}), {"vehicle.stroke_scale", "0"});
}

}  // namespace rail_composition_test
}  // namespace rths::scenario
