// Damper::SaveState / RestoreState on every damper model: a damper that computes several trials
// per step from its saved (committed) state, as the SimApp server does for an implicit
// integrator's Newton iterations, gives bit-identical forces to a twin advanced once per step;
// and the save/restore path allocates nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rths/core/testing/limit_malloc.h"
#include "rths/dampers/bmm_damper.h"
#include "rths/dampers/hydraulic_damper.h"
#include "rths/dampers/hyperbolic_tangent.h"
#include "rths/dampers/linear_viscous.h"
#include "rths/dampers/piecewise_linear_relief.h"
#include "rths/dampers/spencer_bouc_wen.h"
#include "rths/dampers/unmodelled_effects.h"

namespace rths::dampers {
namespace save_restore_test {

struct Case {
  std::string name;
  std::function<std::unique_ptr<Damper>()> make;
  double amplitude_m;   // stroke of the 2 Hz sinusoid
  double command_max;   // the command steps between 0 and this (0: passive)
};

std::vector<Case> Cases() {
  return {
      {"linear_viscous", [] { return std::make_unique<LinearViscous>(LinearViscousParams{2e5, 1e4}); }, 0.01, 0},
      {"spencer_bouc_wen", [] { return std::make_unique<SpencerBoucWenDamper>(Spencer1997Params()); }, 0.01, 2.25},
      {"bmm", [] { return std::make_unique<BmmDamper>(Seed003BmmParams()); }, 0.005, 1.0},
      {"hydraulic_refined",
       [] { return std::make_unique<HydraulicDamper>(MakeRefinedHydraulic(RepresentativeLagDamper())); }, 0.01, 0},
      {"hydraulic_semi_active",
       [] { return std::make_unique<HydraulicDamper>(MakeSemiActiveHydraulic(RepresentativeLagDamper())); }, 0.01,
       1.0},
      {"hyperbolic_tangent", [] { return std::make_unique<HyperbolicTangentDamper>(Mr200kNInitialGuess()); }, 0.01,
       2.5},
      {"piecewise_linear_relief",
       [] { return std::make_unique<PiecewiseLinearRelief>(PiecewiseLinearReliefParams{}); }, 0.01, 0},
      {"unmodelled_effects(spencer)",
       [] {
         UnmodelledEffects e;
         e.field_lag_s = 0.01;
         e.dahl_stiffness = 1e6;
         e.dahl_force = 50;
         e.moving_mass_kg = 1.0;
         return std::make_unique<WithUnmodelledEffects>(std::make_unique<SpencerBoucWenDamper>(Spencer1997Params()), e);
       },
       0.01, 2.25},
  };
}

Motion At(double X, double t) {
  const double w = 2 * M_PI * 2.0;
  return {X * std::sin(w * t), X * w * std::cos(w * t), -X * w * w * std::sin(w * t)};
}

TEST(DamperState, ThreeTrialsPerStepFromTheSavedStateEqualOneAdvance) {
  const double h = 1.0 / 1024;
  const int steps = 600;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    std::unique_ptr<Damper> iter = c.make(), once = c.make();
    ASSERT_TRUE(iter->SaveState());
    // The command: a square wave of period 0.25 s between 0 and command_max.
    auto command = [&](int k) { return (k / 256) % 2 ? c.command_max : 0.0; };
    std::size_t allocations = 0;
    int steps_where_trials_differ = 0;
    for (int k = 1; k <= steps; ++k) {
      const Motion m0 = At(c.amplitude_m, (k - 1) * h), m1 = At(c.amplitude_m, k * h);
      const double u = command(k);
      once->Advance(h, m0, m1, u);
      bool differs = false;
      {
        testing::AllocationCounter counter;
        // Two wrong trials (a Newton iterate's overshoot, another command), then the right one.
        for (int j = 0; j < 3; ++j) {
          Motion trial = m1;
          double uj = u;
          if (j == 0) trial.x += 0.3 * c.amplitude_m, trial.v *= 1.5;
          if (j == 1) trial.v = -trial.v, uj = c.command_max - u;
          iter->RestoreState();
          iter->Advance(h, m0, trial, uj);
          if (j < 2 && iter->force() != once->force()) differs = true;
        }
        iter->SaveState();  // commit
        allocations += counter.count();
      }
      steps_where_trials_differ += differs;
      ASSERT_EQ(iter->force(), once->force()) << "step " << k;  // bit-identical
      ASSERT_EQ(iter->current(), once->current()) << "step " << k;
      ASSERT_EQ(iter->healthy(), once->healthy()) << "step " << k;
    }
    EXPECT_TRUE(once->healthy());
    EXPECT_EQ(allocations, 0u);
    // The wrong trials did change the force: the restore is what makes the last trial right.
    EXPECT_GT(steps_where_trials_differ, steps / 2);
  }
}

// The hydraulic damper's valve events of rejected trials are rolled back with its state.
TEST(DamperState, HydraulicEventLogOfRevertedTrialsIsRolledBack) {
  HydraulicDamper iter(MakeRefinedHydraulic(RepresentativeLagDamper()));
  HydraulicDamper once(MakeRefinedHydraulic(RepresentativeLagDamper()));
  iter.SaveState();
  const double h = 1.0 / 1024;
  for (int k = 1; k <= 1024; ++k) {
    const Motion m0 = At(0.01, (k - 1) * h), m1 = At(0.01, k * h);
    once.Advance(h, m0, m1, 0);
    Motion wild = m1;
    wild.v = 5 * m1.v + 0.05;
    iter.RestoreState();
    iter.Advance(h, m0, wild, 0);
    iter.RestoreState();
    iter.Advance(h, m0, m1, 0);
    iter.SaveState();
    ASSERT_EQ(iter.event_count(), once.event_count()) << k;
    ASSERT_EQ(iter.delta_p(), once.delta_p()) << k;
  }
  EXPECT_GT(once.event_count(), 0);  // the valves did open and close
}

}  // namespace save_restore_test
}  // namespace rths::dampers
