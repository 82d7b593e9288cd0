#include "rths/scenario/rotor_stability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "rths/core/error.h"
#include "rths/dampers/linear_viscous.h"
#include "rths/dampers/piecewise_linear_relief.h"
#include "rths/integrators/rk4.h"

namespace rths::scenario {
namespace rotor_stability_test {

using structures::kBladeModes;
using structures::ModalState;
using structures::ModalVector;
using structures::RotorBlade;

TEST(DamperSlopes, RecoverThePiecewiseLinearCharacteristic) {
  dampers::PiecewiseLinearReliefParams p;  // c1 = 370 kN s/m, c2 = 15.5 kN s/m, knee 27 mm/s
  dampers::PiecewiseLinearRelief d(p);
  const DamperSlopes s = FitDamperSlopes(d, 0.45, 40);
  EXPECT_NEAR(s.c1 / p.c1, 1.0, 1e-3) << s.c1;
  EXPECT_NEAR(s.c2 / p.c2, 1.0, 1e-3) << s.c2;
  EXPECT_NEAR(s.knee_velocity_mps, p.critical_velocity, 1e-4);
  EXPECT_LT(s.rms_error_N, 5.0);
  // The sampled characteristic is the static one.
  for (std::size_t j = 0; j < s.velocity_mps.size(); ++j)
    EXPECT_NEAR(s.force_N[j], d.StaticForce(s.velocity_mps[j]), 2e-3 * d.StaticForce(s.velocity_mps[j]));
}

TEST(DamperSlopes, OneSlopeForALinearDamper) {
  dampers::LinearViscous d({.c = 2.5e4, .k = 0.0});
  const DamperSlopes s = FitDamperSlopes(d, 0.4, 10);
  EXPECT_NEAR(s.c1, 2.5e4, 1e-6 * 2.5e4);
  EXPECT_NEAR(s.c2, 2.5e4, 1e-6 * 2.5e4);
  EXPECT_THROW(FitDamperSlopes(d, 0.0, 10), ConfigError);
}

// The blade with its trim geometry but no forcing: no rotor forcing and no cyclic pitch.
structures::RotorBladeParams FreeBlade() {
  structures::RotorBladeParams p = structures::RepresentativeBlade5b3p5Hz();
  p.rf_cos.setZero();
  p.rf_sin.setZero();
  p.a1 = p.b1 = 0.0;
  return p;
}

TEST(BladeDamperDelaySystem, DelayedDampingIsThePistonVelocityProjection) {
  const RotorBlade blade(FreeBlade());
  const analysis::DelaySystem sys = BladeDamperDelaySystem(blade, 1e4, 8);
  // V_d is linear in φ̇ at φ = 0: Cd φ̇ must equal c V_d g, i.e. φ̇ᵀ Cd φ̇ = c V_d².
  ModalVector phid;
  phid << 0.3, -0.1, 0.2, 0.05, -0.04, 0.5, 0.02, 0.1;
  structures::DamperKinematics k;
  blade.Kinematics(0.0, ModalVector::Zero(), phid, k);
  const double vd = k.piston_velocity;
  EXPECT_NEAR(phid.dot(sys.Cd * phid), 1e4 * vd * vd, 1e-9 * 1e4 * vd * vd);
  for (int i = 0; i < kBladeModes; ++i) {
    EXPECT_DOUBLE_EQ(sys.M(i, i), blade.params().modes[i].inertia);
    EXPECT_NEAR(std::sqrt(sys.K(i, i) / sys.M(i, i)), blade.NaturalFrequencies()(i), 1e-9);
  }
}

// Time-domain check of the prediction on the blade model itself: free response of the blade
// with a linear damper whose force is c V_d(t − τ) (V_d from the full kinematics, exact modal
// forcing), at 0.7 τ_c and 1.4 τ_c. Independent of the characteristic-root machinery.
double GrowthOverRun(const RotorBlade& blade, double c, double tau, double t_end) {
  const double dt = 1e-3;
  const int lag = static_cast<int>(std::floor(tau / dt));
  const double frac = tau / dt - lag;
  std::vector<double> vd_hist;  // V_d at t_k
  ModalState z = ModalState::Zero();
  z(0) = 2e-3;  // lag1 displaced
  structures::DamperKinematics k;
  auto vd_at = [&](int step) {
    return step < 0 ? 0.0 : vd_hist[static_cast<std::size_t>(step)];
  };
  auto energy = [&](const ModalState& s) {
    double e = 0;
    const ModalVector w = blade.NaturalFrequencies();
    for (int i = 0; i < kBladeModes; ++i) {
      const double I = blade.params().modes[i].inertia;
      e += 0.5 * I * (s(kBladeModes + i) * s(kBladeModes + i) + w(i) * w(i) * s(i) * s(i));
    }
    return e;
  };
  const int n = static_cast<int>(std::lround(t_end / dt));
  double e_first = 0, e_last = 0;
  for (int s = 0; s < n; ++s) {
    blade.Kinematics(blade.rotor_speed() * s * dt, z.head<kBladeModes>(), z.tail<kBladeModes>(), k);
    vd_hist.push_back(k.piston_velocity);
    // Force held over the step: c V_d at t_s − τ (linear interpolation of the history).
    const double v_delayed = (1.0 - frac) * vd_at(s - lag) + frac * vd_at(s - lag - 1);
    const double f = c * v_delayed;
    ModalState k1, k2, k3, k4;
    const double t = s * dt;
    blade.Derivative(t, z, f, structures::DamperForcing::kExact, k1);
    blade.Derivative(t + dt / 2, z + dt / 2 * k1, f, structures::DamperForcing::kExact, k2);
    blade.Derivative(t + dt / 2, z + dt / 2 * k2, f, structures::DamperForcing::kExact, k3);
    blade.Derivative(t + dt, z + dt * k3, f, structures::DamperForcing::kExact, k4);
    z += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double e = energy(z);
    if (s * dt < 5.0) e_first = std::max(e_first, e);
    if (s * dt > t_end - 5.0) e_last = std::max(e_last, e);
  }
  return e_last / e_first;
}

TEST(RotorStability, PredictedCriticalDelaySeparatesDecayFromGrowthOnTheBladeModel) {
  const RotorBlade blade(FreeBlade());
  const double c = 2.0e5;  // N s/m: the valves-closed regime of the lag damper
  analysis::DdeStabilityOptions opt;
  const auto r = analysis::AnalyzeDelayStability(BladeDamperDelaySystem(blade, c, 1), opt);
  ASSERT_FALSE(r.stable_for_all_delays);
  EXPECT_TRUE(r.verified);
  EXPECT_EQ(blade.params().modes[r.crossing_mode].name, "lag1");
  const double tc = r.critical_delay_s;
  const double below = GrowthOverRun(blade, c, 0.7 * tc, 40.0);
  const double above = GrowthOverRun(blade, c, 1.4 * tc, 40.0);
  std::printf("tau_c = %.4f ms at %.4f rad/s; energy ratio over 40 s: %.3g at 0.7 tau_c, %.3g at 1.4 tau_c\n",
              1e3 * tc, r.crossing_frequency_rad_s, below, above);
  EXPECT_LT(below, 0.1) << "tau_c = " << tc;
  EXPECT_GT(above, 10.0) << "tau_c = " << tc;
}

TEST(RotorStability, ScenarioPredictionNamesSlopeAndMode) {
  Scenario s = LoadScenario(std::string(RTHS_SOURCE_DIR) + "/scenarios/lag_damper_id_3p5hz_25mm_s.toml");
  // A scenario with a damper and the built-in blade; keys of other tables are not read here.
  s.root.insert_or_assign("stability", toml::table{{"verify", false}});
  s.root.insert_or_assign("damper", toml::table{{"model", "piecewise_linear_relief"}});
  const RotorStabilityPrediction p = PredictRotorStability(s);
  EXPECT_NEAR(p.slopes.c1, dampers::PiecewiseLinearReliefParams{}.c1, 1e-3 * p.slopes.c1);
  EXPECT_EQ(p.limiting_slope, "c1");  // the stiffer regime limits, as in seed 000
  ASSERT_GE(p.limiting_mode, 0);
  EXPECT_DOUBLE_EQ(p.critical_delay_s, p.c1.critical_delay_s);
  const nlohmann::json j = RotorStabilityJson(p);
  EXPECT_EQ(j["modes"].size(), 8u);
  EXPECT_EQ(j["limiting_slope"], "c1");
  EXPECT_TRUE(j["critical_delay_s"].is_number());
  EXPECT_FALSE(j["stable_for_all_delays"].get<bool>());
  // Bad [stability] input names the key.
  s.root.insert_or_assign("stability", toml::table{{"c1_N_s_per_m", 1e5}});
  try {
    PredictRotorStability(s);
    FAIL() << "one slope accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("stability.c2_N_s_per_m"), std::string::npos) << e.what();
  }
  s.root.insert_or_assign("stability", toml::table{{"velocity_max", 1.0}});
  EXPECT_THROW(PredictRotorStability(s), ConfigError);
}

}  // namespace rotor_stability_test
}  // namespace rths::scenario
