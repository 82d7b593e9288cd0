// compare_mr_models — the BMM against a Bouc–Wen comparator, both identified on an emulated
// truth damper (identification/mr_model_comparison.h). Prints the result as JSON.
//   compare_mr_models [--global 300] [--local 200] [--seed 1] [--out result.json]
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "rths/core/error.h"
#include "rths/identification/mr_model_comparison.h"

int main(int argc, char** argv) {
  CLI::App app{"BMM vs Bouc-Wen identified on an emulated truth MR damper (seed 003)"};
  rths::identification::MrComparisonSpec s;
  std::string out;
  app.add_option("--global", s.global_evaluations, "Global-search evaluations per model")->check(CLI::Range(0, 1000000));
  app.add_option("--local", s.local_evaluations, "Local (BOBYQA) evaluations per model")->check(CLI::Range(0, 1000000));
  app.add_option("--seed", s.seed, "Seed of the noise and of the global search");
  app.add_option("--out", out, "Write the JSON here as well");
  CLI11_PARSE(app, argc, argv);
  s.progress = [](const char* m, int e, double r) { std::fprintf(stderr, "%s: %d evaluations, RMSE %.3f N\n", m, e, r); };
  try {
    const auto r = rths::identification::CompareMrModels(s);
    const std::string j = r.ToJson().dump(2);
    std::cout << j << "\n";
    if (!out.empty()) std::ofstream(out) << j << "\n";
  } catch (const rths::ConfigError& e) {
    std::cerr << "compare_mr_models: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
