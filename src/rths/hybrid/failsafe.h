// rths hybrid: the failsafe that stops a test when a limit is crossed or the loop goes unstable.
//
// Checked once per loop step, allocation-free:
//   - limits: |actuator displacement| ≤ stroke, |actuator velocity| ≤ velocity, |measured force|
//     ≤ force (specimen scale), |any structural displacement| ≤ response;
//   - the actuator's capacity envelope (actuators/performance_envelope.h): the utilization
//     U = |F|/F_max + (v/v_max)² above `envelope_limit` (off unless envelope_force_N and
//     envelope_velocity_mps are both set);
//   - non-finite values anywhere in the checked signals;
//   - instability: the peak of the interface tracking error |x_m − x_t| and the peak of the
//     structural response max_i |x_i| are taken over consecutive windows of `window_s`; the test
//     is stopped when either peak grows by at least `growth_factor` for `growth_windows`
//     consecutive windows while above its floor (error_floor_m, response_floor_m). Sustained
//     exponential growth is what a delay-induced instability looks like; an earthquake's build-up
//     is bounded and does not keep multiplying window after window.
// The trip reason is one of the summary.json stop.reason values: failsafe:stroke,
// failsafe:velocity, failsafe:force, failsafe:envelope, failsafe:response, failsafe:nonfinite,
// failsafe:instability. The real-time and lab modes add failsafe:overrun (the executive's
// consecutive-overrun abort) and failsafe:link (the lab link lost).
#pragma once

#include <cstdint>
#include <limits>
#include <string_view>

namespace rths::hybrid {

struct FailsafeConfig {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double stroke_m = kInf;
  double velocity_mps = kInf;
  double force_N = kInf;
  double response_m = kInf;
  double envelope_force_N = kInf;      // F_max of the capacity envelope
  double envelope_velocity_mps = kInf; // v_max of the capacity envelope
  double envelope_limit = 1.0;         // trip when U exceeds it
  bool detect_instability = true;
  double window_s = 0.5;
  double growth_factor = 1.5;
  int growth_windows = 6;
  double error_floor_m = 1e-3;
  double response_floor_m = 0.05;
};

enum class Trip : std::uint8_t { kNone, kStroke, kVelocity, kForce, kEnvelope, kResponse, kNonFinite, kInstability };

std::string_view TripReason(Trip t);  // "failsafe:stroke", ...; "" for kNone

class Failsafe {
 public:
  Failsafe() = default;
  Failsafe(const FailsafeConfig& c, double dt);
  void Reset();
  // One step's signals. Returns the first trip found (kNone when all is well).
  Trip Check(double actuator_x, double actuator_v, double measured_force, double tracking_error,
             double response_max_abs) noexcept;
  const FailsafeConfig& config() const { return c_; }

 private:
  struct GrowthWatch {
    double floor = 0, current = 0, previous = -1;
    int growing = 0;
    // Returns true when the watched peak has grown for `need` consecutive windows.
    bool EndWindow(double factor, int need) noexcept;
  };
  FailsafeConfig c_;
  std::int64_t window_steps_ = 1, in_window_ = 0;
  GrowthWatch error_, response_;
};

}  // namespace rths::hybrid
