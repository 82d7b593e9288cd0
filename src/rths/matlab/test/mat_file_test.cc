// rths matlab tests: .mat files written by rths checked by scipy.io.loadmat (an independent
// reader), .mat files written by scipy.io.savemat read by rths and compared with the analytic
// values they were generated from, and the errors for bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fmt/format.h>
#include <unistd.h>

#include <functional>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "rths/core/error.h"
#include "rths/core/units.h"
#include "rths/dampers/linear_viscous.h"
#include "rths/matlab/mat_file.h"
#include "rths/matlab/records.h"

namespace rths::matlab {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path TempDir() {
  fs::path d = fs::temp_directory_path() / fmt::format("rths_matlab_test_{}", ::getpid());
  fs::create_directories(d);
  return d;
}

int Python(const std::string& code) {
  const fs::path script = TempDir() / "script.py";
  std::ofstream(script) << code;
  return std::system(fmt::format("'{}' '{}'", RTHS_PYTHON, script.string()).c_str());
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

TEST(MatlabName, SanitizesToValidIdentifiers) {
  EXPECT_EQ(MatlabName("x_1"), "x_1");
  EXPECT_EQ(MatlabName("F.damper [kN]"), "F_damper__kN_");
  EXPECT_EQ(MatlabName("1st"), "x1st");
  EXPECT_EQ(MatlabName("_a"), "x_a");
  EXPECT_EQ(MatlabName(""), "x");
  EXPECT_EQ(MatlabName(std::string(80, 'a')).size(), 63u);
  std::set<std::string> taken = {"t"};
  EXPECT_EQ(MatlabName("t", &taken), "t_2");
  EXPECT_EQ(MatlabName("a-b", &taken), "a_b");
  EXPECT_EQ(MatlabName("a+b", &taken), "a_b_2");
}

// rths writes; scipy.io.loadmat reads and checks names, shapes, values (recomputed from the
// formulas) and the nested summary.
TEST(MatExport, ScipyLoadsNamesShapesValues) {
  RunSignals run;
  run.scenario = "demo";
  run.rths_version = "0.1.0";
  run.rate_hz = 100.0;
  const int n = 257;
  MatChannel x{"x_1", "m", "storey 1 displacement", {}}, f{"F.damper", "N", "damper force", {}};
  for (int k = 0; k < n; ++k) {
    x.data.push_back(std::sin(0.1 * k));
    f.data.push_back(1e3 * k - 0.5);
  }
  run.signals = {x, f};
  run.realtime = {MatChannel{"latency_us", "us", "wake-up latency", std::vector<double>(n, 3.0)}};
  const nlohmann::json summary = {
      {"scenario", "demo"},
      {"peaks", {{"drift_mm", {1.5, 2.5, 3.5}}, {"force_kN", 12.25}}},
      {"stop", {{"reason", "completed"}, {"ok", true}}},
      {"mixed", {1, "a"}},
      {"nothing", nullptr},
      {"bad key-name", 7}};
  const fs::path out = TempDir() / "export.mat";
  const ExportInfo info = WriteRunMat(out.string(), run, summary);
  EXPECT_EQ(info.channels, 2u);
  EXPECT_EQ(info.samples, static_cast<std::size_t>(n));
  EXPECT_EQ(info.renamed.at("F.damper"), "F_damper");
  const int rc = Python(fmt::format(R"(
import numpy as np, scipy.io, sys
m = scipy.io.loadmat("{}", squeeze_me=False, struct_as_record=False)
names = sorted(k for k in m if not k.startswith("__"))
assert names == sorted(["t", "x_1", "F_damper", "units", "descriptions", "channels", "realtime", "summary",
                        "rths_version", "scenario", "rate_hz"]), names
n = 257
k = np.arange(n)
assert m["t"].shape == (n, 1) and m["t"].dtype == np.float64, m["t"].shape
assert np.array_equal(m["t"][:, 0], k / 100.0)
assert m["x_1"].shape == (n, 1) and np.max(np.abs(m["x_1"][:, 0] - np.sin(0.1 * k))) <= 4.5e-16  # libm vs numpy sin: 1 ulp
assert m["F_damper"].shape == (n, 1) and np.array_equal(m["F_damper"][:, 0], 1e3 * k - 0.5)
u = m["units"][0, 0]
assert str(u.x_1[0]) == "m" and str(u.F_damper[0]) == "N" and str(u.t[0]) == "s", (u.x_1, u.F_damper)
assert str(m["descriptions"][0, 0].x_1[0]) == "storey 1 displacement"
assert str(m["channels"][0, 0].F_damper[0]) == "F.damper"
assert m["realtime"][0, 0].latency_us.shape == (n, 1)
s = m["summary"][0, 0]
assert str(s.scenario[0]) == "demo"
p = s.peaks[0, 0]
assert p.drift_mm.shape == (1, 3) and np.array_equal(p.drift_mm[0], [1.5, 2.5, 3.5]), p.drift_mm
assert p.force_kN.shape == (1, 1) and p.force_kN[0, 0] == 12.25
st = s.stop[0, 0]
assert str(st.reason[0]) == "completed" and st.ok.dtype == np.uint8 and st.ok[0, 0] == 1  # logical: scipy gives uint8
assert s.mixed.shape == (1, 2) and s.mixed[0, 0][0, 0] == 1 and str(s.mixed[0, 1][0]) == "a"
assert s.nothing.shape == (0, 0)
assert s.bad_key_name[0, 0] == 7
assert m["rate_hz"][0, 0] == 100.0 and str(m["rths_version"][0]) == "0.1.0"
print("scipy check ok")
)",
                                    out.string()));
  EXPECT_EQ(rc, 0) << "the scipy.io check of " << out << " failed (see its output above)";
}

// scipy.io.savemat writes the three ground-motion layouts; rths reads them; the values are
// compared with the formula they were generated from.
TEST(MatGroundMotion, ReadsScipyFilesInEveryLayout) {
  const fs::path f = TempDir() / "gm.mat";
  ASSERT_EQ(Python(fmt::format(R"(
import numpy as np, scipy.io
t = 0.5 + 0.01 * np.arange(500)
ag = 0.3 * np.sin(2 * np.pi * 1.5 * t)
scipy.io.savemat("{}", {{"ag": ag.reshape(-1, 1), "ag_row": ag.reshape(1, -1), "t": t.reshape(-1, 1),
                        "tab": np.column_stack([t, ag]), "three": np.zeros((5, 3)), "name": "El Centro",
                        "ag32": ag.astype(np.float32).reshape(-1, 1), "t_bad": t[::-1].copy()}})
)",
                               f.string())),
            0);
  auto expect = [&](const excitation::GroundMotion& g, double tol) {
    ASSERT_EQ(g.size(), 500u);
    EXPECT_NEAR(g.dt, 0.01, 1e-12);
    EXPECT_DOUBLE_EQ(g.times.front(), 0.0);
    for (std::size_t k = 0; k < g.size(); k += 37) {
      const double t = 0.5 + 0.01 * k;
      EXPECT_NEAR(g.accel[k], 0.3 * std::sin(2 * std::numbers::pi * 1.5 * t) * units::kStandardGravity, tol);
    }
    EXPECT_NEAR(g.pga, 0.3 * units::kStandardGravity, 1e-3);
  };
  MatGroundMotionSpec s;
  s.path = f.string();
  s.variable = "tab";  // N×2 [t a]
  expect(ReadGroundMotionMat(s), 1e-12);
  EXPECT_NEAR(ReadGroundMotionMat(s).start_time, 0.5, 1e-15);
  s.variable = "ag";
  s.time_variable = "t";
  expect(ReadGroundMotionMat(s), 1e-12);
  s.time_variable = "";
  s.dt = 0.01;
  s.variable = "ag_row";
  expect(ReadGroundMotionMat(s), 2e-12);  // t from k·dt (the file's t has rounding of 0.5 + 0.01 k)
  s.variable = "ag32";
  expect(ReadGroundMotionMat(s), 1e-6);
  s.units = excitation::AccelUnits::kMetersPerSecond2;
  s.variable = "ag";
  EXPECT_NEAR(ReadGroundMotionMat(s).pga, 0.3, 1e-3);

