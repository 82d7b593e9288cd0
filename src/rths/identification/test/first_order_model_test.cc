#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "rths/actuators/actuator.h"
#include "rths/actuators/sensors.h"
#include "rths/core/error.h"
#include "rths/identification/first_order_model.h"

namespace rths::identification {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 1e-3;

// A plant that is exactly g/(s + p) under the command hold (the exact ZOH discretization).
class ExactFirstOrder final : public actuators::Actuator {
 public:
  explicit ExactFirstOrder(FirstOrderModel m) : m_(m) {}
  std::string_view name() const override { return "exact_first_order"; }
  void Reset() override { x_ = v_ = 0; }
  void Advance(double h, double r, double, double) noexcept override {
    const double a = std::exp(-m_.pole * h);
    x_ = a * x_ + m_.gain / m_.pole * (1 - a) * r;
    v_ = m_.gain * r - m_.pole * x_;
  }
  Motion motion() const noexcept override { return {x_, v_, 0.0}; }

 private:
  FirstOrderModel m_;
  double x_ = 0, v_ = 0;
};

// Second order, unit DC gain: x'' + 2 zeta wn x' + wn^2 x = wn^2 r, RK4 with 64 substeps per
// held step (its own error is ~1e-13 of the response).
class SecondOrder final : public actuators::Actuator {
 public:
  SecondOrder(double wn, double zeta) : wn_(wn), zeta_(zeta) {}
  std::string_view name() const override { return "second_order"; }
  void Reset() override { x_ = v_ = 0; }
  void Advance(double h, double r, double, double) noexcept override {
    const int n = 64;
    const double hs = h / n;
    auto f = [&](double x, double v, double* dx, double* dv) {
      *dx = v;
      *dv = wn_ * wn_ * (r - x) - 2 * zeta_ * wn_ * v;
    };
    for (int i = 0; i < n; ++i) {
      double k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v;
      f(x_, v_, &k1x, &k1v);
      f(x_ + 0.5 * hs * k1x, v_ + 0.5 * hs * k1v, &k2x, &k2v);
      f(x_ + 0.5 * hs * k2x, v_ + 0.5 * hs * k2v, &k3x, &k3v);
      f(x_ + hs * k3x, v_ + hs * k3v, &k4x, &k4v);
      x_ += hs / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v_ += hs / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  Motion motion() const noexcept override { return {x_, v_, 0.0}; }
  std::complex<double> Evaluate(double w) const {
    return wn_ * wn_ / std::complex<double>(wn_ * wn_ - w * w, 2 * zeta_ * wn_ * w);
  }

 private:
  double wn_, zeta_;
  double x_ = 0, v_ = 0;
};

TEST(SineSweep, LinearChirpWithTaper) {
  const SineSweepSpec s;  // 0-10 Hz, 60 s, 5 mm, 1 s taper
  const auto r = SineSweep(s, kDt);
  ASSERT_EQ(r.size(), 60001u);
  EXPECT_EQ(r.front(), 0.0);
  EXPECT_NEAR(r.back(), 0.0, 1e-18);
  double peak = 0;
  for (double v : r) peak = std::max(peak, std::abs(v));
  EXPECT_LE(peak, s.amplitude_m);
  EXPECT_GT(peak, 0.999 * s.amplitude_m);
  // Zero crossings over [29, 31] s: twice the phase advance in cycles, 2 * 2 s * 5 Hz = 20.
  int crossings = 0;
  for (int k = 29000; k < 31000; ++k) crossings += (r[k] > 0) != (r[k + 1] > 0);
  EXPECT_EQ(crossings, 20);
  // The taper ends the 10 Hz sweep at rest: the last step's change is tiny next to the
  // untapered 2 pi f A dt = 0.31 mm.
  EXPECT_LT(std::abs(r[60000] - r[59999]), 2e-6);
}

TEST(SineSweep, RejectsBadSpecs) {
  SineSweepSpec s;
  s.f1_hz = 600;  // above Nyquist at 1 kHz
  EXPECT_THROW(SineSweep(s, kDt), ConfigError);
  s = {};
  s.amplitude_m = 0;
  EXPECT_THROW(s.Validate("x.toml"), ConfigError);
  s = {};
  s.taper_s = 40;
  EXPECT_THROW(s.Validate(), ConfigError);
  try {
    SineSweepSpec b;
    b.f1_hz = -1;
    b.Validate("x.toml", "identification");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("identification.f1_hz"), std::string::npos) << e.what();
  }
}

TEST(FitFirstOrder, RejectsBadData) {
  EXPECT_THROW(FitFirstOrder({1, 2, 3}, {0, 1}, kDt), ConfigError);
  EXPECT_THROW(FitFirstOrder({0, 0, 0, 0}, {0, 0, 0, 0}, kDt), ConfigError);
  EXPECT_THROW(FitFirstOrder({1, 1}, {0, 1}, kDt), ConfigError);
}

// Seed 000 Eq. (17) as the plant, the seed's sweep, LVDT noise of 20 um (1.4 x the seed's
// +-0.01 % of 140 mm linearity, as a stress). Output error recovers g and p to 0.3 % (measured
// 166.47/(s+169.28)); the equation-error estimate alone is pulled off by the noise on its
// regressor (measured 167.14/(s+169.98)).
TEST(FitFirstOrder, RecoversAKnownFirstOrderPlantFromANoisySweep) {
  const FirstOrderModel truth{166.5, 169.3};
  ExactFirstOrder plant(truth);
  actuators::DisplacementSensor lvdt({20e-6, 0, 0.0, 11});
  const auto fit = IdentifyTransferSystem(plant, nullptr, &lvdt, SineSweepSpec{}, kDt);
  ASSERT_EQ(fit.command.size(), 60001u);
  ASSERT_EQ(fit.response.size(), 60001u);
  EXPECT_NEAR(fit.model.gain / truth.gain, 1.0, 3e-3);
  EXPECT_NEAR(fit.model.pole / truth.pole, 1.0, 3e-3);
  // Residual is the sensor noise.
  EXPECT_NEAR(fit.rms_error_m, 20e-6, 1e-6);
  EXPECT_GT(fit.r_squared, 0.99);
  const double oe = std::abs(fit.model.pole / truth.pole - 1.0);
  const double ee = std::abs(fit.equation_error_model.pole / truth.pole - 1.0);
  EXPECT_GT(ee, 5 * oe) << "equation error " << fit.equation_error_model.gain << "/(s+"
                        << fit.equation_error_model.pole << ")";
  std::printf("noisy Eq. 17 plant: output error %.3f/(s+%.3f), equation error %.3f/(s+%.3f)\n",
              fit.model.gain, fit.model.pole, fit.equation_error_model.gain,
              fit.equation_error_model.pole);
  // Noise-free: exact to the optimizer's tolerance.
  const auto exact = IdentifyTransferSystem(plant, nullptr, nullptr, SineSweepSpec{}, kDt);
  EXPECT_NEAR(exact.model.pole / truth.pole, 1.0, 1e-8);
  EXPECT_NEAR(exact.model.gain / truth.gain, 1.0, 1e-8);
}

// On a second-order plant (25 Hz, zeta 0.8) the fit is the best first-order model of the sweep
// response; compared with an independent frequency-domain least-squares fit of g/(i w + p) to
// the plant's H(i w) on a uniform 0-10 Hz grid (the linear chirp spends equal time per Hz).
TEST(FitFirstOrder, SecondOrderPlantGivesTheFrequencyDomainBestFirstOrderFit) {
  SecondOrder plant(2 * kPi * 25.0, 0.8);
  const auto fit = IdentifyTransferSystem(plant, nullptr, nullptr, SineSweepSpec{}, kDt);
  // Frequency-domain fit: for a fixed p the best g is linear least squares; p by golden section.
  std::vector<double> w;
  for (int i = 1; i <= 1000; ++i) w.push_back(2 * kPi * 10.0 * i / 1000.0);
  auto best_g = [&](double p, double* cost) {
    double num = 0, den = 0;
    for (double wi : w) {
      const std::complex<double> phi = 1.0 / std::complex<double>(p, wi);
      num += std::real(plant.Evaluate(wi) * std::conj(phi));
      den += std::norm(phi);
    }
    const double g = num / den;
    double c = 0;
    for (double wi : w) c += std::norm(plant.Evaluate(wi) - g / std::complex<double>(p, wi));
    *cost = c;
    return g;
  };
  double lo = 20, hi = 2000;
  const double gr = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 200; ++it) {
    const double a = hi - gr * (hi - lo), b = lo + gr * (hi - lo);
    double ca, cb;
    best_g(a, &ca);
    best_g(b, &cb);
    (ca < cb ? hi : lo) = ca < cb ? b : a;
  }
  double c;
  const double p_fd = 0.5 * (lo + hi), g_fd = best_g(p_fd, &c);
  std::printf("second-order plant: time domain %.2f/(s+%.2f), frequency domain %.2f/(s+%.2f)\n",
              fit.model.gain, fit.model.pole, g_fd, p_fd);
  // Measured: 97.94/(s+93.57) against 97.86/(s+93.46) (0.12 %).
  EXPECT_NEAR(fit.model.pole / p_fd, 1.0, 0.01);
  EXPECT_NEAR(fit.model.gain / g_fd, 1.0, 0.01);
  // The fit is not exact: a first-order model leaves a residual on a second-order plant.
  EXPECT_GT(fit.rms_error_m, 1e-6);
  EXPECT_GT(fit.r_squared, 0.99);
}

}  // namespace
}  // namespace rths::identification
