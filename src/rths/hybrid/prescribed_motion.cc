#include "rths/hybrid/prescribed_motion.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rths::hybrid {

namespace {

// Linear interpolation of the record; v is the slope of the sample interval.
Motion RecordAt(const std::vector<double>& rt, const std::vector<double>& rx, double t) noexcept {
  const auto it = std::upper_bound(rt.begin(), rt.end(), t);
  const std::size_t b = std::clamp<std::size_t>(static_cast<std::size_t>(it - rt.begin()), 1, rt.size() - 1);
  const double h = rt[b] - rt[b - 1], v = (rx[b] - rx[b - 1]) / h;
  const double s01 = std::clamp((t - rt[b - 1]) / h, 0.0, 1.0);
  return Motion{rx[b - 1] + s01 * (rx[b] - rx[b - 1]), v, 0.0};
}

// x = X tri(f t): 0 → X over T/4, → −X at 3T/4, → 0 at T; v = ±4 X f.
Motion TriangularAt(double X, double f, double t) noexcept {
  const double ph = t * f - std::floor(t * f);
  const double v = 4.0 * X * f;
  if (ph < 0.25) return Motion{4.0 * X * ph, v, 0.0};
  if (ph < 0.75) return Motion{X * (2.0 - 4.0 * ph), -v, 0.0};
  return Motion{X * (4.0 * ph - 4.0), v, 0.0};
}

// x = a(t) X sin(ω t), a = (1 − cos(π t / t_r))/2 during the ramp, 1 after:
// v = X (a' sin + a ω cos), acc = X (a'' sin + 2 a' ω cos − a ω² sin).
Motion SineAt(double X, double f, int ramp_cycles, double t) noexcept {
  const double w = 2 * std::numbers::pi * f, t_ramp = ramp_cycles / f;
  double a = 1.0, da = 0.0, dda = 0.0;
  if (t < t_ramp) {
    const double pi = std::numbers::pi;
    a = 0.5 * (1 - std::cos(pi * t / t_ramp));
    da = 0.5 * pi / t_ramp * std::sin(pi * t / t_ramp);
    dda = 0.5 * (pi / t_ramp) * (pi / t_ramp) * std::cos(pi * t / t_ramp);
  }
  const double s = std::sin(w * t), c = std::cos(w * t);
  return Motion{a * X * s, X * (da * s + a * w * c), X * (dda * s + 2.0 * da * w * c - a * w * w * s)};
}

}  // namespace

Motion MotionProfile::At(double t) const noexcept {
  switch (shape) {
    case Shape::kRecord: return RecordAt(record_t_s, record_x_m, t);
    case Shape::kTriangular: return TriangularAt(amplitude_m, frequency_hz, t);
    case Shape::kSine: break;
  }
  return SineAt(amplitude_m, frequency_hz, ramp_cycles, t);
}

PrescribedMotion::PrescribedMotion(MotionProfile profile, TimeBase time) : profile_(std::move(profile)), time_(time) {
  if (profile_.shape == MotionProfile::Shape::kRecord) {
    if (profile_.record_t_s.size() < 2 || profile_.record_t_s.size() != profile_.record_x_m.size())
      throw std::invalid_argument("PrescribedMotion: a record needs at least 2 samples and as many times as displacements");
  } else {
    if (!(profile_.frequency_hz > 0.0)) throw std::invalid_argument("PrescribedMotion: frequency_hz must be positive");
    if (!(profile_.amplitude_m >= 0.0)) throw std::invalid_argument("PrescribedMotion: amplitude_m must be >= 0");
    if (profile_.ramp_cycles < 0) throw std::invalid_argument("PrescribedMotion: ramp_cycles < 0");
  }
  Reset();
}

void PrescribedMotion::DeclareChannels(Recording& rec) {
  ch_x_ = rec.Add("xm", "m", "imposed damper displacement");
  ch_v_ = rec.Add("vm", "m/s", "imposed damper velocity");
}

void PrescribedMotion::Record(Recording& rec, Tick) const noexcept {
  rec.Set(ch_x_, m_.x);
  rec.Set(ch_v_, m_.v);
}

void HeldCurrent::DeclareChannels(Recording& rec) { ch_ = rec.Add("i_cmd", "A", "damper command"); }

LoopChannels CharacterizationChannels() {
  LoopChannels c;
  c.target = c.command = c.measured = c.velocity = c.safe_ramp = {};
  c.force_true = {"fd", "damper force"};
  c.force_measured = {"fm", "measured damper force"};
  c.coil_current = {"i_coil", "damper coil current"};
  return c;
}

}  // namespace rths::hybrid
