// compare_mr_models — the BMM against a Bouc–Wen comparator, both identified on an emulated
// truth damper (identification/mr_model_comparison.h). Prints the result as JSON and the
// comparator table beside seed 003's numbers (55.7 / 103.1 N, 7.5 / 27 %); with --out DIR writes
// DIR/comparison.json, DIR/comparison.csv and DIR/comparison.txt.
//   compare_mr_models [--global 300] [--local 200] [--seed 1] [--out DIR]
//                     [--currents 0,0.25,0.5,0.75,1] [--sweep-seconds 2] [--truth FILE]
// --truth: a BMM parameter file for the truth's BMM (default: the documented Seed003BmmParams),
// e.g. data/dampers/bmm_seed003_fig9.toml.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "rths/core/error.h"
#include "rths/identification/mr_model_comparison.h"
#include "rths/scenario/damper_params.h"

int main(int argc, char** argv) {
  CLI::App app{"BMM vs Bouc-Wen identified on an emulated truth MR damper (seed 003)"};
  rths::identification::MrComparisonSpec s;
  std::string out, truth;
  app.add_option("--global", s.global_evaluations, "Global-search evaluations per model")->check(CLI::Range(0, 1000000));
  app.add_option("--local", s.local_evaluations, "Local (BOBYQA) evaluations per model")->check(CLI::Range(0, 1000000));
  app.add_option("--seed", s.seed, "Seed of the noise and of the global search");
  app.add_option("--out", out, "Write comparison.json, comparison.csv and comparison.txt into this directory");
  app.add_option("--currents", s.currents, "Currents of the identification sweeps, A")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--sweep-seconds", s.sweep_seconds, "Length of each 1-4 Hz identification sweep, s")
      ->check(CLI::Range(0.2, 600.0));
  app.add_option("--truth", truth, "BMM parameter file of the truth damper (default: the documented set)");
  CLI11_PARSE(app, argc, argv);
  s.progress = [](const char* m, int e, double r) { std::fprintf(stderr, "%s: %d evaluations, RMSE %.3f N\n", m, e, r); };
  try {
    if (s.currents.empty()) throw rths::ConfigError("compare_mr_models: --currents: give at least one current");
    if (!truth.empty()) s.truth = rths::scenario::ReadBmmParams(truth);
    const auto r = rths::identification::CompareMrModels(s);
    std::cout << r.ToJson().dump(2) << "\n\n" << r.ToText();
    if (!out.empty()) {
      rths::identification::WriteComparisonFiles(r, s, out);
      std::cout << "wrote " << out << "/comparison.{json,csv,txt}\n";
    }
  } catch (const rths::ConfigError& e) {
    std::cerr << "compare_mr_models: error: " << e.what() << "\n";
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "compare_mr_models: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
