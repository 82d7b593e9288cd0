// Rail clipped-optimal control (control/rail_clipped_optimal.h): the design model against the
// vehicle of structures/rail_vehicle.h stepped in time, the Riccati solutions against scipy and
// the derivation script's committed numbers, the track shaping filter against the FRA PSD of
// excitation/track_irregularity.h, the switching law against seed 002 Eq. (19), and the
// unclipped LQG against every passive secondary damper on the seed-003 FRA class-5 track.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "rths/control/rail_clipped_optimal.h"
#include "rths/core/error.h"
#include "rths/core/random.h"
#include "rths/dampers/hyperbolic_tangent.h"
#include "rths/excitation/track_irregularity.h"
#include "rths/structures/rail_vehicle.h"
#include "test_support.h"

namespace rths::control {
namespace rail_clipped_optimal_test {

constexpr double kDt = 1e-3;

RailLqgSpec Spec() {
  RailLqgSpec s;
  s.dt = kDt;
  return s;
}

// "key = value" lines of the derivation TOML (numbers and one-line number arrays).
std::map<std::string, std::vector<double>> ReadDerivationToml() {
  const std::string path = std::string(RTHS_SOURCE_DIR) + "/data/compositions/rail_mr200kn_lehigh.toml";
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "missing " << path;
  std::map<std::string, std::vector<double>> out;
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (line.empty() || line[0] == '#' || line[0] == '[' || eq == std::string::npos) continue;
    std::string key = line.substr(0, eq);
    key.erase(key.find_last_not_of(' ') + 1);
    std::string value = line.substr(eq + 1, line.find('#') == std::string::npos ? std::string::npos
                                                                               : line.find('#') - eq - 1);
    std::replace(value.begin(), value.end(), '[', ' ');
    std::replace(value.begin(), value.end(), ']', ' ');
    std::replace(value.begin(), value.end(), ',', ' ');
    std::istringstream ss(value);
    double v;
    while (ss >> v) out[key].push_back(v);
  }
  return out;
}

// The design's vehicle block (states 0-5, the y_r coupling in column 6) against
// RailVehicleLateral stepped with the same inputs, linear over each step (its first-order hold).
TEST(RailLqg, VehicleBlockMatchesRailVehicleLateralSteppedInTime) {
  const RailLqgDesign d = DesignRailLqg(Spec());
  structures::RailVehicleLateral veh(structures::Seed003RailVehicle(), kDt);
  const Eigen::MatrixXd a6 = d.a.topLeftCorner(6, 6);
  const Eigen::VectorXd br = d.a.col(6).head(6), bf = d.b_f.head(6);
  auto yr = [](double t) { return 5e-3 * std::sin(2 * std::numbers::pi * 1.1 * t) + 2e-3 * std::sin(2 * std::numbers::pi * 7.0 * t); };
  auto force = [](double t) { return 2e3 * std::sin(2 * std::numbers::pi * 0.8 * t + 0.3); };
  Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
  double max_err = 0.0, max_y = 0.0, max_acc_err = 0.0, max_acc = 0.0, max_d_err = 0.0;
  constexpr int kSub = 20;
  for (int k = 0; k < 3000; ++k) {
    const double t0 = k * kDt, t1 = t0 + kDt;
    const double r0 = yr(t0), r1 = yr(t1), f0 = force(t0), f1 = force(t1);
    veh.Step(r0, r1, f0, f1);
    // RK4 of z' = A z + b_r y_r + b_f F with y_r, F linear over the step.
    const double h = kDt / kSub;
    auto rhs = [&](const Eigen::VectorXd& x, double s) {
      const double w = s / kDt;
      return Eigen::VectorXd(a6 * x + br * ((1 - w) * r0 + w * r1) + bf * ((1 - w) * f0 + w * f1));
    };
    for (int j = 0; j < kSub; ++j) {
      const double s = j * h;
      const Eigen::VectorXd k1 = rhs(z, s), k2 = rhs(z + 0.5 * h * k1, s + 0.5 * h),
                            k3 = rhs(z + 0.5 * h * k2, s + 0.5 * h), k4 = rhs(z + h * k3, s + h);
      z += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    for (int i = 0; i < 3; ++i) {
      max_err = std::max({max_err, std::abs(z(i) - veh.state().y(i)), std::abs(z(3 + i) - veh.state().v(i)) * kDt});
      max_y = std::max(max_y, std::abs(veh.state().y(i)));
    }
    Eigen::VectorXd z8 = Eigen::VectorXd::Zero(8);
    z8.head(6) = z;
    const Eigen::VectorXd ym = d.c_meas * z8 + d.d_meas * f1;
    max_acc_err = std::max(max_acc_err, std::abs(ym(0) - veh.carbody_acceleration()));
    max_acc = std::max(max_acc, std::abs(veh.carbody_acceleration()));
    max_d_err = std::max(max_d_err, std::abs(ym(1) - veh.DamperElongation()));
  }
  EXPECT_GT(max_y, 1e-3);
  EXPECT_LT(max_err, 1e-9 * max_y) << "displacements (m) and velocities x dt";
  EXPECT_LT(max_acc_err, 1e-8 * max_acc) << "carbody acceleration";
  EXPECT_LT(max_d_err, 1e-9 * max_y) << "stroke y_c - y_f";
}

TEST(RailLqg, RiccatiSolutionsHaveSmallResidualsStableLoopsAndAgreeWithScipy) {
  const RailLqgDesign d = DesignRailLqg(Spec());
  EXPECT_LT(d.lqr_care.relative_residual, 1e-10);
  EXPECT_LT(d.kalman_care.relative_residual, 1e-10);
  const double lqr_abscissa = SpectralAbscissa(d.a - d.b_f * d.lqr_gain);
  const double obs_abscissa = SpectralAbscissa(d.observer_a);
  EXPECT_LT(lqr_abscissa, 0.0);
  EXPECT_LT(obs_abscissa, 0.0);
  Eigen::EigenSolver<Eigen::MatrixXd> es(d.phi);
  EXPECT_LT(es.eigenvalues().cwiseAbs().maxCoeff(), 1.0);
  // Independent solver: scipy.linalg.solve_continuous_are on the same equations.
  const double q = kRailAccelWeight;
  Eigen::MatrixXd rz(1, 1);
  rz(0, 0) = kRailForceWeight + q * d.d_z * d.d_z;
  const Eigen::MatrixXd p_lqr = test::ScipyCare(d.a, d.b_f, q * d.c_z.transpose() * d.c_z, rz,
                                                q * d.d_z * d.c_z.transpose(), "rail_lqr");
  ASSERT_EQ(p_lqr.rows(), 8);
  const Eigen::RowVectorXd k_ref = (d.b_f.transpose() * p_lqr + q * d.d_z * d.c_z) / rz(0, 0);
  EXPECT_LT((d.lqr_gain - k_ref).norm(), 1e-6 * k_ref.norm());
  const Eigen::MatrixXd p_kf = test::ScipyCare(d.a.transpose(), d.c_meas.transpose(),
                                               d.track_intensity * d.b_w * d.b_w.transpose(), d.v_meas,
                                               Eigen::MatrixXd(), "rail_kalman");
  ASSERT_EQ(p_kf.rows(), 8);
  // The filter equation is ill-conditioned (cond P ~ 4e9: the absolute lateral position is
  // unobservable at DC from an accelerometer and a relative stroke, so two filter poles sit near
  // the origin), and scipy's Schur solution is the less accurate one here. Both are checked by
  // the residual, written out here independently of care.cc.
  auto filter_residual = [&](const Eigen::MatrixXd& p) {
    const Eigen::MatrixXd w = d.track_intensity * d.b_w * d.b_w.transpose();
    const Eigen::MatrixXd pct = p * d.c_meas.transpose();
    const Eigen::MatrixXd res = d.a * p + p * d.a.transpose() - pct * d.v_meas.inverse() * pct.transpose() + w;
    return res.norm() / (w.norm() + 2 * (d.a * p).norm() + (pct * d.v_meas.inverse() * pct.transpose()).norm());
  };
  const double res_ours = filter_residual(d.kalman_care.p), res_scipy = filter_residual(p_kf);
  EXPECT_LT(res_ours, 1e-10);
  EXPECT_LE(res_ours, res_scipy);
  const Eigen::MatrixXd l_ref = p_kf * d.c_meas.transpose() * d.v_meas.inverse();
  const double l_diff = (d.kalman_gain - l_ref).norm() / l_ref.norm();
  EXPECT_LT(l_diff, 1e-3);
  Eigen::EigenSolver<Eigen::MatrixXd> eo(d.observer_a);
  std::printf("Kalman: residual %.2e (rths) vs %.2e (scipy), gain difference %.3g, observer poles:", res_ours,
              res_scipy, l_diff);
  for (auto l : eo.eigenvalues()) std::printf(" %.4g%+.4gi", l.real(), l.imag());
  std::printf("\n");
  std::printf("rail LQR K = [%s]\n  max Re(eig(A - b_f K)) = %.4g 1/s, max Re(eig(A - L C)) = %.4g 1/s, "
              "residuals %.2e (lqr) %.2e (kalman)\n",
              [&] {
                std::string s;
                for (int i = 0; i < 8; ++i) s += (i ? ", " : "") + std::to_string(d.lqr_gain(i));
                return s;
              }().c_str(),
              lqr_abscissa, obs_abscissa, d.lqr_care.relative_residual, d.kalman_care.relative_residual);
}

// The header defaults are the derivation script's numbers, and its scipy LQR gain is ours.
TEST(RailLqg, DefaultsAndGainAgreeWithTheCommittedDerivation) {
  auto t = ReadDerivationToml();
  for (const char* key : {"force_scale", "stroke_scale", "force_weight", "stroke_noise_m", "accelerometer_noise_m_s2",
                          "accel_weight", "track_intensity_m2_s3", "lqr_gain"}) {
    ASSERT_TRUE(t.count(key)) << key;
  }
  EXPECT_DOUBLE_EQ(t["force_scale"][0], kRailMr200kNForceScale);
  EXPECT_DOUBLE_EQ(t["stroke_scale"][0], kRailMr200kNStrokeScale);
  EXPECT_DOUBLE_EQ(t["force_weight"][0], kRailForceWeight);
  EXPECT_DOUBLE_EQ(t["stroke_noise_m"][0], kRailStrokeNoise);
  EXPECT_DOUBLE_EQ(t["accelerometer_noise_m_s2"][0], kRailAccelerometerNoise);
  EXPECT_DOUBLE_EQ(t["accel_weight"][0], kRailAccelWeight);
  const RailLqgDesign d = DesignRailLqg(Spec());
  EXPECT_NEAR(t["track_intensity_m2_s3"][0], d.track_intensity, 1e-5 * d.track_intensity);
  ASSERT_EQ(t["lqr_gain"].size(), 8u);
  const Eigen::Map<const Eigen::RowVectorXd> k_script(t["lqr_gain"].data(), 8);
  // The script prints 7 significant digits and its r to 7 digits.
  EXPECT_LT((d.lqr_gain - k_script).norm(), 2e-6 * k_script.norm());
  // The FRA constants are those of the shipped track generator.
  const excitation::TrackIrregularitySpec fra;
  const FraTrackModel m;
  EXPECT_DOUBLE_EQ(m.k, fra.k);
  EXPECT_DOUBLE_EQ(m.a_m2_rad_per_m, fra.a_cm2_rad_per_m * 1e-4);
  EXPECT_DOUBLE_EQ(m.omega_c, fra.omega_c);
  EXPECT_DOUBLE_EQ(m.wavelength_max, fra.wavelength_max);
}

// The committed TOML is the derivation script's output (nobody edited a number by hand).
TEST(RailLqg, DerivationScriptReproducesTheCommittedToml) {
  const std::string cmd = "/usr/bin/python3 " + std::string(RTHS_SOURCE_DIR) +
                          "/scripts/compositions/rail_mr200kn_scales.py --check > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

// One-sided PSD of the shaping filter, G(ω) = W |H(iω)|² / π with H = 1/((s+ω_min)(s+ω_c)),
// against the FRA PSD of excitation/track_irregularity.h referred to time, S(Ω)/v at Ω = ω/v:
// equal up to the factor 1 + ω_min²/ω² of the low-frequency pole.
TEST(RailLqg, TrackShapingFilterHasTheFraAlignmentPsd) {
  const RailLqgDesign d = DesignRailLqg(Spec());
  const excitation::TrackIrregularitySpec fra;
  const double v = structures::Seed003RailVehicle().speed;
  for (double lambda : {300.0, 100.0, 30.0, 10.0, 3.0, 1.6}) {
    const double om = 2 * std::numbers::pi / lambda, w = v * om;
    const double h2 = 1.0 / ((w * w + d.omega_min * d.omega_min) * (w * w + d.omega_c * d.omega_c));
    const double g = d.track_intensity * h2 / std::numbers::pi;
    const double fra_time = excitation::AlignmentPsd(fra, om) / v;
    EXPECT_NEAR(g * (1 + d.omega_min * d.omega_min / (w * w)) / fra_time, 1.0, 1e-12) << lambda;
  }
}

// Seed 002 Eq. (19) on the damper side: i = i_max H((F_d − F) F), H(0) = 0, with F_d = K ẑ_k / s
// (hybrid/rail_substructure.h: ToSpecimenForce of the LQR's carbody force −K ẑ_k).
TEST(RailClippedOptimal, SwitchingFollowsSeed002Eq19OnTheDamperSide) {
  const RailLqgSpec spec = Spec();
  auto design = std::make_shared<const RailLqgDesign>(DesignRailLqg(spec));
  RailClippedOptimalController ctl("rail", design, 2.5);
  structures::RailVehicleLateral veh(spec.vehicle, kDt);
  excitation::TrackIrregularitySpec ts;
  ts.duration = 8.0;
  const auto track = excitation::SynthesizeAlignment(ts);
  // A passive secondary damper (vehicle side c = 3e4 N s/m) as the plant's force; the load cell
  // reads its rod force F_rod = −F_sd / s plus an offset so that every branch of Eq. (19) occurs.
  const double s = spec.force_scale, c = 3e4;
  int on = 0, off_smaller = 0, off_opposite = 0, zero_force = 0;
  for (std::size_t k = 0; k + 1 < track.y_r.size(); ++k) {
    const double fsd = -c * veh.DamperElongationRate();
    double f_rod = -fsd / s + 2e4 * std::sin(2 * std::numbers::pi * 3.0 * k * kDt);
    if (k % 997 == 0) f_rod = 0.0;
    const double acc = (-spec.vehicle.secondary_stiffness * veh.DamperElongation() - s * f_rod) / spec.vehicle.carbody_mass;
    const std::vector<double> y = {acc, veh.DamperElongation(), f_rod};
    const Eigen::VectorXd zk = ctl.state();
    const double current = ctl.Update(y);
    const double fd = design->lqr_gain.dot(zk) / s;
    ASSERT_NEAR(ctl.desired_force(), fd, 1e-9 * std::abs(fd) + 1e-9);
    const double expected = (fd - f_rod) * f_rod > 0.0 ? 2.5 : 0.0;
    ASSERT_EQ(current, expected) << "k " << k << " F_d " << fd << " F " << f_rod;
    if (f_rod == 0.0) ++zero_force;
    else if (fd * f_rod < 0.0) ++off_opposite;
    else if (std::abs(fd) > std::abs(f_rod)) ++on;
    else ++off_smaller;
    veh.Step(track.y_r[k], track.y_r[k + 1], fsd, fsd);
  }
  EXPECT_GT(on, 100);
  EXPECT_GT(off_smaller, 100);
  EXPECT_GT(off_opposite, 100);
  EXPECT_GT(zero_force, 0);
  // Live gains: desired_force_scale 0 turns the current off; max_current sets the on-level.
  std::atomic<double> zero{0.0}, one_a{1.0};
  ctl.BindGain("desired_force_scale", &zero);
  ctl.BindGain("max_current", &one_a);
  EXPECT_EQ(ctl.Update(std::vector<double>{0.1, 1e-3, 5e3}), 0.0);
  ctl.BindGain("desired_force_scale", nullptr);
  // Bad measurements: 0 A and a fault, the estimate untouched.
  const Eigen::VectorXd before = ctl.state();
  EXPECT_EQ(ctl.Update(std::vector<double>{0.1, std::nan("")}), 0.0);
  EXPECT_EQ(ctl.Update(std::vector<double>{0.1, std::nan(""), 1.0}), 0.0);
  EXPECT_EQ(ctl.faults(), 2u);
  EXPECT_EQ((ctl.state() - before).norm(), 0.0);
  std::printf("Eq. (19) branches over %zu steps: on %d, off |F_d| <= |F| %d, off opposite sign %d, F = 0 %d\n",
              track.y_r.size() - 1, on, off_smaller, off_opposite, zero_force);
}

TEST(RailClippedOptimal, BadInputNamesTheKey) {
  RailLqgSpec s = Spec();
  s.force_scale = 0.0;
  EXPECT_THROW(DesignRailLqg(s), ConfigError);
  s = Spec();
  s.stroke_noise = -1.0;
  try {
    (void)DesignRailLqg(s);
    ADD_FAILURE() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("stroke_noise"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeRailClippedOptimal(Spec(), 0.0), ConfigError);
}

struct RunStats {
  double acc_rms = 0.0, force_rms = 0.0;
};

// The linear vehicle on the seed-003 track (FRA class 5, 150 km/h, 15 Hz, seed 1: the rail
// scenario's `track.input = "fra"`), with the carbody force of `law` held over each step.
template <class Law>
RunStats RunOnTrack(const std::vector<double>& yr, Law law, double settle_s) {
  structures::RailVehicleLateral veh(structures::Seed003RailVehicle(), kDt);
  const auto i0 = static_cast<std::size_t>(settle_s / kDt);
  double sa = 0.0, sf = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k + 1 < yr.size(); ++k) {
    const double f = law(veh);
    if (k >= i0) {
      const double acc = veh.Accelerations(veh.state().y, veh.state().v, yr[k], f)(0);
      sa += acc * acc;
      sf += f * f;
      ++n;
    }
    veh.Step(yr[k], yr[k + 1], f, f);
  }
  return {std::sqrt(sa / n), std::sqrt(sf / n)};
}

// The two tracks of scenarios/rail_mr_hil.toml: `input = "fra"` (FRA class 5, 150 km/h, 15 Hz,
// seed 1) and the default `input = "sweep"` (1.5-2 Hz linear sweep of 4 mm over the run,
// scenario/rail_hil.cc).
std::vector<double> ShippedTrack(bool fra, double duration) {
  if (fra) {
    excitation::TrackIrregularitySpec ts;
    ts.duration = duration;
    ts.dt = kDt;
    return excitation::SynthesizeAlignment(ts).y_r;
  }
  std::vector<double> y(static_cast<std::size_t>(std::llround(duration / kDt)) + 1);
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double t = kDt * static_cast<double>(i);
    y[i] = 4e-3 * std::sin(2 * std::numbers::pi * (1.5 * t + 0.5 * (2.0 - 1.5) * t * t / duration));
  }
  return y;
}

// An active (unclipped) LQG, noisy sensors as the rail scenario's, against every passive viscous
// secondary damper F_sd = −c (y_c' − y_f'), c from 1 kN s/m to 300 kN s/m, and against no damper,
// on both shipped tracks. (LQR is optimal among linear state feedbacks for its own J and the
// shaping-filter track; a passive damper is one such feedback, but the assertion is on a_c alone,
// on the actual records and with the estimator: it can fail.)
TEST(RailLqg, ActiveLqgLowersCarbodyAccelerationBelowEveryPassiveDamper) {
  constexpr double kSettle = 5.0;
  for (bool fra : {true, false}) {
    const std::vector<double> yr = ShippedTrack(fra, 60.0);
    double best_passive = 1e9, best_c = 0.0, best_force = 0.0;
    for (double c = 1e3; c <= 3.01e5; c *= std::sqrt(2.0)) {
      const RunStats r = RunOnTrack(yr, [c](const structures::RailVehicleLateral& v) {
        return -c * v.DamperElongationRate();
      }, kSettle);
      if (r.acc_rms < best_passive) {
        best_passive = r.acc_rms;
        best_c = c;
        best_force = r.force_rms;
      }
    }
    const RunStats none = RunOnTrack(yr, [](const structures::RailVehicleLateral&) { return 0.0; }, kSettle);
    const RunStats sky = RunOnTrack(yr, [](const structures::RailVehicleLateral& v) {
      return -7e4 * v.carbody_velocity();  // seed 003 Eq. (20), ideal velocity
    }, kSettle);
    const RailLqgSpec spec = Spec();
    auto design = std::make_shared<const RailLqgDesign>(DesignRailLqg(spec));
    RailClippedOptimalController ctl("rail", design, 2.5);
    NormalSource acc_noise(2), stroke_noise(3);
    const RunStats lqg = RunOnTrack(yr, [&](const structures::RailVehicleLateral& v) {
      const double fsd = ctl.DesiredVehicleForce();
      const double acc = (-spec.vehicle.secondary_stiffness * v.DamperElongation() + fsd) / spec.vehicle.carbody_mass;
      const std::vector<double> y = {acc + spec.accelerometer_noise * acc_noise.Next(),
                                     v.DamperElongation() + spec.stroke_noise * stroke_noise.Next(),
                                     -fsd / spec.force_scale};
      (void)ctl.Update(y);
      return fsd;
    }, kSettle);
    std::printf("%s, carbody acceleration rms over 55 s: none %.4f, best passive %.4f m/s^2 (c = %.3g N s/m, "
                "force rms %.0f N), ideal skyhook %.4f (force rms %.0f N), LQG %.4f m/s^2 (force rms %.0f N)\n",
                fra ? "FRA class-5 track" : "1.5-2 Hz 4 mm sweep", none.acc_rms, best_passive, best_c, best_force,
                sky.acc_rms, sky.force_rms, lqg.acc_rms, lqg.force_rms);
    EXPECT_LT(lqg.acc_rms, best_passive) << (fra ? "fra" : "sweep");
    EXPECT_LT(lqg.acc_rms, none.acc_rms) << (fra ? "fra" : "sweep");
  }
}

// The committed 200 kN tanh damper (data/dampers/mr200kn_tanh.toml), read here with a minimal
// line reader (control_test does not link the scenario loader): the seven polynomials and the
// [driver] and [integration] numbers.
dampers::MrTanhParams ReadMr200kN() {
  const std::string path = std::string(RTHS_SOURCE_DIR) + "/data/dampers/mr200kn_tanh.toml";
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "missing " << path;
  dampers::MrTanhParams p;
  std::map<std::string, dampers::CurrentPolynomial*> poly = {{"k1", &p.k1}, {"c1", &p.c1}, {"k2", &p.k2},
                                                             {"c2", &p.c2}, {"m", &p.m},   {"f0", &p.f0},
                                                             {"v0", &p.v0}};
  std::map<std::string, double*> num = {{"i_max_A", &p.driver.i_max},
                                        {"supply_V", &p.driver.supply_voltage},
                                        {"resistance_ohm", &p.driver.resistance},
                                        {"inductance_H", &p.driver.inductance},
                                        {"kp_V_per_A", &p.driver.kp},
                                        {"ki_V_per_As", &p.driver.ki},
                                        {"field_time_constant_s", &p.driver.field_time_constant},
                                        {"newton_tolerance", &p.newton_tolerance}};
  std::string line;
  int found = 0;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (line.empty() || line[0] == '#' || eq == std::string::npos) continue;
    std::string key = line.substr(0, eq);
    key.erase(key.find_last_not_of(' ') + 1);
    if (auto it = poly.find(key); it != poly.end()) {
      const auto lb = line.find('['), rb = line.find(']');
      std::string list = line.substr(lb + 1, rb - lb - 1);
      std::replace(list.begin(), list.end(), ',', ' ');
      std::istringstream ss(list);
      for (double& a : it->second->a) ss >> a;
      it->second->monotonicity = line.find("non_increasing") != std::string::npos
                                     ? dampers::Monotonicity::kNonIncreasing
                                     : dampers::Monotonicity::kNonDecreasing;
      ++found;
    } else if (auto jt = num.find(key); jt != num.end()) {
      std::istringstream ss(line.substr(eq + 1));
      ss >> *jt->second;
      ++found;
    } else if (key == "substeps" || key == "newton_max_iterations") {
      std::istringstream ss(line.substr(eq + 1));
      ss >> (key == "substeps" ? p.substeps : p.newton_max_iterations);
      ++found;
    }
  }
  EXPECT_EQ(found, 17) << path;
  return p;
}

struct CoupledStats {
  double acc_rms = 0.0, force_rms = 0.0;  // vehicle side
  double peak_rod_force = 0.0, peak_rate = 0.0, peak_stroke = 0.0, mean_current = 0.0;  // damper side
};

// Direct coupling of the vehicle and the 200 kN damper through the derived interface: damper
// stroke x = s_d (y_c − y_f), carbody force F_sd = −s F_rod (hybrid/rail_substructure.h), the measured force
// held over the step; `current` gives the coil command from y = [a_c, d, F_rod].
template <class Current>
CoupledStats RunCoupled(const std::vector<double>& yr, Current current, double settle_s) {
  const RailLqgSpec spec;
  const double s = kRailMr200kNForceScale, sd = kRailMr200kNStrokeScale;
  structures::RailVehicleLateral veh(spec.vehicle, kDt);
  dampers::HyperbolicTangentDamper damper(ReadMr200kN());
  const auto i0 = static_cast<std::size_t>(settle_s / kDt);
  CoupledStats st;
  double sa = 0.0, sf = 0.0, si = 0.0;
  std::size_t n = 0;
  double f_rod = 0.0;
  Motion m0{};
  for (std::size_t k = 0; k + 1 < yr.size(); ++k) {
    const double fsd = -s * f_rod;
    const double acc = (-spec.vehicle.secondary_stiffness * veh.DamperElongation() + fsd) / spec.vehicle.carbody_mass;
    const double i_cmd = current(std::vector<double>{acc, veh.DamperElongation(), f_rod});
    if (k >= i0) {
      sa += acc * acc;
      sf += fsd * fsd;
      si += i_cmd;
      ++n;
      st.peak_rod_force = std::max(st.peak_rod_force, std::abs(f_rod));
      st.peak_rate = std::max(st.peak_rate, std::abs(m0.v));
      st.peak_stroke = std::max(st.peak_stroke, std::abs(m0.x));
    }
    veh.Step(yr[k], yr[k + 1], fsd, fsd);
    const Motion m1{sd * veh.DamperElongation(), sd * veh.DamperElongationRate(), 0.0};
    damper.Advance(kDt, m0, m1, i_cmd);
    m0 = m1;
    f_rod = damper.force();
  }
  st.acc_rms = std::sqrt(sa / n);
  st.force_rms = std::sqrt(sf / n);
  st.mean_current = si / n;
  return st;
}

// The pieces of the composition put together with direct coupling on the FRA class-5 track:
// the derived scales keep the damper in the envelope they were derived for (peak stroke rate and
// rod force at the rated 225 kN, step 2-3 of the script), and clipped-optimal control beats both
// passive currents (seed 002: "the passive-on case usually performs very well and semi-active
// controllers can be judged on their ability to improve performance beyond this case").
TEST(RailClippedOptimal, DirectCouplingWith200kNDamperBeatsPassiveOffAndOn) {
  excitation::TrackIrregularitySpec ts;
  ts.duration = 30.0;
  const auto track = excitation::SynthesizeAlignment(ts);
  constexpr double kSettle = 5.0;
  const CoupledStats off = RunCoupled(track.y_r, [](const std::vector<double>&) { return 0.0; }, kSettle);
  const CoupledStats on = RunCoupled(track.y_r, [](const std::vector<double>&) { return 2.5; }, kSettle);
  auto ctl = MakeRailClippedOptimal(Spec());
  const CoupledStats co = RunCoupled(track.y_r, [&](const std::vector<double>& y) { return ctl->Update(y); }, kSettle);
  for (const auto& [name, r] : {std::pair{"passive-off", off}, std::pair{"passive-on", on}, std::pair{"clipped-optimal", co}}) {
    std::printf("%-16s a_c rms %.4f m/s^2, F_sd rms %.0f N | damper: peak |F| %.1f kN, peak rate %.3f m/s, "
                "peak stroke %.1f mm, mean current %.2f A\n",
                name, r.acc_rms, r.force_rms, r.peak_rod_force / 1e3, r.peak_rate, r.peak_stroke * 1e3, r.mean_current);
  }
  EXPECT_LT(co.acc_rms, off.acc_rms);
  EXPECT_LT(co.acc_rms, on.acc_rms);
  for (const CoupledStats& r : {off, on, co}) {
    // Within the Lehigh rig (scenarios/building_mr_benchmark.toml [lab.lehigh], seed 002):
    // velocity 1.0 m/s, stroke 292 mm, load cell 534 kN.
    EXPECT_LT(r.peak_rate, 1.0);
    EXPECT_LT(r.peak_stroke, 0.292);
    EXPECT_LT(r.peak_rod_force, 534e3);
  }
  // The force scale uses the damper's range: passive-on reaches more than half the rated 225 kN.
  EXPECT_GT(on.peak_rod_force, 0.5 * 225e3);
}

}  // namespace rail_clipped_optimal_test
}  // namespace rths::control
