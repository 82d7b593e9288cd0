#include "rths/identification/first_order_model.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "rths/actuators/actuator.h"
#include "rths/actuators/rig_actuator.h"
#include "rths/actuators/sensors.h"
#include "rths/core/error.h"
#include "rths/dampers/damper.h"

namespace rths::identification {

namespace {

constexpr double kMinRate = 1e-3;  // bounds of g and p in the output-error search, 1/s
constexpr double kMaxRate = 1e5;

std::string Num(double v) { return std::to_string(v); }

// Continuous (g, p) from the ZOH coefficients (a, b); false when not a stable first-order model.
bool FromDiscrete(double a, double b, double dt, FirstOrderModel* m) {
  if (!(a > 0.0 && a < 1.0) || !std::isfinite(b)) return false;
  m->pole = -std::log(a) / dt;
  m->gain = m->pole * b / (1.0 - a);
  return std::isfinite(m->gain) && m->gain > 0.0;
}

// Sum of squared output errors of (g, p) over the record.
double OutputErrorCost(const FirstOrderModel& m, const std::vector<double>& r,
                       const std::vector<double>& x, double dt) {
  const double a = std::exp(-m.pole * dt);
  const double b = m.gain / m.pole * (1.0 - a);
  double xh = x[0], j = 0.0;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    xh = a * xh + b * r[k];
    const double e = x[k + 1] - xh;
    j += e * e;
  }
  return j;
}

struct OeContext {
  const std::vector<double>* r;
  const std::vector<double>* x;
  double dt;
  double scale;  // 1 / SST, so the cost is O(1)
  int count = 0;
};

double OeObjective(unsigned n, const double* theta, double* grad, void* data) {
  auto* c = static_cast<OeContext*>(data);
  ++c->count;
  const FirstOrderModel m{std::exp(theta[0]), std::exp(theta[1])};
  return c->scale * OutputErrorCost(m, *c->r, *c->x, c->dt);
}

}  // namespace

void SineSweepSpec::Validate(std::string_view file, std::string_view prefix, double dt) const {
  const std::string p(prefix);
  auto key = [&](const char* k) { return p.empty() ? std::string(k) : p + "." + k; };
  if (!(f0_hz >= 0.0) || !std::isfinite(f0_hz)) {
    throw ConfigError::At(file, key("f0_hz"), Num(f0_hz), "sweep start frequency", ">= 0");
  }
  if (!(f1_hz > f0_hz) || !std::isfinite(f1_hz)) {
    throw ConfigError::At(file, key("f1_hz"), Num(f1_hz), "sweep end frequency",
                          "> f0_hz = " + Num(f0_hz));
  }
  if (dt > 0.0 && !(f1_hz < 0.5 / dt)) {
    throw ConfigError::At(file, key("f1_hz"), Num(f1_hz), "at or above the Nyquist frequency",
                          "< " + Num(0.5 / dt) + " Hz");
  }
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    throw ConfigError::At(file, key("duration_s"), Num(duration_s), "sweep duration", "> 0");
  }
  if (!(amplitude_m > 0.0) || !std::isfinite(amplitude_m)) {
    throw ConfigError::At(file, key("amplitude_mm"), Num(amplitude_m * 1e3), "sweep amplitude",
                          "> 0");
  }
  if (!(taper_s >= 0.0) || !(taper_s <= 0.5 * duration_s)) {
    throw ConfigError::At(file, key("taper_s"), Num(taper_s), "taper out of range",
                          "0 <= taper_s <= duration_s / 2");
  }
}

std::vector<double> SineSweep(const SineSweepSpec& s, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw ConfigError::At("", "dt", Num(dt), "sweep sample step", "> 0");
  }
  s.Validate({}, "identification", dt);
  const long n = std::lround(s.duration_s / dt);
  const double sweep_rate = (s.f1_hz - s.f0_hz) / s.duration_s;  // Hz/s
  std::vector<double> r(static_cast<std::size_t>(n + 1));
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    double w = 1.0;
    if (s.taper_s > 0.0) {
      if (t < s.taper_s) w = 0.5 * (1.0 - std::cos(std::numbers::pi * t / s.taper_s));
      const double te = s.duration_s - t;
      if (te < s.taper_s)
        w = 0.5 * (1.0 - std::cos(std::numbers::pi * std::max(te, 0.0) / s.taper_s));
    }
    r[static_cast<std::size_t>(k)] =
        s.amplitude_m * w *
        std::sin(2.0 * std::numbers::pi * (s.f0_hz * t + 0.5 * sweep_rate * t * t));
  }
  return r;
}

std::vector<double> SimulateFirstOrder(const FirstOrderModel& m, const std::vector<double>& r,
                                       double dt, double x0) {
  std::vector<double> x(r.size());
  if (r.empty()) return x;
  const double a = std::exp(-m.pole * dt);
  const double b = m.pole > 0.0 ? m.gain / m.pole * (1.0 - a) : m.gain * dt;
  x[0] = x0;
  for (std::size_t k = 0; k + 1 < r.size(); ++k) x[k + 1] = a * x[k] + b * r[k];
  return x;
}

