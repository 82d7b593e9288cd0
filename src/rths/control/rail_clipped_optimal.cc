#include "rths/control/rail_clipped_optimal.h"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "rths/control/semi_active.h"
#include "rths/core/error.h"

namespace rths::control {
namespace {

void RequirePositive(std::string_view key, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw ConfigError::At("control/rail_clipped_optimal", key, std::to_string(value), "out of range",
                          "finite and > 0");
  }
}

void Validate(const RailLqgSpec& s) {
  s.vehicle.Validate("control/rail_clipped_optimal", "vehicle");
  RequirePositive("force_scale", s.force_scale);
  RequirePositive("accel_weight", s.accel_weight);
  RequirePositive("force_weight", s.force_weight);
  RequirePositive("accelerometer_noise", s.accelerometer_noise);
  RequirePositive("stroke_noise", s.stroke_noise);
  RequirePositive("track.k", s.track.k);
  RequirePositive("track.a_m2_rad_per_m", s.track.a_m2_rad_per_m);
  RequirePositive("track.omega_c", s.track.omega_c);
  RequirePositive("track.wavelength_max", s.track.wavelength_max);
  RequirePositive("dt", s.dt);
}

// Eq. (19) with the track shaping filter, built from the parameters (not from
// structures::RailVehicleLateral, so that a test can compare the two).
void BuildModel(const RailLqgSpec& s, RailLqgDesign& d) {
  const auto& p = s.vehicle;
  const double mc = p.carbody_mass, mf = p.frame_mass, mw = p.wheelset_mass;
  const double ks = p.secondary_stiffness, kp = p.primary_stiffness, kg = p.gravity_stiffness;
  const double cw = 2.0 * p.creep_coefficient / p.speed;
  d.omega_c = p.speed * s.track.omega_c;
  d.omega_min = 2.0 * std::numbers::pi * p.speed / s.track.wavelength_max;
  d.track_intensity = std::numbers::pi * s.track.k * s.track.a_m2_rad_per_m * d.omega_c * d.omega_c * p.speed;
  Eigen::MatrixXd& a = d.a;
  a = Eigen::MatrixXd::Zero(8, 8);
  a(0, 3) = a(1, 4) = a(2, 5) = 1.0;
  a(3, 0) = -ks / mc;
  a(3, 1) = ks / mc;
  a(4, 0) = ks / mf;
  a(4, 1) = -(ks + kp) / mf;
  a(4, 2) = kp / mf;
  a(5, 1) = kp / mw;
  a(5, 2) = -(kp + kg) / mw;
  a(5, 5) = -cw / mw;
  a(5, 6) = kg / mw;  // the track y_r on the wheelset
  a(6, 6) = -d.omega_min;
  a(6, 7) = 1.0;
  a(7, 7) = -d.omega_c;
  d.b_f = Eigen::VectorXd::Zero(8);
  d.b_f(3) = 1.0 / mc;
  d.b_f(4) = -1.0 / mf;
  d.b_w = Eigen::VectorXd::Zero(8);
  d.b_w(7) = 1.0;
  d.c_meas = Eigen::MatrixXd::Zero(2, 8);
  d.c_meas.row(0) = a.row(3);  // a_c without the force
  d.c_meas(1, 0) = 1.0;
  d.c_meas(1, 1) = -1.0;
  d.d_meas = Eigen::VectorXd::Zero(2);
  d.d_meas(0) = 1.0 / mc;
}

}  // namespace

