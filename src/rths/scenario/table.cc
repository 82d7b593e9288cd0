#include "rths/scenario/table.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "rths/core/error.h"
#include "rths/scenario/rail_hil.h"

namespace rths::scenario {
namespace {

struct Quantity {
  std::string label, peak_key;
  int index;  // -1 for a scalar
  int digits;
};

const std::vector<Quantity>& Quantities() {
  static const std::vector<Quantity> q = {
      {"drift 1 [mm]", "drift_mm", 0, 1},      {"drift 2 [mm]", "drift_mm", 1, 1},
      {"drift 3 [mm]", "drift_mm", 2, 1},      {"abs accel 1 [g]", "abs_accel_g", 0, 3},
      {"abs accel 2 [g]", "abs_accel_g", 1, 3}, {"abs accel 3 [g]", "abs_accel_g", 2, 3},
      {"damper force [kN]", "damper_force_kN", -1, 1}};
  return q;
}

double Value(const nlohmann::json& peaks, const Quantity& q) {
  const auto& v = peaks[q.peak_key];
  if (q.index < 0) return v.get<double>();
  if (!v.is_array() || static_cast<int>(v.size()) <= q.index) return std::nan("");
  return v[static_cast<std::size_t>(q.index)].get<double>();
}


}  // namespace

Vary ParseVary(const std::string& arg) {
  auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
    throw ConfigError::At("--vary", "", fmt::format("'{}'", arg), "must look like key=a,b,c");
  Vary v;
  v.key = arg.substr(0, eq);
  std::string rest = arg.substr(eq + 1);
  std::size_t start = 0;
  while (start <= rest.size()) {
    auto comma = rest.find(',', start);
    std::string item = rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw ConfigError::At("--vary", v.key, fmt::format("'{}'", rest), "has an empty value");
    v.values.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return v;
}

std::string Unquote(std::string v) {
  if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
  return v;
}

std::vector<Variant> CrossProduct(const std::vector<Vary>& varies) {
  std::vector<Variant> variants{{}};
  for (const auto& v : varies) {
    std::vector<Variant> next;
    for (const auto& base : variants)
      for (const auto& val : v.values) {
        auto b = base;
        b.emplace_back(v.key, val);
        next.push_back(b);
      }
    variants = next;
  }
  return variants;
}

std::string VariantLabel(const Variant& v) {
  std::string label;
  for (const auto& [k, val] : v) label += (label.empty() ? "" : "_") + k + "-" + Unquote(val);
  for (char& c : label)
    if (c == '/' || c == ' ' || c == '"' || c == '\'') c = '_';
  return label;
}

Scenario LoadVariant(const std::string& path, const std::vector<std::string>& common, const Variant& v) {
  std::vector<std::string> ov = common;
  for (const auto& [k, val] : v) ov.push_back(k + "=" + val);
  return LoadScenario(path, ov);
}

TableResult RunTable(const std::string& path, const std::vector<Vary>& varies,
                     const std::vector<std::string>& common, const TableOptions& o) {
  namespace fs = std::filesystem;
  // The rail-vehicle HIL kind has its own layout (seed 003 Table 5: kappa and RMSE per variant).
  if (IsRailHil(LoadScenario(path, common))) return RunRailHilTable(path, varies, common, o);
  const std::vector<Variant> variants = CrossProduct(varies);
  // Validate every variant before running any (bad input fails fast, nothing half-done).
  std::vector<Scenario> scenarios;
  std::vector<BuiltTest> built;
  for (const auto& var : variants) {
    scenarios.push_back(LoadVariant(path, common, var));
    built.push_back(BuildTest(scenarios.back()));
  }

  TableResult res;
  nlohmann::json rows = nlohmann::json::array();
  // Column = control value; line = the other varied keys.
  std::vector<std::string> columns, lines;
  std::map<std::pair<std::string, std::string>, nlohmann::json> cell;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    std::string control, line;
    const std::string label = VariantLabel(variants[i]);
    for (const auto& [k, val] : variants[i]) {
      if (k == "control") control = Unquote(val);
      else line += (line.empty() ? "" : " ") + (k == "setup" ? Unquote(val) : k + "=" + Unquote(val));
    }
    RunOptions ro;
    ro.out_dir = o.out_dir.empty() ? "" : (fs::path(o.out_dir) / label).string();
    ro.write_signals = o.write_signals;
    ro.stop_flag = o.stop_flag;
    if (o.progress) ro.progress = [&, label](double f) { o.progress(label, f); };
    if (o.stop_flag && o.stop_flag->load()) {  // interrupted: no further variants
      res.exit_code = 3;
      break;
    }
    RunResult r = RunScenario(scenarios[i], std::move(built[i]), ro);
    if (r.exit_code != 0) res.exit_code = 3;
    const auto& sj = r.summary;
    if (control.empty()) control = sj["control"].get<std::string>();
    if (line.empty()) line = sj["setup"].get<std::string>();
    if (std::find(columns.begin(), columns.end(), control) == columns.end()) columns.push_back(control);
    if (std::find(lines.begin(), lines.end(), line) == lines.end()) lines.push_back(line);
    nlohmann::json row;
    row["variant"] = nlohmann::json::object();
    for (const auto& [k, val] : variants[i]) row["variant"][k] = Unquote(val);
    row["label"] = label;
    row["control"] = control;
    row["line"] = line;
    row["peaks"] = sj["peaks"];
    row["stop"] = sj["stop"];
    if (sj.contains("tracking")) row["tracking"] = sj["tracking"];
    row["excitation"] = sj["excitation"]["description"];
    cell[{control, line}] = row;
    rows.push_back(row);
  }
  // % change against passive_on on the same line.
  for (auto& row : rows) {
    auto it = cell.find({"passive_on", row["line"].get<std::string>()});
    if (it == cell.end() || row["control"] == "passive_on" || row["control"] == "uncontrolled" ||
        row["control"] == "passive_off")
      continue;
    nlohmann::json pct;
    for (const auto& q : Quantities()) {
      double a = Value(row["peaks"], q), b = Value(it->second["peaks"], q);
      pct[q.label] = b != 0 ? 100.0 * (a - b) / b : std::nan("");
    }
    row["pct_vs_passive_on"] = pct;
    cell[{row["control"].get<std::string>(), row["line"].get<std::string>()}] = row;
  }
  res.json = {{"scenario", path}, {"columns", columns}, {"lines", lines}, {"rows", rows}};

  // Text layout.
  const int w0 = 18, w1 = std::max<int>(9, [&] { std::size_t m = 0; for (auto& l : lines) m = std::max(m, l.size()); return static_cast<int>(m) + 1; }());
  std::vector<int> widths;
  for (const auto& c : columns) widths.push_back(std::max<int>(16, static_cast<int>(c.size()) + 1));
  std::string& t = res.text;
  if (!rows.empty()) t += fmt::format("excitation: {}\n", rows[0]["excitation"].get<std::string>());
  t += fmt::format("{:<{}}{:<{}}", "quantity", w0, "entry", w1);
  for (std::size_t c = 0; c < columns.size(); ++c) t += fmt::format("{:>{}}", columns[c], widths[c]);
  t += "\n";
  for (const auto& q : Quantities()) {
    bool first = true;
    for (const auto& l : lines) {
      t += fmt::format("{:<{}}{:<{}}", first ? q.label : "", w0, l, w1);
      first = false;
      for (std::size_t c = 0; c < columns.size(); ++c) {
        auto it = cell.find({columns[c], l});
        std::string s = "--";
        if (it != cell.end()) {
          const auto& row = it->second;
          double v = Value(row["peaks"], q);
          bool stopped = row["stop"]["reason"] != "completed";
          if (columns[c] == "uncontrolled" && q.peak_key == "damper_force_kN") s = "--";
          else s = fmt::format("{:.{}f}", v, q.digits);
          if (row.contains("pct_vs_passive_on")) s += fmt::format(" ({:+.1f}%)", row["pct_vs_passive_on"][q.label].get<double>());
          if (stopped) s += "!";
        }
        t += fmt::format("{:>{}}", s, widths[c]);
      }
      t += "\n";
    }
  }
  bool any_stop = false;
  for (const auto& row : rows) any_stop = any_stop || row["stop"]["reason"] != "completed";
  if (any_stop) {
    t += "! stopped before the end:";
    for (const auto& row : rows)
      if (row["stop"]["reason"] != "completed")
        t += fmt::format(" {} ({} at {:.2f} s)", row["label"].get<std::string>(),
                         row["stop"]["reason"].get<std::string>(), row["stop"]["time_s"].get<double>());
    t += "\n";
  }
  t += "(percentages are relative to passive_on of the same entry)\n";

  // CSV: one row per variant.
  std::string& csv = res.csv;
  std::vector<std::string> keys;
  for (const auto& v : varies) keys.push_back(v.key);
  for (const auto& k : keys) csv += k + ",";
  csv += "drift1_mm,drift2_mm,drift3_mm,abs_accel1_g,abs_accel2_g,abs_accel3_g,damper_force_kN,stop_reason,stop_time_s\n";
  for (const auto& row : rows) {
    for (const auto& k : keys) csv += row["variant"][k].get<std::string>() + ",";
    for (const auto& q : Quantities()) csv += fmt::format("{:.6g},", Value(row["peaks"], q));
    csv += fmt::format("{},{:.6g}\n", row["stop"]["reason"].get<std::string>(), row["stop"]["time_s"].get<double>());
  }
  if (!o.out_dir.empty()) {
    fs::create_directories(o.out_dir);
    for (const auto& [name, text] : {std::pair<std::string, std::string>{"table.json", res.json.dump(2) + "\n"},
                                     {"table.csv", csv}, {"table.txt", res.text}}) {
      std::ofstream f(fs::path(o.out_dir) / name);
      f << text;
      f.close();
      if (!f) throw std::runtime_error(((fs::path(o.out_dir) / name).string()) + ": error writing the table");
    }
  }
  return res;
}

}  // namespace rths::scenario
