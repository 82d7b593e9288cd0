// Numerical-only closed loop: seed 003's half vehicle (Eq. 19) on FRA class 5 alignment at
// 150 km/h, with an ideal damper that delivers the skyhook force of Eq. (20) exactly (one step
// late, as a measured force is), against passive linear dampers. The skyhook reads a biased,
// noisy accelerometer, never the model's velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rths/control/skyhook.h"
#include "rths/core/random.h"
#include "rths/excitation/track_irregularity.h"
#include "rths/structures/rail_vehicle.h"

namespace rths::control {
namespace rail_skyhook_closed_loop_test {

struct Rms {
  double acceleration = 0.0, velocity = 0.0;
};

// c_passive < 0: skyhook; otherwise a passive damper with coefficient c_passive at the damper's
// scale (force on the carbody −c (y_c' − y_f'), ×6 into the model).
Rms Simulate(const std::vector<double>& y_r, double dt, double c_passive, bool semi_active = false) {
  structures::RailVehicleLateral car(structures::Seed003RailVehicle(), dt);
  SkyhookParams sp;
  Skyhook sky(sp, dt);
  NormalSource noise(11);
  const double bias = 0.05, sigma = 0.01;  // accelerometer: 0.05 m/s² bias, 0.01 m/s² noise
  double f = 0.0, sa = 0.0, sv = 0.0;
  const std::size_t skip = static_cast<std::size_t>(10.0 / dt);  // drop 10 s of start-up
  for (std::size_t k = 0; k + 1 < y_r.size(); ++k) {
    car.Step(y_r[k], y_r[k + 1], f, f);  // force measured at t_k, held over the step
    if (c_passive < 0.0) {
      f = sky.Update(car.carbody_acceleration() + bias + sigma * noise.Next());
      // Semi-active: a damper only dissipates — no force when F (y_c' − y_f') > 0.
      if (semi_active && f * car.DamperElongationRate() > 0.0) f = 0.0;
    } else {
      f = -c_passive * car.DamperElongationRate();
    }
    if (k >= skip) {
      sa += car.carbody_acceleration() * car.carbody_acceleration();
      sv += car.carbody_velocity() * car.carbody_velocity();
    }
  }
  const double n = static_cast<double>(y_r.size() - 1 - skip);
  return {std::sqrt(sa / n), std::sqrt(sv / n)};
}

TEST(RailSkyhookClosedLoop, SkyhookReducesCarbodyRmsAgainstPassive) {
  excitation::TrackIrregularitySpec track;
  track.duration = 70.0;
  track.seed = 5;
  const auto rec = excitation::SynthesizeAlignment(track);
  const Rms sky = Simulate(rec.y_r, rec.dt, -1.0);
  const Rms semi = Simulate(rec.y_r, rec.dt, -1.0, /*semi_active=*/true);
  std::printf("skyhook (C_sky = 7e4, ideal force): a_rms = %.4f m/s², v_rms = %.4f m/s\n",
              sky.acceleration, sky.velocity);
  std::printf("skyhook, semi-active clipped:        a_rms = %.4f m/s², v_rms = %.4f m/s\n",
              semi.acceleration, semi.velocity);
  // Passive coefficients at the damper's scale (×6 in the model): 1e3 … 3e4 N s/m spans
  // carbody damping ratios of about 3 % to 100 % (6c / (2 √(k_s m_c)) with k_s, m_c of seed 003).
  for (double c : {1e3, 3e3, 1e4, 3e4}) {
    const Rms pas = Simulate(rec.y_r, rec.dt, c);
    std::printf("passive c = %.0e N s/m:            a_rms = %.4f m/s², v_rms = %.4f m/s "
                "(skyhook/passive: %.2f, %.2f)\n",
                c, pas.acceleration, pas.velocity, sky.acceleration / pas.acceleration,
                sky.velocity / pas.velocity);
    EXPECT_LT(sky.acceleration, pas.acceleration) << "c = " << c;
    EXPECT_LT(sky.velocity, pas.velocity) << "c = " << c;
    EXPECT_LT(semi.acceleration, pas.acceleration) << "semi-active, c = " << c;
    EXPECT_LT(semi.velocity, pas.velocity) << "semi-active, c = " << c;
  }
}

}  // namespace rail_skyhook_closed_loop_test
}  // namespace rths::control