RailLqgDesign DesignRailLqg(const RailLqgSpec& spec) {
  Validate(spec);
  RailLqgDesign d;
  d.dt = spec.dt;
  d.force_scale = spec.force_scale;
  BuildModel(spec, d);
  constexpr int nx = RailLqgDesign::kStates;

  // Kalman filter: track white noise W, measurement noise σ² dt on a_c and d.
  d.v_meas = Eigen::MatrixXd::Zero(2, 2);
  d.v_meas(0, 0) = spec.accelerometer_noise * spec.accelerometer_noise * spec.dt;
  d.v_meas(1, 1) = spec.stroke_noise * spec.stroke_noise * spec.dt;
  const Eigen::MatrixXd w = d.track_intensity * d.b_w * d.b_w.transpose();
  d.kalman_care = SolveFilterCare(d.a, d.c_meas, w, d.v_meas, "rail kalman");
  d.kalman_gain = d.kalman_care.p * d.c_meas.transpose() * d.v_meas.inverse();

  // LQR on a_c = C_z z + D_z F_sd, cross term kept.
  d.c_z = d.c_meas.row(0);
  d.d_z = d.d_meas(0);
  const double q = spec.accel_weight;
  const Eigen::MatrixXd qz = q * d.c_z.transpose() * d.c_z;
  Eigen::MatrixXd rz(1, 1);
  rz(0, 0) = spec.force_weight + q * d.d_z * d.d_z;
  const Eigen::MatrixXd nz = q * d.d_z * d.c_z.transpose();
  d.lqr_care = SolveCare(d.a, d.b_f, qz, rz, nz, "rail lqr");
  d.lqr_gain = (d.b_f.transpose() * d.lqr_care.p + nz.transpose()) / rz(0, 0);

  // Observer with inputs [a_c, d, F_sd], exact ZOH.
  d.observer_a = d.a - d.kalman_gain * d.c_meas;
  d.observer_b.resize(nx, 3);
  d.observer_b.leftCols(2) = d.kalman_gain;
  d.observer_b.col(2) = d.b_f - d.kalman_gain * d.d_meas;
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(nx + 3, nx + 3);
  aug.topLeftCorner(nx, nx) = d.observer_a * spec.dt;
  aug.topRightCorner(nx, 3) = d.observer_b * spec.dt;
  const Eigen::MatrixXd e = aug.exp();
  d.phi = e.topLeftCorner(nx, nx);
  d.gamma = e.topRightCorner(nx, 3);
  if (!d.phi.allFinite() || !d.gamma.allFinite()) {
    throw ConfigError::At("control/rail_clipped_optimal", "dt", std::to_string(spec.dt),
                          "observer discretization is not finite");
  }
  d.gamma_y = d.gamma;
  d.gamma_y.col(2) *= -spec.force_scale;  // F_sd = −s F_rod
  return d;
}

RailClippedOptimalController::RailClippedOptimalController(std::string name,
                                                           std::shared_ptr<const RailLqgDesign> design,
                                                           double max_current)
    : name_(std::move(name)),
      design_(std::move(design)),
      zhat_(Eigen::VectorXd::Zero(RailLqgDesign::kStates)),
      next_(Eigen::VectorXd::Zero(RailLqgDesign::kStates)) {
  if (!(max_current > 0.0) || !std::isfinite(max_current)) {
    throw ConfigError::At("control/" + name_, "max_current", std::to_string(max_current), "out of range",
                          "finite and > 0 A");
  }
  gains_ = LiveGainSet(
      name_, {{"max_current", "A", "i_max of Eq. (19): the current when the clipped-optimal condition holds",
               max_current, 0.0, std::max(kLiveCurrentLimit, max_current)},
              {"desired_force_scale", "1",
               "multiplier on the LQG desired damper force, i.e. on the LQR gain (1: as designed; 0: current off)",
               1.0, 0.0, kMaxDesiredForceScale}});
}

void RailClippedOptimalController::Reset() {
  zhat_.setZero();
  next_.setZero();
  desired_ = 0.0;
  faults_ = 0;
}

double RailClippedOptimalController::Update(std::span<const double> y) noexcept {
  constexpr auto ny = static_cast<std::size_t>(RailLqgDesign::kMeasurements);
  bool ok = y.size() == ny;
  for (std::size_t i = 0; ok && i < ny; ++i) ok = std::isfinite(y[i]);
  if (!ok) {
    ++faults_;
    return 0.0;
  }
  // Damper side: F_rod,d = −F_d / s (hybrid/rail_substructure.h: the carbody feels −s × the rod force; InterfaceScaling::ToSpecimenForce).
  desired_ = gains_.Value(1) * (-DesiredVehicleForce() / design_->force_scale);
  const double command = ClippedOptimalCurrent(desired_, y[2], gains_.Value(0));
  const Eigen::Map<const Eigen::Vector3d> ym(y.data());
  next_.noalias() = design_->phi * zhat_;
  next_.noalias() += design_->gamma_y * ym;
  zhat_.swap(next_);
  return command;
}

std::unique_ptr<Controller> MakeRailClippedOptimal(const RailLqgSpec& spec, double max_current,
                                                   std::string name) {
  auto design = std::make_shared<const RailLqgDesign>(DesignRailLqg(spec));
  return std::make_unique<RailClippedOptimalController>(std::move(name), std::move(design), max_current);
}

}  // namespace rths::control
