#include "stability_cmd.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <utility>

#include "rths/analysis/dde_stability.h"
#include "rths/analysis/phase_delay.h"
#include "rths/core/error.h"
#include "rths/scenario/kinds.h"
#include "rths/scenario/rotor_stability.h"
#include "rths/scenario/scenario.h"
#include "rths/scenario/table_reader.h"

namespace rths::apps {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct PhaseRequest {
  analysis::TransferFunction g;
  double frequency_hz = 0.0;
};

toml::table ParseStabilityFile(const std::string& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw ConfigError(fmt::format("{}: file not found", file));
  if (fs::is_directory(file, ec)) {
    throw ConfigError(fmt::format("{}: is a directory, expected a .toml file with a [dde] table", file));
  }
  try {
    return toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw ConfigError(
        fmt::format("{}:{}:{}: TOML syntax error: {}", file, b.line, b.column, e.description()));
  }
}

// A scenario (a blade and a damper) instead of explicit matrices: its kind's model.
int ScenarioStability(const std::string& file, bool as_json, std::ostream& out) {
  const scenario::Scenario sc = scenario::LoadScenario(file);
  const scenario::StabilityModel model = scenario::StabilityModelOf(sc);
  if (!model)
    throw ConfigError::At(file, "kind", fmt::format("\"{}\"", sc.root["kind"].value_or(std::string())),
                          "has no delay-stability model: rths stability reads a [dde] table or a "
                          "rotor-blade scenario",
                          scenario::KindNames([](const scenario::Kind& k) { return k.stability != nullptr; }));
  const scenario::StabilityReport r = model(sc);
  if (as_json)
    out << r.json.dump(2) << "\n";
  else
    out << file << ": " << r.text;
  return 0;
}

// [dde]: the matrices of M x'' + C x' + K x + Cd x'(t - tau) + Kd x(t - tau) = 0, checked.
analysis::DelaySystem ReadDelaySystem(scenario::TableReader& root, analysis::DdeStabilityOptions& opt) {
  scenario::TableReader dde = root.Sub("dde");
  if (!dde.present()) root.Fail("dde", "must be a table", "[dde] with M, K, C, Cd, Kd");
  analysis::DelaySystem sys;
  sys.M = dde.Matrix("M");
  sys.K = dde.Matrix("K");
  sys.C = dde.Matrix("C");
  sys.Cd = dde.Matrix("Cd");
  sys.Kd = dde.Matrix("Kd");
  opt.grid_points = static_cast<int>(dde.Integer("grid_points", opt.grid_points, 10, 1000000));
  opt.chebyshev_nodes =
      static_cast<int>(dde.Integer("chebyshev_nodes", opt.chebyshev_nodes, 2, 400));
  if (sys.M.size() == 0) dde.Fail("M", "missing", "n x n symmetric positive definite matrix, kg");
  if (sys.K.size() == 0) dde.Fail("K", "missing", "n x n symmetric matrix, N/m");
  const Eigen::Index n = sys.M.rows();
  if (sys.M.cols() != n) {
    dde.Fail("M", fmt::format("is {}x{}, must be square", sys.M.rows(), sys.M.cols()), "n x n");
  }
  const std::pair<const char*, const Eigen::MatrixXd*> others[] = {
      {"K", &sys.K}, {"C", &sys.C}, {"Cd", &sys.Cd}, {"Kd", &sys.Kd}};
  for (const auto& [key, mp] : others) {
    const Eigen::MatrixXd& m = *mp;
    if (m.size() != 0 && (m.rows() != n || m.cols() != n)) {
      dde.Fail(key, fmt::format("is {}x{}, M is {}x{}", m.rows(), m.cols(), n, n),
               fmt::format("{}x{}", n, n));
    }
  }
  dde.CheckUnknown();
  return sys;
}

// [phase_delay]: a transfer function and the frequency of its phase delay (optional).
std::optional<PhaseRequest> ReadPhaseRequest(scenario::TableReader& root) {
  if (!root.Has("phase_delay")) return std::nullopt;
  scenario::TableReader pt = root.Sub("phase_delay");
  if (!pt.present()) root.Fail("phase_delay", "must be a table", "[phase_delay] with num, den, frequency_hz");
  PhaseRequest p;
  p.g.num = pt.NumberArray("num");
  p.g.den = pt.NumberArray("den");
  p.frequency_hz = pt.RequiredNumber("frequency_hz", 1e-9, 1e9);
  if (p.g.num.empty()) pt.Fail("num", "missing", "numerator coefficients, descending powers of s");
  if (p.g.den.empty()) pt.Fail("den", "missing", "denominator coefficients, descending powers of s");
  auto nonzero = [](const std::vector<double>& v) {
    for (double c : v) if (c != 0.0) return true;
    return false;
  };
  if (!nonzero(p.g.num)) pt.Fail("num", "polynomial is all zero", "one non-zero coefficient");
  if (!nonzero(p.g.den)) pt.Fail("den", "polynomial is all zero", "one non-zero coefficient");
  pt.CheckUnknown();
  return p;
}

void PrintDelaySystem(std::ostream& out, const std::string& file, Eigen::Index n, const analysis::DdeStabilityResult& r,
                      const analysis::DdeStabilityOptions& opt, const std::optional<PhaseRequest>& phase,
                      const std::optional<double>& phase_rad, const std::optional<double>& phase_delay_s) {
  out << fmt::format("{}: linear delay system, {} DOF\n", file, n);
  if (r.stable_for_all_delays) {
    out << fmt::format("coupled: no crossing up to {:.6g} rad/s: stable for all delays\n",
                       r.omega_max_rad_s);
  } else {
    out << fmt::format(
        "coupled: critical delay {:.6g} ms, crossing frequency {:.6g} rad/s ({:.6g} Hz), "
        "mostly mode {} ({:.0f}% of the critical eigenvector)\n",
        1e3 * r.critical_delay_s, r.crossing_frequency_rad_s,
        r.crossing_frequency_rad_s / (2.0 * std::numbers::pi), r.crossing_mode + 1,
        100.0 * r.crossing_mode_share);
    out << fmt::format(
        "  verified by Chebyshev collocation (N = {}): rightmost Re s = {:.4g} 1/s at {:.3g} tau_c, "
        "{:.4g} 1/s at {:.3g} tau_c: {}\n",
        r.verification_nodes, r.rightmost_real_below, 1.0 - opt.verify_margin,
        r.rightmost_real_above, 1.0 + opt.verify_margin, r.verified ? "confirmed" : "NOT confirmed");
    out << "  crossings (rad/s : first delay ms):";
    for (const auto& c : r.crossings) out << fmt::format(" {:.6g}:{:.6g}", c.omega_rad_s, 1e3 * c.tau0_s);
    out << "\n";
  }
  out << fmt::format("decoupled modes (seed 000 Eq. 19; max modal coupling {:.3g}):\n",
                     r.max_modal_coupling);
  for (const auto& m : r.modes) {
    std::string res;
    if (!m.stable_without_delay) res = "not stable without delay";
    else if (m.result.delay_independent) res = "stable for all delays";
    else res = fmt::format("critical delay {:.6g} ms at {:.6g} rad/s", 1e3 * m.result.tau_s, m.result.omega_rad_s);
    out << fmt::format("  mode {}: {:.6g} Hz, c = {:.4g}, c_e = {:.4g}, k_e = {:.4g}: {}{}\n", m.index + 1,
                       m.natural_frequency_rad_s / (2.0 * std::numbers::pi), m.modal.c, m.modal.c_e,
                       m.modal.k_e, res, m.index == r.limiting_mode ? "  <- sets the decoupled limit" : "");
  }
  if (phase) {
    out << fmt::format("phase delay of G at {:.6g} Hz: {:.6g} ms ({} {:.6g} ms), phase {:.6g} rad\n",
                       phase->frequency_hz, 1e3 * *phase_delay_s, *phase_delay_s < 0 ? "lead" : "lag",
                       1e3 * std::abs(*phase_delay_s), *phase_rad);
  }
}


}  // namespace

