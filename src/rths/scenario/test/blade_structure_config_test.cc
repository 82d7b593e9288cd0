// Blade files that give the structure: the EH101-class blade loads, its modes are those of a
// direct rotating-beam solution built from the file's TOML by hand, and they agree with closed
// forms the FE was not derived from (Southwell rigid-lag frequency, centrifugal force, first mass
// moment and Lock-number flap damping of a uniform hinged blade); the damper stroke per unit mode
// agrees with a finite difference of the attachment geometry; bad keys name file, key and value.
#include "rths/scenario/blade_structure_config.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

#include "rths/core/error.h"
#include "rths/core/testing/files.h"
#include "rths/scenario/blade_config.h"
#include "rths/structures/rotating_beam.h"

namespace rths::scenario {
namespace blade_structure_config_test {

namespace fs = std::filesystem;
using structures::BladeModeKind;
using structures::kBladeModes;
const std::string kFile = std::string(RTHS_SOURCE_DIR) + "/data/rotor/blade_eh101_class.toml";

std::string ReadAll(const std::string& path) { return testing::ReadTextFile(path); }

// Writes text to a fresh file in the test's temporary directory and returns its path.
std::string WriteTemp(const std::string& name, const std::string& text) {
  return testing::WriteTempFile("rths_blade_structure_test", name, text);
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadBladeFile(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The file's structure, read with toml++ directly (not through the reader under test).
struct Raw {
  toml::table t;
  double R, e, m, kp, ei_flap, ei_lag, gj, i_theta, omega, rho, a, c;
};
Raw ReadRaw() {
  Raw r;
  r.t = toml::parse_file(kFile);
  const toml::table& s = *r.t["structure"].as_table();
  const toml::table& sec = *s["sections"].as_array()->front().as_table();
  r.R = s["radius"].value<double>().value();
  r.e = s["hinge_offset"].value<double>().value();
  r.kp = s["pitch_link_stiffness"].value<double>().value();
  r.m = sec["mass_per_length"].value<double>().value();
  r.ei_flap = sec["flap_stiffness"].value<double>().value();
  r.ei_lag = sec["lag_stiffness"].value<double>().value();
  r.gj = sec["torsion_stiffness"].value<double>().value();
  r.i_theta = sec["polar_inertia"].value<double>().value();
  r.omega = 2 * std::numbers::pi * r.t["rotor_speed_hz"].value<double>().value();
  const toml::table& ad = *s["aerodynamic_damping"].as_table();
  r.rho = ad["air_density"].value<double>().value();
  r.a = ad["lift_slope"].value<double>().value();
  r.c = ad["chord"].value<double>().value();
  return r;
}

TEST(BladeStructure, Eh101FileModesEqualADirectRotatingBeamSolution) {
  const structures::RotorBladeParams p = ReadBladeFile(kFile);
  const Raw r = ReadRaw();
  structures::RotatingBeamParams b;
  b.radius = r.R;
  b.hinge_offset = r.e;
  b.rotor_speed = r.omega;
  b.pitch_link_stiffness = r.kp;
  b.sections = {{r.e, r.m, r.ei_flap, r.ei_lag, r.gj, r.i_theta}};
  const auto modes = structures::SolveRotatingBeam(b, 6);
  structures::BladeModeSelection sel;
  sel.damper_station = r.e + p.damper_arm.x();
  const auto direct = structures::ToBladeModes(modes, b, sel);
  for (int i = 0; i < kBladeModes; ++i) {
    SCOPED_TRACE(direct[i].name);
    EXPECT_EQ(p.modes[i].name, direct[i].name);
    EXPECT_DOUBLE_EQ(p.modes[i].frequency_per_rev, direct[i].frequency_per_rev);
    EXPECT_DOUBLE_EQ(p.modes[i].inertia, direct[i].inertia);
    EXPECT_DOUBLE_EQ(p.modes[i].lag_rotation, direct[i].lag_rotation);
    EXPECT_DOUBLE_EQ(p.modes[i].flap_rotation, direct[i].flap_rotation);
    EXPECT_DOUBLE_EQ(p.modes[i].twist_rotation, direct[i].twist_rotation);
  }
  EXPECT_EQ(p.hinge, Eigen::Vector3d(r.e, 0, 0));
  // The first torsion frequency of an independent finite-difference model with the same root
  // spring (scripts/blade/eh101_class_blade.py, "coupled first torsion": 2.9515/rev).
  for (const auto& m : p.modes)
    if (m.kind == BladeModeKind::kTwist) { EXPECT_NEAR(m.frequency_per_rev, 2.9515, 1e-3); }
}

TEST(BladeStructure, FirstLagFrequencyIsBelowTheSouthwellRigidLagValue) {
  // Rayleigh quotient of the rigid lag rotation of a uniform hinged blade: λ² = 3e / (2(R − e))
  // (an upper bound; the elastic blade bends slightly and lies just below it). The class range of
  // articulated rotors with lag dampers is 0.25–0.35/rev (first lag mode).
  const structures::RotorBladeParams p = ReadBladeFile(kFile);
  const Raw r = ReadRaw();
  const double closed = 3 * r.e / (2 * (r.R - r.e));
  const structures::BladeMode& lag1 = p.modes[0];
  ASSERT_EQ(lag1.name, "lag1");
  const double l2 = lag1.frequency_per_rev * lag1.frequency_per_rev;
  EXPECT_LE(l2, closed * (1 + 1e-9));
  EXPECT_GT(l2, 0.97 * closed);
  // Rigid-mode inertia per unit tip-equivalent rotation: m (R − e)³/3.
  EXPECT_NEAR(lag1.inertia, r.m * std::pow(r.R - r.e, 3) / 3, 0.02 * lag1.inertia);
}

TEST(BladeStructure, RootLoadsAndFlapDampingFollowTheUniformBladeClosedForms) {
  const structures::RotorBladeParams p = ReadBladeFile(kFile);
  const Raw r = ReadRaw();
  const double L = r.R - r.e;
  // Centrifugal force T(e) = m Ω² (R² − e²)/2.
  EXPECT_NEAR(p.root_load_steady(0), r.m * r.omega * r.omega * (r.R * r.R - r.e * r.e) / 2, 1e-6);
  int flap1 = -1;
  for (int i = 0; i < kBladeModes; ++i)
    if (p.modes[i].name == "flap1") flap1 = i;
  ASSERT_GE(flap1, 0);
  // flap1 is close to the rigid flap rotation (tip-normalized): first mass moment m L²/2, hinge
  // rotation 1, so F_z per unit φ = F_cf, and per unit φ̈ = −m L²/2.
  EXPECT_NEAR(p.root_load_acceleration(2, flap1), -r.m * L * L / 2, 0.02 * r.m * L * L / 2);
  EXPECT_NEAR(p.root_load_displacement(2, flap1), p.root_load_steady(0),
              0.03 * p.root_load_steady(0));
  // Hover flap damping of the rigid flap rotation about the offset hinge:
  // ν = ½ ρ a c Ω ∫ s (s − e)² ds / (2 I ω), I = m L³/3, plus the structural 1 %; with e = 0 this
  // is γ/16.
  const double integral = std::pow(r.R, 4) / 4 - 2 * r.e * std::pow(r.R, 3) / 3 +
                          r.e * r.e * r.R * r.R / 2 - std::pow(r.e, 4) / 12;
  const double c_aero = 0.5 * r.rho * r.a * r.c * r.omega * integral;
  const double w = p.modes[flap1].frequency_per_rev * r.omega;
  const double nu = 0.01 + c_aero / (2 * r.m * L * L * L / 3 * w);
  EXPECT_NEAR(p.modes[flap1].damping_ratio, nu, 0.03 * nu);
}

TEST(BladeStructure, DamperStrokePerModeIsTheFiniteDifferenceOfTheAttachmentGeometry) {
  const structures::RotorBladeParams p = ReadBladeFile(kFile);
  const structures::RotorBlade blade(p);
  const structures::ModalVector dl = structures::DamperStrokePerMode(p);
  const double h = 1e-6;
  for (int i = 0; i < kBladeModes; ++i) {
    SCOPED_TRACE(p.modes[i].name);
    structures::ModalVector phi = structures::ModalVector::Zero(), zero = phi;
    structures::DamperKinematics plus, minus;
    phi(i) = h;
    blade.Kinematics(0.0, phi, zero, plus);
    phi(i) = -h;
    blade.Kinematics(0.0, phi, zero, minus);
    const double fd = (plus.length - minus.length) / (2 * h);
    EXPECT_NEAR(dl(i), fd, 1e-6 * std::max(1.0, std::abs(fd)));
    if (p.modes[i].kind == BladeModeKind::kTwist) {
      // Pitch strokes the damper: the inclined damper line (hub lug below the pitch axis).
      EXPECT_GT(std::abs(fd), 0.01 * std::abs(p.modes[i].twist_rotation));
      EXPECT_GT(std::abs(fd), 1e-3);
    }
  }
}

TEST(BladeStructure, ProvisionalForcingGivesTheSeedPistonVelocityForTheUndampedLagMode) {
  // RF = I (1 − λ²) (V / Ω) / (dL_D/dφ), V = 350 mm/s (seed 000 Sec. 3), on lag1 at 1/rev.
  const structures::RotorBladeParams p = ReadBladeFile(kFile);
  const structures::ModalVector dl = structures::DamperStrokePerMode(p);
  const structures::BladeMode& lag1 = p.modes[0];
  const double rf = lag1.inertia * (1 - lag1.frequency_per_rev * lag1.frequency_per_rev) *
                    (0.350 / p.rotor_speed) / std::abs(dl(0));
  EXPECT_NEAR(std::hypot(p.rf_cos(0, 1), p.rf_sin(0, 1)), rf, 0.005 * rf);
  for (int i = 1; i < kBladeModes; ++i) EXPECT_EQ(p.rf_cos.row(i).norm(), 0.0);
}

TEST(BladeStructure, PerModeDampingAndCollectiveCouplingReachTheirModes) {
  std::string text = ReadAll(kFile);
  for (auto [from, to] : {std::pair<std::string, std::string>{
                              "lag_damping_ratio = 0.01", "lag_damping_ratio = [0.01, 0.02, 0.03]"},
                          {"collective_coupling = false", "collective_coupling = true"},
                          {"[structure.aerodynamic_damping]", "[structure.unused]"}}) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  // The aerodynamic-damping table renamed away is an unknown key; drop it entirely.
  const std::size_t a = text.find("[structure.unused]");
  const std::size_t b = text.find("[[structure.sections]]");
  text.erase(a, b - a);
  const structures::RotorBladeParams p = ReadBladeFile(WriteTemp("coupled.toml", text));
  const Raw r = ReadRaw();
  structures::RotatingBeamParams beam;
  beam.radius = r.R;
  beam.hinge_offset = r.e;
  beam.rotor_speed = r.omega;
  beam.pitch_link_stiffness = r.kp;
  beam.collective_pitch = p.theta0;
  beam.sections = {{r.e, r.m, r.ei_flap, r.ei_lag, r.gj, r.i_theta}};
  structures::BladeModeSelection sel;
  sel.damper_station = r.e + p.damper_arm.x();
  const auto direct = structures::ToBladeModes(structures::SolveRotatingBeam(beam, 6), beam, sel);
  int coupled = 0;
  for (int i = 0; i < kBladeModes; ++i) {
    SCOPED_TRACE(p.modes[i].name);
    EXPECT_DOUBLE_EQ(p.modes[i].frequency_per_rev, direct[i].frequency_per_rev);
    EXPECT_DOUBLE_EQ(p.modes[i].flap_rotation, direct[i].flap_rotation);
    EXPECT_DOUBLE_EQ(p.modes[i].lag_rotation, direct[i].lag_rotation);
    if (p.modes[i].kind != BladeModeKind::kTwist && p.modes[i].flap_rotation != 0.0 &&
        p.modes[i].lag_rotation != 0.0)
      ++coupled;
    if (p.modes[i].name == "lag2") { EXPECT_EQ(p.modes[i].damping_ratio, 0.02); }
    if (p.modes[i].name == "lag3") { EXPECT_EQ(p.modes[i].damping_ratio, 0.03); }
    if (p.modes[i].name == "flap1") { EXPECT_EQ(p.modes[i].damping_ratio, 0.01); }  // no aero table
  }
  EXPECT_EQ(coupled, 7);  // θ0 ≠ 0 couples every bending mode
}

std::string Edited(const std::string& from, const std::string& to) {
  std::string text = ReadAll(kFile);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(BladeStructure, BadStructureKeysNameFileKeyAndValue) {
  struct Case {
    std::string from, to, key, value;
  };
  const std::vector<Case> cases = {
      {"root = \"articulated\"", "root = \"teetering\"", "structure.root", "teetering"},
      {"bending_elements = 40", "bending_elements = 40\nbending_elemnts = 3",
       "structure.bending_elemnts", "3"},
      {"mass_per_length = 20.81", "mass_per_length = -1.0", "structure.sections[0].mass_per_length",
       "-1"},
      {"radius = 9.295", "radius = 0.2", "structure.radius", "0.2"},
      {"lag_damping_ratio = 0.01", "lag_damping_ratio = [0.01, 0.02]",
       "structure.lag_damping_ratio", "0.01"},
      {"damper_arm = [0.30,", "damper_arm = [12.0,", "damper_arm", "12"},
      {"damper_arm = [", "hinge = [0.5, 0.0, 0.0]\ndamper_arm = [", "hinge", "0.5"},
      {"torsion_stiffness = 1.593e5", "torsion_stiffness = 0.0",
       "structure.sections[0].torsion_stiffness", "0"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    SCOPED_TRACE(c.key);
    const std::string path = WriteTemp(fmt::format("bad{}.toml", k), Edited(c.from, c.to));
    const std::string err = ErrorOf(path);
    EXPECT_NE(err.find(path), std::string::npos) << err;
    EXPECT_NE(err.find(c.key), std::string::npos) << err;
    EXPECT_NE(err.find(c.value), std::string::npos) << err;
  }
  // [[modes]] together with [structure].
  const std::string both =
      WriteTemp("both.toml", ReadAll(kFile) +
                                 "\n[[modes]]\nname = \"lag1\"\nkind = \"lag\"\n"
                                 "frequency_per_rev = 0.3\ninertia = 1.0\n");
  EXPECT_NE(ErrorOf(both).find("modes"), std::string::npos);
  // The hand-entered root-load model with [structure].
  const std::string rl =
      WriteTemp("rl.toml", ReadAll(kFile) + "\n[root_loads]\ncentrifugal_force = 1.0\n");
  EXPECT_NE(ErrorOf(rl).find("root_loads.centrifugal_force"), std::string::npos) << ErrorOf(rl);
}

}  // namespace blade_structure_config_test
}  // namespace rths::scenario
