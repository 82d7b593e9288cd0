#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "rths/actuators/inertia_compensation.h"
#include "rths/actuators/performance_envelope.h"
#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::actuators {
namespace envelope_inertia_test {

constexpr double kPi = std::numbers::pi;

TEST(PerformanceEnvelope, UtilizationIsOneOnTheBoundary) {
  const PerformanceEnvelope e;  // 50 kN, 500 mm/s
  EXPECT_DOUBLE_EQ(e.Utilization(0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(e.Utilization(50e3, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(e.Utilization(-50e3, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(e.Utilization(0.0, -0.5), 1.0);
  for (double f : {-45e3, -20e3, 0.0, 10e3, 37.5e3}) {
    EXPECT_NEAR(e.Utilization(f, e.MaxVelocity(f)), 1.0, 1e-14);
    EXPECT_NEAR(e.Utilization(f, -e.MaxVelocity(f)), 1.0, 1e-14);
    EXPECT_LT(e.Utilization(f, 0.99 * e.MaxVelocity(f)), 1.0);
    EXPECT_GT(e.Utilization(f, 1.01 * e.MaxVelocity(f)), 1.0);
  }
  // The seed's operating point, 15 kN at 350 mm/s: 0.3 + 0.49 = 0.79, just past the 75 % rule.
  EXPECT_NEAR(e.Utilization(15e3, 0.35), 0.79, 1e-12);
  EXPECT_TRUE(e.Exceeds(15e3, 0.35));
  EXPECT_FALSE(e.Exceeds(10e3, 0.25));
}

TEST(PerformanceEnvelope, MonitorStatistics) {
  EnvelopeMonitor m(PerformanceEnvelope{50e3, 0.5, 0.75});
  m.Add(0.0, 0.0);
  m.Add(25e3, 0.0);    // 0.5
  m.Add(40e3, 0.25);   // 0.8 + 0.25 = 1.05
  m.Add(10e3, 0.4);    // 0.2 + 0.64 = 0.84
  EXPECT_EQ(m.samples(), 4);
  EXPECT_NEAR(m.peak(), 1.05, 1e-12);
  EXPECT_EQ(m.peak_index(), 2);
  EXPECT_NEAR(m.fraction_above_limit(), 0.5, 1e-15);
  EXPECT_NEAR(m.mean(), (0 + 0.5 + 1.05 + 0.84) / 4, 1e-12);
  m.Reset();
  EXPECT_EQ(m.samples(), 0);
}

// Known piston motion: a 3.5 Hz, 20 mm sine (a = -A w^2 sin, 9.7 m/s^2 peak), damper force
// 15 kN sin(w t + 0.3), yoke 6 kg.
struct Run {
  double err_std = 0, err_max = 0;
};
Run Drive(InertiaCompensatedLoadCell& lc, int n = 20000, double dt = 1e-3) {
  const double w = 2 * kPi * 3.5, amp = 0.02;
  double s = 0, s2 = 0, emax = 0;
  lc.Reset();
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const double a = -amp * w * w * std::sin(w * t);
    const double f = 15e3 * std::sin(w * t + 0.3);
    const double e = lc.Measure(f, a) - f;
    s += e;
    s2 += e * e;
    emax = std::max(emax, std::abs(e));
  }
  return {std::sqrt(s2 / n - (s / n) * (s / n)), emax};
}

TEST(InertiaCompensatedLoadCell, CompensatedReadingIsTheDamperForceToTheNoiseLevel) {
  InertiaCompensationParams p;
  p.yoke_mass = 6.0;
  p.k_lc = 6.0;
  // Noise-free: Eq. (16) exactly; without compensation the error is m_yoke a (58 N peak).
  {
    InertiaCompensatedLoadCell lc(p);
    EXPECT_LT(Drive(lc).err_max, 1e-11);
    lc.set_compensation(false);
    const double w = 2 * kPi * 3.5;
    EXPECT_NEAR(Drive(lc).err_max, 6.0 * 0.02 * w * w, 1e-3);
  }
  // With sensor noise: std(F_cell - F_damper) = sqrt((k_lc sigma_a)^2 + sigma_F^2).
  p.force_sensor.noise_sigma = 5.0;     // N
  p.accelerometer.noise_sigma = 0.5;    // m/s^2
  InertiaCompensatedLoadCell lc(p);
  const double predicted = std::hypot(6.0 * 0.5, 5.0);
  const double measured = Drive(lc).err_std;
  std::printf("compensated load cell: error std %.3f N, predicted %.3f N\n", measured, predicted);
  EXPECT_NEAR(measured / predicted, 1.0, 0.03);  // 20000 samples: ~0.5 % std error
}

TEST(InertiaCompensatedLoadCell, AutoTuneRecoversTheYokeMass) {
  InertiaCompensationParams p;
  p.yoke_mass = 6.0;
  p.k_lc = 0.0;
  p.force_sensor.noise_sigma = 2.0;
  p.accelerometer.noise_sigma = 0.05;
  InertiaCompensatedLoadCell lc(p);
  // Specimen-free run: a 20 Hz, 2 mm sine, 2 s at 1 kHz (peak 32 m/s^2).
  std::vector<double> a;
  const double w = 2 * kPi * 20.0;
  for (int k = 0; k < 2000; ++k) a.push_back(-0.002 * w * w * std::sin(w * k * 1e-3));
  const double k = lc.AutoTune(a);
  std::printf("auto-tuned k_lc = %.5f kg (yoke 6 kg)\n", k);
  // Standard error of the slope sigma_F / sqrt(S_a) = 2 / sqrt(2000 * 505) = 2.8e-3 kg; the
  // errors-in-variables bias is 6 * 0.05^2 / 505 = 3e-5 kg.
  EXPECT_NEAR(k, 6.0, 0.012);
  EXPECT_EQ(lc.compensation_factor(), k);
  // After tuning the reading is the damper force to the noise level.
  lc.set_compensation(true);
  EXPECT_LT(Drive(lc).err_std, 1.1 * std::hypot(k * 0.05, 2.0));
  InertiaCompensatedLoadCell quiet(InertiaCompensationParams{});
  EXPECT_THROW(quiet.AutoTune(std::vector<double>(10, 0.0)), ConfigError);
  EXPECT_THROW(quiet.AutoTune({}), ConfigError);
}

TEST(InertiaCompensatedLoadCell, RejectsBadParamsAndAllocatesNothing) {
  InertiaCompensationParams p;
  p.yoke_mass = -1.0;
  EXPECT_THROW(InertiaCompensatedLoadCell{p}, ConfigError);
  p = {};
  p.accelerometer.noise_sigma = -1;
  EXPECT_THROW(InertiaCompensatedLoadCell{p}, ConfigError);
  p = {};
  p.force_sensor = {1.0, 16, 1e5, 3};
  p.accelerometer.noise_sigma = 0.1;
  InertiaCompensatedLoadCell lc(p);
  EnvelopeMonitor m;
  double sum = 0;
  rths::testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) sum += lc.Measure(1e3 * k, 0.1 * k) + m.Add(1e3 * k, 1e-4 * k);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace envelope_inertia_test
}  // namespace rths::actuators
