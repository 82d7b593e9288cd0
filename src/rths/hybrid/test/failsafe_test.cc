#include "rths/hybrid/failsafe.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rths::hybrid {
namespace failsafe_test {

TEST(Failsafe, LimitsTripWithTheirReason) {
  FailsafeConfig c;
  c.stroke_m = 0.1;
  c.velocity_mps = 1.0;
  c.force_N = 1e5;
  c.response_m = 0.5;
  Failsafe f(c, 1e-3);
  EXPECT_EQ(f.Check(0.05, 0.5, 5e4, 0, 0.1), Trip::kNone);
  EXPECT_EQ(TripReason(f.Check(0.11, 0, 0, 0, 0)), "failsafe:stroke");
  EXPECT_EQ(TripReason(f.Check(0, -1.1, 0, 0, 0)), "failsafe:velocity");
  EXPECT_EQ(TripReason(f.Check(0, 0, -2e5, 0, 0)), "failsafe:force");
  EXPECT_EQ(TripReason(f.Check(0, 0, 0, 0, 0.6)), "failsafe:response");
  EXPECT_EQ(TripReason(f.Check(NAN, 0, 0, 0, 0)), "failsafe:nonfinite");
}

TEST(Failsafe, SustainedExponentialGrowthTripsButABoundedBuildUpDoesNot) {
  FailsafeConfig c;
  c.window_s = 0.1;
  c.growth_factor = 1.5;
  c.growth_windows = 5;
  c.error_floor_m = 1e-4;
  const double dt = 1e-3;
  // Growing oscillation e^{σt} sin(ωt), σ = 6 1/s: ×1.82 per 0.1 s window.
  Failsafe f(c, dt);
  Trip t = Trip::kNone;
  int k = 0;
  for (; k < 20000 && t == Trip::kNone; ++k) {
    double e = 1e-5 * std::exp(6.0 * k * dt) * std::sin(2 * M_PI * 5 * k * dt);
    t = f.Check(0, 0, 0, e, 0);
  }
  EXPECT_EQ(t, Trip::kInstability);
  // It trips once the error has passed the floor and grown for 5 windows: 0.5 s after the floor.
  const double t_floor = std::log(1e-4 / 1e-5) / 6.0;
  EXPECT_GT(k * dt, t_floor + 0.4);
  EXPECT_LT(k * dt, t_floor + 0.8);
  // A build-up that saturates (an earthquake's strong-motion onset) does not trip.
  Failsafe g(c, dt);
  for (int j = 0; j < 20000; ++j) {
    double amp = 0.05 * (1 - std::exp(-3.0 * j * dt));
    ASSERT_EQ(g.Check(0, 0, 0, amp * std::sin(2 * M_PI * 2 * j * dt), 0), Trip::kNone) << j;
  }
}

// The capacity envelope U = |F|/F_max + (v/v_max)² (seed 000 Fig. 9): points inside the
// parabola pass, points just outside trip, and it is off unless both capacities are given.
TEST(Failsafe, CapacityEnvelopeTripsOutsideTheParabola) {
  FailsafeConfig c;
  c.detect_instability = false;
  c.envelope_force_N = 50e3;
  c.envelope_velocity_mps = 0.5;
  Failsafe f(c, 1e-3);
  // On the boundary at half the stall force: v = v_max sqrt(1/2).
  const double v_edge = 0.5 * std::sqrt(0.5);
  EXPECT_EQ(f.Check(0, 0.999 * v_edge, 25e3, 0, 0), Trip::kNone);
  EXPECT_EQ(f.Check(0, -1.001 * v_edge, -25e3, 0, 0), Trip::kEnvelope);
  EXPECT_EQ(TripReason(Trip::kEnvelope), "failsafe:envelope");
  c.envelope_limit = 0.75;  // the 75 % rule
  Failsafe g(c, 1e-3);
  EXPECT_EQ(g.Check(0, 0, 0.74 * 50e3, 0, 0), Trip::kNone);
  EXPECT_EQ(g.Check(0, 0, 0.76 * 50e3, 0, 0), Trip::kEnvelope);
  FailsafeConfig off;
  off.detect_instability = false;
  off.envelope_force_N = 50e3;  // velocity capacity missing: no envelope check
  Failsafe h(off, 1e-3);
  EXPECT_EQ(h.Check(0, 10.0, 49e3, 0, 0), Trip::kNone);
}

// Tracking: the peak limit trips at once; the window rms trips at the end of the window whose
// rms (computed here by hand: a constant error e gives rms e) crosses the limit; the ratio check
// compares rms(e) with rms(x_t) of the same window and is skipped while the target is below the
// floor or unknown.
TEST(Failsafe, TrackingErrorTripsOnItsPeakAndOnItsWindowRms) {
  FailsafeConfig c;
  c.detect_instability = false;
  c.tracking_error_m = 0.01;
  c.tracking_window_s = 0.1;  // 100 steps
  Failsafe peak(c, 1e-3);
  EXPECT_EQ(peak.Check(0, 0, 0, 0.0099, 0), Trip::kNone);
  EXPECT_EQ(TripReason(peak.Check(0, 0, 0, -0.0101, 0)), "failsafe:tracking");

  c.tracking_error_m = FailsafeConfig::kInf;
  c.tracking_rms_m = 0.002;
  Failsafe rms(c, 1e-3);
  // e = 0.003 sin(2π 50 t): rms 0.003/√2 = 2.12 mm over a whole number of periods (0.1 s = 5).
  int k = 0;
  Trip t = Trip::kNone;
  for (; k < 1000 && t == Trip::kNone; ++k) t = rms.Check(0, 0, 0, 0.003 * std::sin(2 * M_PI * 50 * k * 1e-3), 0);
  EXPECT_EQ(t, Trip::kTracking);
  EXPECT_EQ(k, 100);  // at the end of the first window
  EXPECT_NEAR(rms.watch().max_tracking_rms_m, 0.003 / std::sqrt(2.0), 1e-9);
  Failsafe below(c, 1e-3);  // 1.9 mm rms: never
  for (int j = 0; j < 1000; ++j)
    ASSERT_EQ(below.Check(0, 0, 0, 0.0019 * std::sqrt(2.0) * std::sin(2 * M_PI * 50 * j * 1e-3), 0), Trip::kNone);

  c.tracking_rms_m = FailsafeConfig::kInf;
  c.tracking_rms_ratio = 1.0;
  c.error_floor_m = 1e-3;
  // The error as large as the motion asked for: rms(e)/rms(x_t) = 1.2 trips, 0.8 does not.
  for (double ratio : {0.8, 1.2}) {
    Failsafe f(c, 1e-3);
    Trip r = Trip::kNone;
    for (int j = 0; j < 1000 && r == Trip::kNone; ++j) {
      const double xt = 0.01 * std::sin(2 * M_PI * 10 * j * 1e-3);
      r = f.Check(0, 0, 0, ratio * 0.01 * std::cos(2 * M_PI * 10 * j * 1e-3), 0, xt);
    }
    EXPECT_EQ(r, ratio > 1 ? Trip::kTracking : Trip::kNone) << ratio;
    if (ratio < 1) {
      EXPECT_NEAR(f.watch().max_tracking_ratio, ratio, 1e-9);
    }
  }
  // A target below the floor (0.5 mm) or unknown: the ratio is not checked.
  Failsafe small(c, 1e-3), unknown(c, 1e-3);
  for (int j = 0; j < 1000; ++j) {
    const double xt = 5e-4 * std::sin(2 * M_PI * 10 * j * 1e-3);
    ASSERT_EQ(small.Check(0, 0, 0, 2 * xt, 0, xt), Trip::kNone);
    ASSERT_EQ(unknown.Check(0, 0, 0, 0.02, 0), Trip::kNone);
  }
}

// Sustained oscillation: a bounded 60 Hz limit cycle riding on a 2 Hz response trips within
// oscillation_windows windows once it dominates (fraction 0.5); the same 60 Hz content at a fifth
// of the 2 Hz amplitude (fraction ≈ 0.2), a square wave at the excitation's frequency (its power
// above 2× its fundamental is 1 − 8/π² of the total: rms fraction 0.435), or a ringing below the
// floor do not. Error and force are watched alike.
TEST(Failsafe, SustainedOscillationAboveTheExcitationBandTrips) {
  FailsafeConfig c;
  c.detect_instability = false;
  c.oscillation_band_hz = 20.0;  // excitation up to 10 Hz
  c.oscillation_window_s = 0.25;
  c.oscillation_windows = 2;
  c.oscillation_fraction = 0.5;
  c.oscillation_error_floor_m = 1e-3;
  c.oscillation_force_floor_N = 1e3;
  const double dt = 1.0 / 1024.0;
  auto run = [&](auto signal, bool force, int steps) {
    Failsafe f(c, dt);
    for (int k = 0; k < steps; ++k) {
      const double v = signal(k * dt);
      const Trip t = force ? f.Check(0, 0, v, 0, 0) : f.Check(0, 0, 0, v, 0);
      if (t != Trip::kNone) return std::make_pair(t, k * dt);
    }
    return std::make_pair(Trip::kNone, steps * dt);
  };
  auto ringing = [](double a_low, double a_high) {
    return [=](double t) { return a_low * std::sin(2 * M_PI * 2 * t) + a_high * std::sin(2 * M_PI * 60 * t); };
  };
  // Error: 5 mm at 2 Hz with 10 mm at 60 Hz: trips at the end of the second window (0.5 s).
  auto [te, at] = run(ringing(5e-3, 10e-3), false, 4096);
  EXPECT_EQ(TripReason(te), "failsafe:oscillation");
  EXPECT_NEAR(at, 0.5, 2 * dt);
  // Force: 50 kN at 2 Hz with 100 kN at 60 Hz.
  EXPECT_EQ(run(ringing(50e3, 100e3), true, 4096).first, Trip::kOscillation);
  // Not dominant, or below the floor.
  EXPECT_EQ(run(ringing(50e3, 10e3), true, 8192).first, Trip::kNone);
  EXPECT_EQ(run(ringing(0.0, 0.5e-3), false, 8192).first, Trip::kNone);
  // A square wave at 10 Hz (the excitation's top): its harmonics above 20 Hz carry
  // 1 − 8/π² = 19 % of its power.
  EXPECT_EQ(run([](double t) { return std::sin(2 * M_PI * 10 * t + 0.1) >= 0 ? 80e3 : -80e3; }, true, 8192).first,
            Trip::kNone);
  {
    Failsafe f(c, dt);
    for (int k = 0; k < 8192; ++k) f.Check(0, 0, std::sin(2 * M_PI * 10 * k * dt + 0.1) >= 0 ? 80e3 : -80e3, 0, 0);
    // The fraction seen is the square wave's (its 30, 50, … Hz harmonics pass the high-pass
    // nearly whole; the 10 Hz fundamental at |H| = 0.06): close to sqrt(1 − 8/π²) = 0.435.
    EXPECT_NEAR(f.watch().max_oscillation_force_fraction, std::sqrt(1 - 8 / (M_PI * M_PI)), 0.05);
  }
  // A single window of ringing (a transient) does not trip with oscillation_windows = 2.
  EXPECT_EQ(run([&](double t) { return t < 0.25 ? ringing(5e-3, 10e-3)(t) : 5e-3 * std::sin(2 * M_PI * 2 * t); },
                false, 8192).first,
            Trip::kNone);
  // Off by default, and a band edge at or above the Nyquist frequency is refused.
  FailsafeConfig off;
  off.detect_instability = false;
  EXPECT_FALSE(Failsafe(off, dt).oscillation_enabled());
  c.oscillation_band_hz = 600.0;
  EXPECT_THROW(Failsafe(c, dt), std::exception);
}

}  // namespace failsafe_test
}  // namespace rths::hybrid