  // Errors: file, variable, what is wrong.
  MatGroundMotionSpec bad;
  bad.path = f.string();
  bad.variable = "accel";
  std::string e = ErrorOf([&] { ReadGroundMotionMat(bad); });
  EXPECT_THAT(e, HasSubstr(f.string()));
  EXPECT_THAT(e, HasSubstr("variable 'accel' (excitation.variable): no such variable; the file holds: "));
  EXPECT_THAT(e, HasSubstr("ag (double 500x1)"));
  EXPECT_THAT(e, HasSubstr("tab (double 500x2)"));
  bad.variable = "three";
  EXPECT_THAT(ErrorOf([&] { ReadGroundMotionMat(bad); }),
              HasSubstr("variable 'three' (excitation.variable): is 5x3; expected an N×2 [t a] or an N×1 with dt"));
  bad.variable = "ag";
  EXPECT_THAT(ErrorOf([&] { ReadGroundMotionMat(bad); }),
              HasSubstr("is a 500x1 vector without a time step; expected an N×2 [t a] or an N×1 with dt"));
  bad.variable = "name";
  EXPECT_THAT(ErrorOf([&] { ReadGroundMotionMat(bad); }),
              HasSubstr("variable 'name' (excitation.variable): is of class char (1x9); expected a numeric (double) array"));
  bad.variable = "ag";
  bad.time_variable = "t_bad";
  EXPECT_THAT(ErrorOf([&] { ReadGroundMotionMat(bad); }), HasSubstr("variable 't_bad'"));
  EXPECT_THAT(ErrorOf([&] { ReadGroundMotionMat(bad); }), HasSubstr("is not strictly increasing"));
  bad.time_variable = "";
  bad.variable = "tab";
  bad.dt = 0.01;
  EXPECT_THAT(ErrorOf([&] { ReadGroundMotionMat(bad); }), HasSubstr("carries its own time"));

