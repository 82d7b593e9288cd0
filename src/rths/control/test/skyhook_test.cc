#include "rths/control/skyhook.h"

#include <gtest/gtest.h>

#include <atomic>

#include <cmath>
#include <complex>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::control {
namespace skyhook_test {

constexpr double kDt = 1e-3;

// v(t) = V sin(ω t) (a = V ω cos ω t): after the transient the estimate is the analytic steady
// state |H| V sin(ω t + arg H), and above the corner it follows v itself.
TEST(Skyhook, VelocityEstimateFollowsTrueVelocityAboveTheCorner) {
  for (int order : {1, 2}) {
    SkyhookParams p;
    p.highpass_order = order;
    p.highpass_hz = 0.05;
    Skyhook sky(p, kDt);
    for (double f : {0.62, 1.5, 2.0}) {
      sky.Reset();
      const double w = 2 * M_PI * f, V = 0.05;
      const std::complex<double> H = sky.VelocityResponse(f);
      double max_model = 0.0, max_true = 0.0;
      for (int k = 0; k <= 200000; ++k) {  // 200 s: 63 corner time constants
        const double t = k * kDt;
        sky.Update(V * w * std::cos(w * t));
        if (t < 150.0) continue;
        const double v_ss = std::abs(H) * V * std::sin(w * t + std::arg(H));
        max_model = std::max(max_model, std::abs(sky.velocity_estimate() - v_ss));
        max_true = std::max(max_true, std::abs(sky.velocity_estimate() - V * std::sin(w * t)));
      }
      // FOH integration of a sampled cosine: error O((ω dt)²) of the amplitude.
      EXPECT_LT(max_model / V, 2e-5) << "order " << order << " f " << f;
      // Tracking error of the true velocity: the phase lead ~ (√2 or 1) f_c/f rad.
      const double lead = (order == 2 ? std::sqrt(2.0) : 1.0) * p.highpass_hz / f;
      EXPECT_LT(max_true / V, 1.1 * lead) << "order " << order << " f " << f;
      EXPECT_GT(max_true / V, 0.9 * lead) << "order " << order << " f " << f;
    }
  }
}

// A constant accelerometer bias b: a pure integrator drifts as b t; order 1 settles at b/ω_c;
// order 2 follows (b/ω_d) e^{−ω_c t/√2} sin(ω_d t) back to zero.
TEST(Skyhook, BiasDoesNotDrift) {
  const double b = 0.02;  // m/s^2
  for (int order : {1, 2}) {
    SkyhookParams p;
    p.highpass_order = order;
    Skyhook sky(p, kDt);
    const double wc = 2 * M_PI * p.highpass_hz;
    double max_err = 0.0, max_v = 0.0;
    for (int k = 0; k <= 100000; ++k) {
      sky.Update(b);
      const double t = k * kDt;
      double ref;
      if (order == 1) {
        ref = b / wc * (1 - std::exp(-wc * t));
      } else {
        const double wd = wc / std::sqrt(2.0);
        ref = b / wd * std::exp(-wc * t / std::sqrt(2.0)) * std::sin(wd * t);
      }
      max_err = std::max(max_err, std::abs(sky.velocity_estimate() - ref));
      max_v = std::max(max_v, std::abs(sky.velocity_estimate()));
    }
    EXPECT_LT(max_err, 1e-9) << "order " << order;
    EXPECT_LT(max_v, b / wc * 1.0001) << "order " << order;  // a pure integrator: 2 m/s at 100 s
    if (order == 2) {
      EXPECT_LT(std::abs(sky.velocity_estimate()), 1e-4 * b / wc);
    }
    EXPECT_NEAR(sky.desired_force(), -p.c_sky * sky.velocity_estimate(), 1e-12);
  }
}

TEST(Skyhook, Equation20SignsClampAndFaults) {
  SkyhookParams p;
  p.highpass_order = 1;
  p.max_force = 1000.0;
  Skyhook sky(p, kDt);
  sky.Update(0.0);
  for (int k = 0; k < 10; ++k) sky.Update(0.1);  // accelerating: ŷ_c' > 0
  EXPECT_GT(sky.velocity_estimate(), 0.0);
  EXPECT_NEAR(sky.desired_force(), -7e4 * sky.velocity_estimate(), 1e-9);
  for (int k = 0; k < 1000; ++k) sky.Update(0.1);
  EXPECT_DOUBLE_EQ(sky.desired_force(), -1000.0);
  const double v = sky.velocity_estimate();
  testing::AllocationCounter counter;
  sky.Update(std::nan(""));
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(sky.rejected_samples(), 1u);
  EXPECT_TRUE(std::isfinite(sky.velocity_estimate()));
  EXPECT_NEAR(sky.velocity_estimate(), v, 1e-3);
}

// A bound gain source is C_sky of Eq. (20) at every Update; NaN or a negative value reads as the
// configured gain, unbinding restores it.
TEST(Skyhook, LiveGainIsTheGainOfEquation20) {
  SkyhookParams p;
  p.highpass_order = 1;
  Skyhook sky(p, kDt);
  std::atomic<double> c{2e4};
  sky.BindGain(&c);
  sky.Update(0.0);
  for (int k = 0; k < 10; ++k) sky.Update(0.1);
  EXPECT_DOUBLE_EQ(sky.desired_force(), -2e4 * sky.velocity_estimate());
  c.store(0.0);
  sky.Update(0.1);
  EXPECT_EQ(sky.desired_force(), 0.0);
  c.store(std::nan(""));
  sky.Update(0.1);
  EXPECT_DOUBLE_EQ(sky.desired_force(), -p.c_sky * sky.velocity_estimate());
  c.store(-5.0);
  sky.Update(0.1);
  EXPECT_DOUBLE_EQ(sky.desired_force(), -p.c_sky * sky.velocity_estimate());
  c.store(3e4);
  sky.BindGain(nullptr);
  sky.Update(0.1);
  EXPECT_DOUBLE_EQ(sky.desired_force(), -p.c_sky * sky.velocity_estimate());
}

TEST(Skyhook, BadParametersNameTheKey) {
  SkyhookParams p;
  p.highpass_order = 3;
  try {
    p.Validate("rail.toml", "skyhook");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("skyhook.highpass_order"), std::string::npos);
  }
  p = {};
  p.highpass_hz = 600.0;
  EXPECT_THROW(Skyhook(p, kDt), ConfigError);
  p = {};
  p.c_sky = -1.0;
  EXPECT_THROW(p.Validate(), ConfigError);
}

}  // namespace skyhook_test
}  // namespace rths::control
