// The crossing dwell of scenario/rotor_rtds.h (MeasureCrossing, summary.json
// `compensator.measured_residual_delay_ms_at_crossing`) against closed forms and against the
// transfer system measured inside a tripped RTDS loop.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "rths/analysis/spectrum.h"
#include "rths/scenario/rotor_rtds.h"
#include "rths/scenario/rotor_stability.h"
#include "rths/scenario/scenario.h"

namespace rths::scenario {
namespace rotor_crossing_check_test {

const std::string kScenario =
    std::string(RTHS_SOURCE_DIR) + "/scenarios/rotor_lag_damper_rtds.toml";
constexpr double kTau = 1.0 / 169.3;    // the first_order_delay actuator's default time constant
const double kOmega = 2 * M_PI * 31.0;  // near the shipped scenario's predicted crossing (30.96 Hz)

// The first_order_delay actuator G = 1/(τ s + 1) without LVDT noise or quantization.
RotorRtdsSetup FirstOrderSetup(double rate_hz) {
  return ReadRotorRtds(LoadScenario(
      kScenario, {"actuator.model=\"first_order_delay\"", "identification.skip=true",
                  "compensation.gain_1_s=169.3", "compensation.pole_1_s=169.3", "lvdt.noise_mm=0",
                  "lvdt.bits=0", "rate_hz=" + std::to_string(rate_hz)}));
}

// Closed form of the sampled loop: the actuator's exact step x_k+1 = E x_k + (1 − E) u_k
// (E = e^{−dt/τ}), the command u_k = D(z) (v_t + a x_t)/b from the target at t_k+1, the added
// delay d = (m + f) dt interpolated, D = (1 − f) z^−m + f z^−m−1; x/z at ω, z = e^{iω dt}:
//   H = (1 − E) z D(z) (iω + a) / (b (z − E)).
// Its continuous limit (dt → 0) is (iω + a)/(b (τ iω + 1)) e^{−iωd}.
std::complex<double> SampledLoop(double a, double b, double d, double w, double dt) {
  const double e = std::exp(-dt / kTau);
  const std::complex<double> z = std::polar(1.0, w * dt);
  const double steps = d / dt;
  const int m = static_cast<int>(std::floor(steps));
  const double f = steps - m;
  const std::complex<double> del = (1.0 - f) * std::pow(z, -m) + f * std::pow(z, -m - 1);
  return (1.0 - e) * z * del * std::complex<double>(a, w) / (b * (z - e));
}

double DelayOf(std::complex<double> h, double w) { return -std::arg(h) / w; }

// Exact inverse (a = b = 1/τ): the continuous closed form is 0 + the added delay; the sampled
// loop leads it by the hold's ≈ dt/2. Tight against the sampled closed form at 1 kHz, and within
// 0.03 ms of the continuous one at 20 kHz (where dt/2 = 0.025 ms).
TEST(RotorCrossingCheck, ExactInverseGivesTheAddedDelay) {
  for (double d : {0.0, 2.0e-3, 2.5e-3}) {
    const auto c = FirstOrderSetup(1000.0);
    const auto r = MeasureCrossing(c, 169.3, 169.3, d, kOmega);
    ASSERT_TRUE(r.done);
    const auto h = SampledLoop(169.3, 169.3, d, kOmega, 1e-3);
    std::printf(
        "exact inverse, d = %.1f ms: measured %.5f ms gain %.5f; sampled closed form %.5f ms gain "
        "%.5f\n",
        d * 1e3, r.residual_delay_s * 1e3, r.gain_ratio, DelayOf(h, kOmega) * 1e3, std::abs(h));
    EXPECT_NEAR(r.residual_delay_s, DelayOf(h, kOmega), 2e-6);
    EXPECT_NEAR(r.gain_ratio, std::abs(h), 1e-3);
    EXPECT_NEAR(r.frequency_hz, 31.0, 1e-12);
    const auto fine = MeasureCrossing(FirstOrderSetup(20000.0), 169.3, 169.3, d, kOmega);
    EXPECT_NEAR(fine.residual_delay_s, d, 3e-5);
    EXPECT_NEAR(fine.gain_ratio, 1.0, 2e-3);
  }
}

// Mismatched inverse (s + a)/a on 1/(τ s + 1), a ≠ 1/τ: the continuous closed form is
// (atan(ω τ) − atan(ω/a))/ω, gain sqrt(1 + (ω/a)²)/sqrt(1 + (ωτ)²).
TEST(RotorCrossingCheck, MismatchedInverseGivesTheClosedForm) {
  for (double a : {100.0, 250.0, 400.0}) {
    const double closed = (std::atan(kOmega * kTau) - std::atan(kOmega / a)) / kOmega;
    const auto r = MeasureCrossing(FirstOrderSetup(1000.0), a, a, 0.0, kOmega);
    const auto h = SampledLoop(a, a, 0.0, kOmega, 1e-3);
    const auto fine = MeasureCrossing(FirstOrderSetup(20000.0), a, a, 0.0, kOmega);
    std::printf(
        "a = %.0f: measured %.5f ms (20 kHz %.5f ms); sampled closed form %.5f ms; continuous %.5f "
        "ms\n",
        a, r.residual_delay_s * 1e3, fine.residual_delay_s * 1e3, DelayOf(h, kOmega) * 1e3,
        closed * 1e3);
    EXPECT_NEAR(r.residual_delay_s, DelayOf(h, kOmega), 2e-6);
    EXPECT_NEAR(fine.residual_delay_s, closed, 3e-5);
    EXPECT_NEAR(fine.gain_ratio, std::hypot(1.0, kOmega / a) / std::hypot(1.0, kOmega * kTau),
                2e-3);
  }
}

// Through a run: summary.json carries the dwell at the summary's own predicted crossing, with
// LVDT noise and quantization (the scenario's), within the DFT's noise of the closed form, and
// the warning exactly when the measured residual delay reaches the predicted τc.
TEST(RotorCrossingCheck, SummaryReportsTheDwellAndWarnsAtTheCriticalDelay) {
  for (double d_ms : {1.0, 12.0}) {
    auto s = LoadScenario(
        kScenario, {"actuator.model=\"first_order_delay\"", "identification.skip=true",
                    "compensation.gain_1_s=250.0", "compensation.pole_1_s=250.0", "duration_s=0.2",
                    "compensation.extra_delay_ms=" + std::to_string(d_ms)});
    const auto j = RunScenario(s, RunOptions{}).summary;
    const auto& c = j["compensator"];
    const double w = j["stability_prediction"]["crossing_frequency_rad_s"].get<double>();
    const double tau_c = j["stability_prediction"]["critical_delay_s"].get<double>();
    const double expect = DelayOf(SampledLoop(250.0, 250.0, d_ms * 1e-3, w, 1e-3), w);
    const double measured = c["measured_residual_delay_ms_at_crossing"].get<double>() * 1e-3;
    std::printf(
        "d = %.0f ms: measured %.4f ms, closed form %.4f ms, model-based %.4f ms, tau_c %.3f ms\n",
        d_ms, measured * 1e3, expect * 1e3, c["residual_delay_ms_at_crossing"].get<double>(),
        tau_c * 1e3);
    EXPECT_NEAR(measured, expect, 2e-5);
    EXPECT_NEAR(c["measured_crossing_frequency_hz"].get<double>(), w / (2 * M_PI), 1e-9);
    EXPECT_EQ(c["crossing_check"].contains("warning"), measured >= tau_c);
    EXPECT_EQ(c["crossing_check"]["predicted_unstable"].get<bool>(), d_ms > tau_c * 1e3);
  }
}

// The dwell measures the transfer system the loop runs on: the EH101-class blade unforced, a
// linear specimen at the limiting slope c1 = 2.89e5 N s/m on the emulated rig, the identified
// inverse. The RTDS run trips (failsafe) and its recorded x against z at the instability
// frequency, over the last second, gives gain and delay; the dwell at that frequency (at the
// run's own peak |z| there) gives the same within 10 % and 0.5 ms.
TEST(RotorCrossingCheck, DwellMatchesTheTransferSystemInsideATrippedLoop) {
  const std::string blade =
      (std::filesystem::temp_directory_path() / "rths_crossing_unforced.toml").string();
  {
    std::ifstream in(std::string(RTHS_SOURCE_DIR) + "/data/rotor/blade_eh101_class.toml");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string t = ss.str();
    const auto at = t.find("[0.0, 381.32]");
    ASSERT_NE(at, std::string::npos);
    t.replace(at, 13, "[0.0, 0.0]");  // the 1/rev forcing off: the loop runs on noise alone
    std::ofstream(blade) << t;
  }
  auto s = LoadScenario(
      kScenario,
      {"blade.file=\"" + blade + "\"", "damper.model=\"linear_viscous\"",
       "damper.c_N_s_per_m=289000", "numerical_damper.model=\"linear_viscous\"",
       "numerical_damper.c_N_s_per_m=289000", "identification.duration_s=20", "duration_s=14"});
  auto setup = ReadRotorRtds(s);
  const auto id = IdentifyRig(setup);
  hybrid::HybridTest test(setup.MakeParts(id.model.pole, id.model.gain).parts);
  test.Run();
  const auto& rec = test.recording();
  const std::string why(test.stop().reason);
  ASSERT_EQ(why.rfind("failsafe:", 0), 0u) << why;
  const double dt = test.parts().time.dt();
  const auto n = static_cast<std::size_t>(std::llround(1.0 / dt));
  const std::size_t end = static_cast<std::size_t>(test.stop().tick) + 1;
  ASSERT_GT(end, n);
  auto tail = [&](const char* name) {
    auto d = rec.data(rec.Find(name)).subspan(end - n, n);
    std::vector<double> v(d.begin(), d.end());
    double m = 0;
    for (double e : v) m += e / v.size();
    for (double& e : v) e -= m;
    return v;
  };
  const auto z = tail("z"), x = tail("x");
  const auto spec = analysis::AmplitudeSpectrum(z, dt);
  const double f = analysis::PeakInBand(spec, 5.0, 0.45 / dt).frequency_hz;
  const auto zf = analysis::DftBin(z, dt, f), xf = analysis::DftBin(x, dt, f);
  const double loop_delay = -std::arg(xf / zf) / (2 * M_PI * f), loop_gain = std::abs(xf / zf);
  setup.crossing_amplitude_m = std::abs(zf);
  const auto dwell = MeasureCrossing(setup, id.model.pole, id.model.gain, 0.0, 2 * M_PI * f);
  const auto pred = PredictRotorStability(s, /*verify=*/false);
  const auto at_crossing = MeasureCrossing(ReadRotorRtds(s), id.model.pole, id.model.gain, 0.0,
                                           pred.crossing_frequency_rad_s);
  std::printf(
      "linear c1 on the rig (%.1f/(s + %.1f)): %s at %.2f s; in the loop at %.2f Hz (|z| %.3f mm): "
      "%.3f ms, "
      "gain %.3f; dwell there: %.3f ms, gain %.3f; default dwell at the crossing %.2f Hz: %.3f ms, "
      "gain %.3f (tau_c %.3f ms)\n",
      id.model.gain, id.model.pole, why.c_str(), test.stop().time_s, f, std::abs(zf) * 1e3,
      loop_delay * 1e3, loop_gain, dwell.residual_delay_s * 1e3, dwell.gain_ratio,
      at_crossing.frequency_hz, at_crossing.residual_delay_s * 1e3, at_crossing.gain_ratio,
      pred.critical_delay_s * 1e3);
  EXPECT_NEAR(dwell.residual_delay_s, loop_delay, 0.5e-3);
  EXPECT_NEAR(dwell.gain_ratio, loop_gain, 0.1 * loop_gain);
}

}  // namespace rotor_crossing_check_test
}  // namespace rths::scenario