  const fs::path text = TempDir() / "not_a_mat.mat";
  std::ofstream(text) << "0 0.1\n0.01 0.2\n";
  bad.path = text.string();
  EXPECT_THAT(ErrorOf([&] { ReadGroundMotionMat(bad); }), HasSubstr(text.string() + ": not a MATLAB .mat file"));
  bad.path = (TempDir() / "missing.mat").string();
  EXPECT_THAT(ErrorOf([&] { ReadGroundMotionMat(bad); }), HasSubstr("missing.mat: file not found"));
}

// Measured damper data: a linear viscous damper F = c v written by scipy (two records as
// columns); the records drive rths's LinearViscous with the same c to the measured force.
TEST(MatMeasuredDamper, RecordsFeedForceFit) {
  const fs::path f = TempDir() / "measured.mat";
  const double c = 2500.0;
  ASSERT_EQ(Python(fmt::format(R"(
import numpy as np, scipy.io
dt = 1e-3
t = dt * np.arange(2000)
x = np.column_stack([0.01 * np.sin(2 * np.pi * 1.0 * t), 0.02 * np.sin(2 * np.pi * 2.0 * t)])
v = np.column_stack([0.01 * 2 * np.pi * np.cos(2 * np.pi * 1.0 * t), 0.02 * 4 * np.pi * np.cos(2 * np.pi * 2.0 * t)])
scipy.io.savemat("{}", {{"disp": x, "vel": v, "force": {} * v, "I": np.array([[0.5, 1.0]]), "t": t, "dt": dt}})
)",
                               f.string(), c)),
            0);
  MeasuredDamperSpec s;
  s.path = f.string();
  s.displacement = "disp";
  s.velocity = "vel";
  s.force = "force";
  s.current = "I";
  s.time_variable = "t";
  auto recs = ReadMeasuredDamperMat(s);
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_EQ(recs[0].name, "measured:1");
  EXPECT_NEAR(recs[0].dt, 1e-3, 1e-12);
  EXPECT_EQ(recs[1].command.front(), 1.0);
  dampers::LinearViscous d(dampers::LinearViscousParams{c, 0.0});
  for (const auto& r : recs) {
    auto model = identification::SimulateForce(d, r);
    EXPECT_LT(identification::Rmse(r.force, model, 1), 1e-6 * c);
  }
  // Without the velocity: central differences (O(dt²) error against the analytic velocity).
  s.velocity = "";
  s.time_variable = "";
  s.dt_variable = "dt";
  recs = ReadMeasuredDamperMat(s);
  EXPECT_NEAR(recs[1].v[1000], 0.02 * 4 * std::numbers::pi * std::cos(4 * std::numbers::pi * 1.0), 1e-4);

  s.force = "F";
  const std::string e = ErrorOf([&] { ReadMeasuredDamperMat(s); });
  EXPECT_THAT(e, HasSubstr("variable 'F' (force, N): no such variable; the file holds: "));
  EXPECT_THAT(e, HasSubstr("disp (double 2000x2)"));
  s.force = "t";
  EXPECT_THAT(ErrorOf([&] { ReadMeasuredDamperMat(s); }),
              HasSubstr("variable 't' (force, N): is 1x2000; expected the shape of 'disp' (2000x2"));
}

}  // namespace
}  // namespace rths::matlab