FirstOrderFit FitFirstOrder(const std::vector<double>& r, const std::vector<double>& x,
                            double dt) {
  if (r.size() != x.size()) {
    throw ConfigError::At("", "response", std::to_string(x.size()) + " samples",
                          "command and response lengths differ",
                          std::to_string(r.size()) + " samples, as the command");
  }
  if (r.size() < 3) {
    throw ConfigError::At("", "command", std::to_string(r.size()) + " samples",
                          "too short to fit", ">= 3 samples");
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw ConfigError::At("", "dt", Num(dt), "sample step", "> 0");
  }
  // Stage 1: equation error, x_k+1 = a x_k + b r_k.
  double sxx = 0, sxr = 0, srr = 0, syx = 0, syr = 0;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    sxx += x[k] * x[k];
    sxr += x[k] * r[k];
    srr += r[k] * r[k];
    syx += x[k + 1] * x[k];
    syr += x[k + 1] * r[k];
  }
  if (!(srr > 0.0) || !std::isfinite(srr + sxx)) {
    throw ConfigError::At("", "command", "", "carries no excitation (all zero or not finite)");
  }
  FirstOrderFit fit;
  const double det = sxx * srr - sxr * sxr;
  bool ls_ok = false;
  if (std::abs(det) > 1e-300) {
    const double a = (syx * srr - syr * sxr) / det;
    const double b = (syr * sxx - syx * sxr) / det;
    ls_ok = FromDiscrete(a, b, dt, &fit.equation_error_model);
  }
  // Stage 2: output error from the stage-1 estimate.
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double sst = 0.0;
  for (double v : x) sst += (v - mean) * (v - mean);
  OeContext ctx{&r, &x, dt, sst > 0.0 ? 1.0 / sst : 1.0};
  FirstOrderModel start =
      ls_ok ? fit.equation_error_model
            : FirstOrderModel{2 * std::numbers::pi * 5.0, 2 * std::numbers::pi * 5.0};
  std::vector<double> theta = {std::log(std::clamp(start.gain, kMinRate, kMaxRate)),
                               std::log(std::clamp(start.pole, kMinRate, kMaxRate))};
  nlopt::opt opt(nlopt::LN_BOBYQA, 2);
  opt.set_lower_bounds({std::log(kMinRate), std::log(kMinRate)});
  opt.set_upper_bounds({std::log(kMaxRate), std::log(kMaxRate)});
  opt.set_min_objective(OeObjective, &ctx);
  opt.set_xtol_rel(1e-12);
  opt.set_ftol_rel(1e-15);
  opt.set_maxeval(4000);
  opt.set_initial_step({0.05, 0.05});
  double j = 0.0;
  try {
    opt.optimize(theta, j);
  } catch (const std::exception&) {
    // BOBYQA stops with an exception on roundoff-limited progress; theta is its best point.
  }
  fit.model = {std::exp(theta[0]), std::exp(theta[1])};
  fit.evaluations = ctx.count;
  const double sse = OutputErrorCost(fit.model, r, x, dt);
  fit.rms_error_m = std::sqrt(sse / static_cast<double>(x.size()));
  fit.r_squared = sst > 0.0 ? 1.0 - sse / sst : 0.0;
  return fit;
}

std::vector<double> DriveTransferSystem(actuators::Actuator& actuator, dampers::Damper* specimen,
                                        actuators::DisplacementSensor* lvdt, std::size_t n, double dt,
                                        const std::function<double(std::size_t, double)>& command,
                                        std::string_view what) {
  std::vector<double> x(n);
  if (n == 0) return x;
  // A RigActuator co-simulates the specimen at its substep rate (rig_actuator.h) for the run.
  auto* rig = dynamic_cast<actuators::RigActuator*>(&actuator);
  dampers::Damper* previous = rig ? rig->specimen() : nullptr;
  const bool cosim = rig && specimen;
  if (cosim) rig->AttachSpecimen(specimen);
  struct Restore {
    actuators::RigActuator* rig;
    dampers::Damper* previous;
    bool on;
    ~Restore() {
      if (on) rig->AttachSpecimen(previous);
    }
  } restore{rig, previous, cosim};
  actuator.Reset();
  if (specimen) specimen->Reset();
  if (lvdt) lvdt->Reset();
  Motion m = actuator.motion();
  double force = 0.0;
  x[0] = lvdt ? lvdt->Measure(m.x) : m.x;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    actuator.Advance(dt, command(k, x[k]), force, specimen ? specimen->current() : 0.0);
    const Motion m1 = actuator.motion();
    if (specimen) {
      if (!cosim) specimen->Advance(dt, m, m1, 0.0);
      force = specimen->force();
      if (!specimen->healthy()) {
        throw ConfigError::At("", "identification", "t = " + Num((k + 1) * dt) + " s",
                              "the specimen model failed during " + std::string(what));
      }
    }
    m = m1;
    if (!std::isfinite(m.x)) {
      throw ConfigError::At("", "identification", "t = " + Num((k + 1) * dt) + " s",
                            "the actuator response diverged during " + std::string(what));
    }
    x[k + 1] = lvdt ? lvdt->Measure(m.x) : m.x;
  }
  return x;
}

FirstOrderFit IdentifyTransferSystem(actuators::Actuator& actuator, dampers::Damper* specimen,
                                     actuators::DisplacementSensor* lvdt,
                                     const SineSweepSpec& spec, double dt) {
  std::vector<double> r = SineSweep(spec, dt);
  std::vector<double> x =
      DriveTransferSystem(actuator, specimen, lvdt, r.size(), dt, [&](std::size_t k, double) { return r[k]; });
  FirstOrderFit fit = FitFirstOrder(r, x, dt);
  fit.command = std::move(r);
  fit.response = std::move(x);
  fit.dt = dt;
  return fit;
}

}  // namespace rths::identification
