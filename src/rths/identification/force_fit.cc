#include "rths/identification/force_fit.h"

#include <fmt/format.h>
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "rths/core/error.h"

namespace rths::identification {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<double> FromUnit(const std::vector<FitParameter>& ps, const std::vector<double>& u) {
  std::vector<double> t(ps.size());
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const double uk = std::clamp(u[k], 0.0, 1.0);
    t[k] = ps[k].logarithmic ? ps[k].lower * std::pow(ps[k].upper / ps[k].lower, uk)
                             : ps[k].lower + uk * (ps[k].upper - ps[k].lower);
  }
  return t;
}

std::vector<double> ToUnit(const std::vector<FitParameter>& ps, const std::vector<double>& t) {
  std::vector<double> u(ps.size());
  for (std::size_t k = 0; k < ps.size(); ++k) {
    u[k] = ps[k].logarithmic ? std::log(t[k] / ps[k].lower) / std::log(ps[k].upper / ps[k].lower)
                             : (t[k] - ps[k].lower) / (ps[k].upper - ps[k].lower);
    u[k] = std::clamp(u[k], 0.0, 1.0);
  }
  return u;
}

struct Problem {
  const DamperFactory* factory;
  const std::vector<ForceRecord>* records;
  const std::vector<FitParameter>* params;
  const ForceFitOptions* options;
  int evaluations = 0;
  double best = kInf;
  std::vector<double> best_theta;

  double Objective(const std::vector<double>& u) {
    ++evaluations;
    const std::vector<double> theta = FromUnit(*params, u);
    double sum = 0.0;
    std::size_t n = 0;
    try {
      std::unique_ptr<dampers::Damper> d = (*factory)(theta);
      for (const ForceRecord& r : *records) {
        const std::vector<double> f = SimulateForce(*d, r, options->substeps);
        const std::size_t first = static_cast<std::size_t>(std::lround(options->skip_s / r.dt));
        for (std::size_t i = first; i < f.size(); ++i) {
          const double e = r.force[i] - f[i];
          sum += e * e;
        }
        n += f.size() > first ? f.size() - first : 0;
        if (!d->healthy()) return kInf;
      }
    } catch (const ConfigError&) {
      return kInf;
    }
    const double rmse = n ? std::sqrt(sum / static_cast<double>(n)) : kInf;
    const double value = std::isfinite(rmse) ? rmse : kInf;
    if (value < best) {
      best = value;
      best_theta = theta;
    }
    if (options->progress && evaluations % 50 == 0) options->progress(evaluations, best);
    return value;
  }
};

double NloptObjective(const std::vector<double>& u, std::vector<double>& grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  const double v = static_cast<Problem*>(data)->Objective(u);
  return std::isfinite(v) ? v : 1e300;
}

}  // namespace

void ForceRecord::Validate() const {
  const std::string where = name.empty() ? std::string("force record") : name;
  const std::size_t n = force.size();
  if (!(dt > 0) || !std::isfinite(dt)) throw ConfigError::At(where, "dt", fmt::format("{}", dt), "must be a positive time step (s)");
  if (n < 2) throw ConfigError::At(where, "force", fmt::format("{} samples", n), "needs at least 2 samples");
  for (auto [vec, key] : {std::pair{&x, "x"}, {&v, "v"}, {&command, "command"}, {&force, "force"}}) {
    if (vec->size() != n)
      throw ConfigError::At(where, key, fmt::format("{} samples", vec->size()),
                            fmt::format("must have as many samples as force ({})", n));
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite((*vec)[i]))
        throw ConfigError::At(where, fmt::format("{}[{}]", key, i), fmt::format("{}", (*vec)[i]), "is not finite");
  }
}

std::vector<double> SimulateForce(dampers::Damper& d, const ForceRecord& r, int substeps) {
  // The motion and command define the run (the measured force may not be there yet).
  const std::size_t n = std::min({r.x.size(), r.v.size(), r.command.size()});
  std::vector<double> out(n);
  d.Reset();
  if (n == 0) return out;
  out[0] = d.force();
  const double h = r.dt / substeps;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Motion a{r.x[i], r.v[i], 0.0}, b{r.x[i + 1], r.v[i + 1], 0.0};
    for (int j = 0; j < substeps; ++j)
      d.Advance(h, Lerp(a, b, static_cast<double>(j) / substeps), Lerp(a, b, static_cast<double>(j + 1) / substeps),
                r.command[i]);
    out[i + 1] = d.force();
  }
  return out;
}

double Rmse(const std::vector<double>& measured, const std::vector<double>& model, std::size_t first) {
  const std::size_t n = std::min(measured.size(), model.size());
  if (n <= first) return kInf;
  double s = 0;
  for (std::size_t i = first; i < n; ++i) s += (measured[i] - model[i]) * (measured[i] - model[i]);
  return std::sqrt(s / static_cast<double>(n - first));
}

