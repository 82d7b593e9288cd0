#include "rths/hybrid/failsafe.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rths::hybrid {
namespace {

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

}  // namespace
}  // namespace rths::hybrid
