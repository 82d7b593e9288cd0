// compare_mr_models — the BMM against a Bouc–Wen comparator, both identified on an emulated
// truth damper or on measured records from MATLAB .mat files (identification/mr_model_comparison.h).
// Prints the result as JSON and the comparator table beside seed 003's numbers (55.7 / 103.1 N,
// 7.5 / 27 %); with --out DIR writes DIR/comparison.json, DIR/comparison.csv and DIR/comparison.txt.
//   compare_mr_models [--global 300] [--local 200] [--seed 1] [--out DIR] [--bmm-base FILE] [--bmm-out FILE]
//                     [--currents 0,0.25,0.5,0.75,1] [--sweep-seconds 2] [--truth FILE]
//   compare_mr_models --measured ID.mat [--validation VAL.mat] [--mat-displacement x] [--mat-force F]
//                     [--mat-velocity ""] [--mat-current ""] [--mat-time ""] [--mat-dt-variable ""]
//                     [--mat-dt 0] [--skip-seconds 0.1] [budget, --out, --bmm-base, --bmm-out as above]
// --truth: a BMM parameter file for the truth's BMM (default: the documented Seed003BmmParams),
// e.g. data/dampers/bmm_seed003_fig9.toml. --measured: the identification records
// (matlab/records.h ReadMeasuredDamperMat; the --mat-* options name the variables, the same in
// both files); without --validation the models are scored on the identification records and the
// output says "in-sample". --bmm-base: the BMM whose unfitted fields (geometry, fluid, τ1 cubic
// shape, temperature laws) the fit keeps (default: the documented set; emulated: the truth's).
// --bmm-out: the fitted BMM as a parameter file (scenario/damper_params.h), loadable by
// damper.parameters. Bad input exits 2 with one line naming the file and the variable (or the
// option); --validation naming the --measured file is in-sample too.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "rths/core/error.h"
#include "rths/identification/mr_model_comparison.h"
#include "rths/matlab/records.h"
#include "rths/scenario/damper_params.h"

