// rths identification: damper model parameters fitted to force records (seed 003 "Parameter
// estimation of BMM").
//
// A force record is the motion imposed on the damper (x, v sampled every dt), the coil current
// (or other command) and the measured force. A candidate parameter vector θ builds a damper
// through a factory; the damper is driven through the record (motion linear between samples,
// command held over a sample interval, `substeps` Advance calls per interval) and the objective is
// the RMSE of seed 003 Eq. (15) over all records,
//     E_rmse(θ) = sqrt( Σ_records Σ_i (F_exp(i) − F_mod(i; θ))² / N ),
// optionally skipping the first `skip_s` seconds of each record (start-up transient).
//
// The optimizer is global then local, both from NLopt: a controlled random search with local
// mutation (CRS2-LM, Kaelo & Ali 2006; the seed uses a genetic algorithm: CRS2 is a population
// method of the same family with better convergence on smooth problems), or NLopt's evolution
// strategy ESCH, or ISRES, within the bounds, followed by BOBYQA from the best point. Parameters
// are optimized in unit-cube coordinates u ∈ [0, 1]: θ = lo + u (hi − lo), or
// θ = lo (hi/lo)^u for parameters marked logarithmic (positive ranges spanning decades).
// Deterministic for a given seed. Current-dependent parameters (seed 003 Table 3) are identified
// per current level and then smoothed by a least-squares polynomial in the current
// (FitPolynomial).
//
// Configure/analysis time only (allocates, may throw ConfigError for bad input).
#pragma once

#include <Eigen/Dense>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rths/dampers/damper.h"

namespace rths::identification {

struct ForceRecord {
  std::string name;
  double dt = 1e-3;             // s
  std::vector<double> x, v;     // imposed motion, m and m/s
  std::vector<double> command;  // current (A) or other command, held from sample i to i + 1
  std::vector<double> force;    // measured force, N
  // Throws ConfigError naming the record and the field when sizes differ or a value is non-finite.
  void Validate() const;
};

// Drives d through r's motion and command (d is Reset first; r.force is not used); returns the
// model force at every sample (the force at sample 0 is d's force after Reset).
std::vector<double> SimulateForce(dampers::Damper& d, const ForceRecord& r, int substeps = 1);

// Seed 003 Eq. (15) over samples from index `first` on.
double Rmse(const std::vector<double>& measured, const std::vector<double>& model,
            std::size_t first = 0);

struct FitParameter {
  std::string name;
  double lower = 0.0, upper = 1.0;
  bool logarithmic = false;  // requires 0 < lower
};

struct ForceFitOptions {
  std::string global = "crs2";  // crs2 | esch | isres | none
  int global_evaluations = 2000;
  int local_evaluations = 400;
  unsigned seed = 1;
  int substeps = 1;
  double skip_s = 0.0;
  std::vector<double> start;  // optional start point for the local search (θ), else the global best
  std::function<void(int evaluations, double best_rmse)> progress;
};

struct ForceFitResult {
  std::vector<double> params;
  double rmse = 0.0;         // N, Eq. (15) at params
  double global_rmse = 0.0;  // after the global phase
  int evaluations = 0;
};

using DamperFactory = std::function<std::unique_ptr<dampers::Damper>(const std::vector<double>& theta)>;

// Minimizes Eq. (15) over the records within the bounds. A factory may throw ConfigError for a
// parameter combination it rejects; such a point scores +inf.
ForceFitResult FitDamperToRecords(const DamperFactory& factory, const std::vector<ForceRecord>& records,
                                  const std::vector<FitParameter>& parameters, const ForceFitOptions& options);

// Least-squares polynomial c0 + c1 i + ... + c_d i^d through (current, value) pairs.
Eigen::VectorXd FitPolynomial(const std::vector<double>& current, const std::vector<double>& value, int degree);
double EvaluatePolynomial(const Eigen::VectorXd& c, double i);

}  // namespace rths::identification