ForceFitResult FitDamperToRecords(const DamperFactory& factory, const std::vector<ForceRecord>& records,
                                  const std::vector<FitParameter>& parameters, const ForceFitOptions& o) {
  if (records.empty()) throw ConfigError("FitDamperToRecords: no force records");
  for (const ForceRecord& r : records) r.Validate();
  if (parameters.empty()) throw ConfigError("FitDamperToRecords: no parameters to fit");
  for (const FitParameter& p : parameters) {
    if (!(p.lower < p.upper) || !std::isfinite(p.lower) || !std::isfinite(p.upper))
      throw ConfigError::At("force fit", p.name, fmt::format("[{}, {}]", p.lower, p.upper), "bounds must satisfy lower < upper");
    if (p.logarithmic && !(p.lower > 0))
      throw ConfigError::At("force fit", p.name, fmt::format("[{}, {}]", p.lower, p.upper),
                            "a logarithmic parameter needs lower > 0");
  }
  if (o.substeps < 1) throw ConfigError::At("force fit", "substeps", fmt::format("{}", o.substeps), "must be >= 1");
  Problem pr{&factory, &records, &parameters, &o, 0, kInf, {}};
  const unsigned dim = static_cast<unsigned>(parameters.size());
  const std::vector<double> lo(dim, 0.0), hi(dim, 1.0);
  std::vector<double> u(dim, 0.5);
  ForceFitResult res;

  nlopt::srand(o.seed);
  if (o.global != "none") {
    nlopt::algorithm alg = o.global == "crs2"   ? nlopt::GN_CRS2_LM
                           : o.global == "esch" ? nlopt::GN_ESCH
                           : o.global == "isres" ? nlopt::GN_ISRES
                                                 : throw ConfigError::At("force fit", "global", o.global, "unknown optimizer",
                                                                         "crs2, esch, isres, none");
    nlopt::opt g(alg, dim);
    g.set_lower_bounds(lo);
    g.set_upper_bounds(hi);
    g.set_min_objective(NloptObjective, &pr);
    g.set_maxeval(std::max(1, o.global_evaluations));
    double f = 0;
    try {
      g.optimize(u, f);
    } catch (const nlopt::roundoff_limited&) {
    } catch (const nlopt::forced_stop&) {
    }
    res.global_rmse = pr.best;
    if (!pr.best_theta.empty()) u = ToUnit(parameters, pr.best_theta);
  }
  if (!o.start.empty()) {
    if (o.start.size() != dim)
      throw ConfigError::At("force fit", "start", fmt::format("{} values", o.start.size()),
                            fmt::format("must have one value per parameter ({})", dim));
    if (o.global == "none") u = ToUnit(parameters, o.start);
  }
  if (o.local_evaluations > 0) {
    nlopt::opt l(nlopt::LN_BOBYQA, dim);
    l.set_lower_bounds(lo);
    l.set_upper_bounds(hi);
    l.set_min_objective(NloptObjective, &pr);
    l.set_maxeval(o.local_evaluations);
    l.set_initial_step(0.05);
    l.set_xtol_rel(1e-8);
    double f = 0;
    try {
      l.optimize(u, f);
    } catch (const nlopt::roundoff_limited&) {
    } catch (const nlopt::forced_stop&) {
    } catch (const std::invalid_argument&) {
    }
  }
  if (pr.best_theta.empty()) throw ConfigError("FitDamperToRecords: no parameter set gave a finite RMSE");
  res.params = pr.best_theta;
  res.rmse = pr.best;
  res.evaluations = pr.evaluations;
  if (o.global == "none") res.global_rmse = res.rmse;
  return res;
}

Eigen::VectorXd FitPolynomial(const std::vector<double>& current, const std::vector<double>& value, int degree) {
  if (current.size() != value.size() || degree < 0 || current.size() < static_cast<std::size_t>(degree) + 1)
    throw ConfigError(fmt::format("FitPolynomial: {} currents, {} values, degree {}: need equal sizes and at least "
                                  "degree + 1 points", current.size(), value.size(), degree));
  Eigen::MatrixXd a(current.size(), degree + 1);
  Eigen::VectorXd b(current.size());
  for (std::size_t r = 0; r < current.size(); ++r) {
    double p = 1.0;
    for (int c = 0; c <= degree; ++c, p *= current[r]) a(r, c) = p;
    b(r) = value[r];
  }
  return a.colPivHouseholderQr().solve(b);
}

double EvaluatePolynomial(const Eigen::VectorXd& c, double i) {
  double s = 0.0;
  for (Eigen::Index k = c.size() - 1; k >= 0; --k) s = s * i + c(k);
  return s;
}

}  // namespace rths::identification