namespace {

using rths::ConfigError;
using rths::identification::ForceRecord;

std::vector<ForceRecord> ReadRecords(const std::string& option, const std::string& path,
                                     rths::matlab::MeasuredDamperSpec spec) {
  spec.path = path;
  try {
    return rths::matlab::ReadMeasuredDamperMat(spec);
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{}: {}", option, e.what()));
  }
}

nlohmann::json RecordList(const std::vector<ForceRecord>& rs) {
  nlohmann::json out = nlohmann::json::array();
  for (const ForceRecord& r : rs) {
    double peak = 0;
    for (double f : r.force) peak = std::max(peak, std::abs(f));
    out.push_back({{"name", r.name}, {"samples", r.x.size()}, {"dt_s", r.dt}, {"max_abs_force_N", peak}});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"BMM vs Bouc-Wen identified on an emulated truth MR damper or on measured .mat records (seed 003)"};
  rths::identification::MrComparisonSpec s;
  rths::matlab::MeasuredDamperSpec mat;
  std::string out, truth, measured, validation, bmm_base, bmm_out;
  app.add_option("--global", s.global_evaluations, "Global-search evaluations per model")->check(CLI::Range(0, 1000000));
  app.add_option("--local", s.local_evaluations, "Local (BOBYQA) evaluations per model")->check(CLI::Range(0, 1000000));
  app.add_option("--seed", s.seed, "Seed of the noise and of the global search");
  app.add_option("--out", out, "Write comparison.json, comparison.csv and comparison.txt into this directory");
  auto* currents = app.add_option("--currents", s.currents, "Currents of the identification sweeps, A (emulated truth)")
                       ->delimiter(',')
                       ->check(CLI::Range(0.0, 1.0));
  auto* sweep = app.add_option("--sweep-seconds", s.sweep_seconds, "Length of each 1-4 Hz identification sweep, s")
                    ->check(CLI::Range(0.2, 600.0));
  app.add_option("--truth", truth, "BMM parameter file of the truth damper (default: the documented set)");
  app.add_option("--measured", measured, "Identification records: a MATLAB .mat file (measured damper data)");
  app.add_option("--validation", validation, "Validation records: a .mat file (default: the --measured records, in-sample)");
  auto* mx = app.add_option("--mat-displacement", mat.displacement, "Variable: displacement, m (N×1 or N×K)");
  auto* mf = app.add_option("--mat-force", mat.force, "Variable: force, N (the shape of the displacement)");
  auto* mv = app.add_option("--mat-velocity", mat.velocity, "Variable: velocity, m/s (\"\": central differences)");
  auto* mi = app.add_option("--mat-current", mat.current, "Variable: coil current, A (N×K, 1×K or 1×1; \"\": 0 A)");
  auto* mt = app.add_option("--mat-time", mat.time_variable, "Variable: uniform time vector, s");
  auto* mdv = app.add_option("--mat-dt-variable", mat.dt_variable, "Variable: scalar time step, s");
  auto* mdt = app.add_option("--mat-dt", mat.dt, "Time step, s (0: from --mat-dt-variable or --mat-time)")
                  ->check(CLI::Range(0.0, 1.0));
  app.add_option("--skip-seconds", s.skip_s, "Start-up transient left out of the fit RMSE, s per record")
                   ->check(CLI::Range(0.0, 600.0));
  app.add_option("--bmm-base", bmm_base, "BMM parameter file whose unfitted fields the BMM fit keeps");
  app.add_option("--bmm-out", bmm_out, "Write the fitted BMM as a parameter file (damper.parameters)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "compare_mr_models: error: " << e.what() << "\n";
    return 2;
  }
  s.progress = [](const char* m, int e, double r) { std::fprintf(stderr, "%s: %d evaluations, RMSE %.3f N\n", m, e, r); };
  try {
    using rths::identification::MrComparisonResult;
    MrComparisonResult r;
    nlohmann::json spec;
    std::string header, source;
    if (!bmm_base.empty()) s.bmm_base = rths::scenario::ReadBmmParams(bmm_base);
    const std::string base_name = bmm_base.empty() ? "the documented set (Seed003BmmParams)" : bmm_base;
    if (measured.empty()) {
      if (!validation.empty()) throw ConfigError("--validation needs --measured (the identification records)");
      for (const CLI::Option* o : {mx, mf, mv, mi, mt, mdv, mdt})
        if (o->count())
          throw ConfigError(fmt::format("{} applies to --measured records only", o->get_name()));
      if (s.currents.empty()) throw ConfigError("--currents: give at least one current");
      if (!truth.empty()) s.truth = rths::scenario::ReadBmmParams(truth);
      r = rths::identification::CompareMrModels(s);
      source = "the emulated truth damper" + (truth.empty() ? std::string() : " (truth BMM " + truth + ")");
    } else {
      if (!truth.empty()) throw ConfigError("give either --measured (records) or --truth (emulated), not both");
      for (const CLI::Option* o : {currents, sweep})
        if (o->count())
          throw ConfigError(fmt::format("{} applies to the emulated truth only, not to --measured",
                                        o->get_name()));
      const std::vector<ForceRecord> id = ReadRecords("--measured", measured, mat);
      std::error_code ec;
      const bool in_sample = validation.empty() || std::filesystem::equivalent(measured, validation, ec);
      const std::vector<ForceRecord> val = in_sample ? id : ReadRecords("--validation", validation, mat);
      r = rths::identification::CompareMrModelsOnRecords(id, val, s, in_sample);
      source = fmt::format("measured records {} ({} record(s))", measured, id.size());
      spec = {{"measured", measured},
              {"validation_file", validation.empty() ? nlohmann::json() : nlohmann::json(validation)},
              {"variables",
               {{"displacement", mat.displacement}, {"force", mat.force}, {"velocity", mat.velocity},
                {"current", mat.current}, {"time", mat.time_variable}, {"dt_variable", mat.dt_variable},
                {"dt_s", mat.dt}}},
              {"identification_records", RecordList(id)},
              {"validation_records", in_sample ? nlohmann::json("in-sample: the identification records") : RecordList(val)},
              {"global_evaluations", s.global_evaluations},
              {"local_evaluations", s.local_evaluations},
              {"seed", s.seed},
              {"skip_s", s.skip_s},
              {"bmm_base", base_name}};
      header = fmt::format(
          "BMM vs Bouc-Wen comparator (seed 003 \"Test for MR damper model\"), both identified on measured records\n"
          "{} ({} record(s)); validation: {}; {} + {} evaluations per model, seed {}; BMM base {}\n",
          measured, id.size(),
          in_sample ? (validation.empty() ? "IN-SAMPLE (no --validation file)" : "IN-SAMPLE (--validation is --measured)")
                    : validation, s.global_evaluations,
          s.local_evaluations, s.seed, base_name);
    }
    nlohmann::json j = r.ToJson();
    if (!measured.empty()) j["spec"] = spec;
    std::cout << j.dump(2) << "\n\n" << header << r.ToText();
    if (!out.empty()) {
      if (measured.empty())
        rths::identification::WriteComparisonFiles(r, s, out);
      else
        rths::identification::WriteComparisonFiles(r, spec, header, out);
      std::cout << "wrote " << out << "/comparison.{json,csv,txt}\n";
    }
    if (!bmm_out.empty()) {
      const std::string description = fmt::format(
          "BMM identified by compare_mr_models on {}; BMM base {}; {} + {} evaluations, seed {}; fit RMSE {:.6g} N "
          "(Eq. 15, first {} s of each record skipped); validation RMSE {:.6g} N ({}{})",
          source, base_name, s.global_evaluations, s.local_evaluations, s.seed, r.bmm.fit_rmse_N, s.skip_s,
          r.bmm.validation_rmse_N, r.in_sample ? "in-sample" : "held-out",
          validation.empty() ? "" : " on " + validation);
      rths::scenario::WriteBmmParams(bmm_out, r.bmm_fitted, description);
      std::cout << "wrote " << bmm_out << " (the fitted BMM; damper.parameters)\n";
    }
  } catch (const ConfigError& e) {
    std::cerr << "compare_mr_models: error: " << e.what() << "\n";
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "compare_mr_models: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
