// The [aerodynamics] route of the blade file: the EH101-class blade in trimmed forward flight at
// the seeds' 84 and 149 kt. The trim balances the weight and the fuselage drag with zero
// first-harmonic flapping (checked against the force balance, not against earlier output), the
// route replaces the forcing and the root loads, and bad input names file, key and value.
#include "rths/scenario/blade_aero_config.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "rths/core/error.h"
#include "rths/core/testing/files.h"
#include "rths/scenario/blade_config.h"
#include "rths/scenario/rotor_steady_state.h"

namespace rths::scenario {
namespace blade_aero_config_test {

namespace fs = std::filesystem;
const std::string kDir = std::string(RTHS_SOURCE_DIR) + "/data/rotor/";
const std::string kBlade = kDir + "blade_eh101_class.toml";

// Writes text to a fresh file in the test's temporary directory and returns its path.
std::string WriteTemp(const std::string& name, const std::string& text) {
  return testing::WriteTempFile("rths_blade_aero_test", name, text);
}

std::string ErrorOf(const std::string& blade, const std::string& aero = {}) {
  try {
    ReadBladeFile(blade, aero);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

structures::RotorTrimResult TrimOf(const std::string& aero_file,
                                   structures::RotorBladeParams& p) {
  toml::table root = toml::parse_file(kBlade);
  p = ReadBladeFile(kBlade);
  const BladeStructure bs = ReadBladeStructure(root["structure"].as_table(), kBlade, p);
  return ApplyBladeAerodynamics(ReadBladeAerodynamicsFile(aero_file), bs, p);
}

TEST(BladeAerodynamics, TrimsTheEh101ClassRotorAtTheSeedSpeeds) {
  for (const char* kt : {"84", "149"}) {
    const std::string file = kDir + fmt::format("aero_eh101_class_{}kt.toml", kt);
    structures::RotorBladeParams p;
    const structures::RotorTrimResult t = TrimOf(file, p);
    ASSERT_TRUE(t.trimmed) << kt;
    const structures::RotorAeroSolution& s = t.solution;
    const double w = 14600.0 * 9.80665, al = s.flow.shaft_angle;
    const double v = std::stod(kt) * 0.514444, d = 0.5 * 1.225 * v * v * 3.947;
    EXPECT_NEAR(s.thrust * std::cos(al) + s.h_force * std::sin(al), w, 1e-4 * w) << kt;
    EXPECT_NEAR(s.thrust * std::sin(al) - s.h_force * std::cos(al), d, 2e-3 * d) << kt;
    EXPECT_LT(std::abs(s.beta1c), 1e-6);
    EXPECT_LT(std::abs(s.beta1s), 1e-6);
    EXPECT_LE(s.max_abs_cl, 1.4 + 1e-12);
    EXPECT_GT(s.torque, 0.0);  // level flight takes power
    const double r2d = 180.0 / std::numbers::pi, omega = p.rotor_speed;
    std::printf(
        "%s kt: mu %.4f, alpha_s %.2f deg, lambda %.4f, C_T/sigma %.4f, theta0 %.2f, theta1c %.2f, "
        "theta1s %.2f deg, beta0 %.2f deg, zeta0 %.2f deg, H %.0f N, power %.0f kW, max|cl| %.3f\n",
        kt, s.flow.mu, al * r2d, s.lambda, s.ct_over_sigma, s.controls.theta0 * r2d,
        s.controls.theta1c * r2d, s.controls.theta1s * r2d, p.beta0 * r2d, p.zeta0 * r2d,
        s.h_force, s.torque * omega / 1e3, s.max_abs_cl);
    for (const structures::BladeMode& m : p.modes)
      std::printf("  %s: lambda %.3f/rev, nu %.4f\n", m.name.c_str(), m.frequency_per_rev,
                  m.damping_ratio);
    // The route replaced the provisional forcing (2 harmonics) and gave periodic root loads.
    EXPECT_EQ(p.rf_cos.cols(), 13);
    EXPECT_EQ(p.root_load_cos.cols(), 13);
    EXPECT_NE(p.a1, 0.0);
    EXPECT_NE(p.b1, 0.0);
    // Flap modes: structural 1 % plus the forward-flight mean aerodynamic damping.
    for (const structures::BladeMode& m : p.modes)
      if (m.kind == structures::BladeModeKind::kFlap) { EXPECT_GT(m.damping_ratio, 0.011) << m.name; }
  }
}

TEST(BladeAerodynamics, ScenarioRouteEqualsTheDirectTrim) {
  const std::string aero = kDir + "aero_eh101_class_149kt.toml";
  structures::RotorBladeParams direct;
  TrimOf(aero, direct);
  const structures::RotorBladeParams viafile = ReadBladeFile(kBlade, aero);
  EXPECT_EQ(viafile.rf_cos, direct.rf_cos);
  EXPECT_EQ(viafile.rf_sin, direct.rf_sin);
  EXPECT_EQ(viafile.root_load_cos, direct.root_load_cos);
  EXPECT_DOUBLE_EQ(viafile.zeta0, direct.zeta0);
}

TEST(BladeAerodynamics, BadInputNamesFileKeyAndValue) {
  const std::string aero = kDir + "aero_eh101_class_149kt.toml";
  // Hand-entered modes have no mode shapes.
  std::string e = ErrorOf(kDir + "blade_5b_3p5hz.toml", aero);
  EXPECT_NE(e.find("aerodynamics"), std::string::npos) << e;
  EXPECT_NE(e.find("[structure]"), std::string::npos) << e;
  // An unknown key, an out-of-range value.
  std::ifstream in(aero);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string bad_key = WriteTemp("bad_key.toml", text + "chrod = 0.7\n");
  e = ErrorOf(kBlade, bad_key);
  EXPECT_NE(e.find("chrod"), std::string::npos) << e;
  EXPECT_NE(e.find("bad_key.toml"), std::string::npos) << e;
  std::string neg = text;
  neg.replace(neg.find("chord = 0.7524"), 14, "chord = -0.75");
  e = ErrorOf(kBlade, WriteTemp("neg.toml", neg));
  EXPECT_NE(e.find("aerodynamics.chord"), std::string::npos) << e;
  EXPECT_NE(e.find("-0.75"), std::string::npos) << e;
  // [aerodynamics] and [rotor_forcing] in one blade file.
  std::ifstream bin(kBlade);
  std::string blade((std::istreambuf_iterator<char>(bin)), std::istreambuf_iterator<char>());
  const std::string both = WriteTemp("both.toml", blade + "\n" + text.substr(text.rfind("\n[aerodynamics]")));
  e = ErrorOf(both);
  EXPECT_NE(e.find("rotor_forcing"), std::string::npos) << e;
  EXPECT_NE(e.find("both.toml"), std::string::npos) << e;
}

// The study's hub loads on aerodynamic loads: the five-blade N_b/rev in-plane hub force is the
// blade's rotating root loads at N_b − 1 and N_b + 1 filtered by the blade sum (Johnson, Helicopter
// Theory, 1980, rotor vibration: only the p N_b harmonics reach the hub): with F_x, F_y = Σ (a_n, c_n) cos nψ + (b_n, d_n) sin nψ and
// X = Σ_b F_x cos ψ_b − F_y sin ψ_b, Y = Σ_b F_x sin ψ_b + F_y cos ψ_b,
//   X_5 = (N/2)[(a4 + d4) + (a6 − d6)] cos + (N/2)[(b4 − c4) + (b6 + c6)] sin,
//   Y_5 = (N/2)[(c4 − b4) + (b6 + c6)] cos + (N/2)[(a4 + d4) + (d6 − a6)] sin.
TEST(BladeAerodynamics, FiveBladeInPlaneHubForceIsTheFilteredRootShear) {
  const Scenario s =
      LoadScenario(std::string(RTHS_SOURCE_DIR) + "/scenarios/rotor_semi_active_aero.toml");
  BuiltRotorSteadyState b = BuildRotorSteadyState(s);
  const auto& res = b.model->Run();
  ASSERT_TRUE(res.converged);
  const auto& rl = b.model->history().root_loads;
  const int n = static_cast<int>(rl.rows()), nb = 5;
  auto h = [&](int load, int k) { return hybrid::HarmonicOf(rl.data() + load, n, k, 6); };
  const hybrid::Harmonic x4 = h(0, 4), y4 = h(1, 4), x6 = h(0, 6), y6 = h(1, 6);
  const double xc = nb / 2.0 * ((x4.cos + y4.sin) + (x6.cos - y6.sin));
  const double xs = nb / 2.0 * ((x4.sin - y4.cos) + (x6.sin + y6.cos));
  const double yc = nb / 2.0 * ((y4.cos - x4.sin) + (x6.sin + y6.cos));
  const double ys = nb / 2.0 * ((x4.cos + y4.sin) + (y6.sin - x6.cos));
  const hybrid::Harmonic hx = b.model->HubHarmonic(0, nb), hy = b.model->HubHarmonic(1, nb);
  const double scale = std::hypot(hx.amplitude(), hy.amplitude());
  EXPECT_NEAR(hx.cos, xc, 1e-9 * scale);
  EXPECT_NEAR(hx.sin, xs, 1e-9 * scale);
  EXPECT_NEAR(hy.cos, yc, 1e-9 * scale);
  EXPECT_NEAR(hy.sin, ys, 1e-9 * scale);
  EXPECT_NEAR(b.model->JXY(), std::sqrt(xc * xc + xs * xs + yc * yc + ys * ys), 1e-9 * scale);
  std::printf("passive, 149 kt: root F_x 4/rev %.1f N, 6/rev %.1f N; F_y 4/rev %.1f N, 6/rev %.1f N; "
              "J_XY %.1f N; peak damper force %.0f N, peak piston velocity %.1f mm/s\n",
              x4.amplitude(), x6.amplitude(), y4.amplitude(), y6.amplitude(), b.model->JXY(),
              res.peak_force, 1e3 * res.peak_piston_velocity);
}

}  // namespace blade_aero_config_test
}  // namespace rths::scenario