int CmdStability(const std::string& file, bool as_json, std::ostream& out) {
  const toml::table root_table = ParseStabilityFile(file);
  if (!root_table.contains("dde") && (root_table.contains("blade") || root_table.contains("kind")))
    return ScenarioStability(file, as_json, out);
  scenario::TableReader root(&root_table, file, "");
  root.OptionalString("name");
  root.OptionalString("description");
  if (!root.Has("dde")) {
    root.Fail("dde", "missing table",
              "a [dde] table with M and K (and optional C, Cd, Kd) as arrays of rows, or a "
              "rotor-blade scenario ([blade] and [damper])");
  }
  analysis::DdeStabilityOptions opt;
  const analysis::DelaySystem sys = ReadDelaySystem(root, opt);
  const Eigen::Index n = sys.M.rows();
  const std::optional<PhaseRequest> phase = ReadPhaseRequest(root);
  root.CheckUnknown();

  analysis::DdeStabilityResult r;
  try {
    r = analysis::AnalyzeDelayStability(sys, opt);
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{}: [dde]: {}", file, e.what()));
  }
  std::optional<double> phase_rad, phase_delay_s;
  if (phase) {
    const double w = 2.0 * std::numbers::pi * phase->frequency_hz;
    phase_rad = analysis::Phase(phase->g, w);
    phase_delay_s = analysis::PhaseDelay(phase->g, w);
  }

  if (as_json) {
    json j;
    j["file"] = file;
    j["dof"] = n;
    j.update(scenario::StabilityJson(r, opt));
    if (phase) {
      j["phase_delay"] = {{"num", phase->g.num},
                          {"den", phase->g.den},
                          {"frequency_hz", phase->frequency_hz},
                          {"phase_rad", *phase_rad},
                          {"phase_delay_s", *phase_delay_s},
                          {"lead_s", -*phase_delay_s}};
    }
    out << j.dump(2) << "\n";
    return 0;
  }

  PrintDelaySystem(out, file, n, r, opt, phase, phase_rad, phase_delay_s);
  return 0;
}

}  // namespace rths::apps
