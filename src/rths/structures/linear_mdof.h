// rths structures: linear multi-degree-of-freedom numerical substructure with one damper.
//
//   M x'' + C x' + K x = G f − M L x''_g                                   (seed 002 Eq. 1)
//
// x: displacements relative to the ground (m); f: the damper force acting on the structure (N,
// after the interface scaling); G: damper-force influence vector; L: ground-acceleration
// influence vector; x''_g: ground acceleration (m/s^2). The damper's elongation conjugate to f
// is d = −Gᵀ x (the work f·d' that the damper absorbs is the work −(G f)ᵀ x' taken from the
// structure), so for seed 002 (G = [−1, 0, 0]ᵀ) the damper stroke is the first-floor
// displacement.
//
// State-space form (seed 002 Eq. 7–11): z = [x; x'], u = [x''_g; f],
//   z' = A z + B u,  A = [0 I; −M⁻¹K −M⁻¹C],  B = [0 0; −L M⁻¹G].
// Outputs: floor displacements x, inter-storey drifts x_i − x_{i−1} (x_0 = 0), absolute
// accelerations x''_abs = x'' + L x''_g = M⁻¹(G f − C x' − K x), and the five measurements
// of seed 002 Eq. (12)–(15): y = [x''_abs,1..3, x_1, f] = C_meas z + D_meas u.
#pragma once

#include <Eigen/Dense>
#include <string>

namespace rths::structures {

struct LinearMdofParams {
  Eigen::MatrixXd M, C, K;  // n×n, SI (kg, N·s/m, N/m)
  Eigen::VectorXd G, L;     // n
  std::string name = "linear_mdof";
  // Throws rths::ConfigError naming the matrix when sizes disagree, M is not symmetric
  // positive definite, K or C is not symmetric positive semi-definite, or entries are non-finite.
  void Validate(std::string_view where = {}) const;
};

// Seed 002 Eq. (2)–(6): the benchmark three-storey building, converted from kN, mm, s to SI.
LinearMdofParams BenchmarkBuilding3Dof();

class LinearMdof {
 public:
  explicit LinearMdof(LinearMdofParams p);

  int n() const { return static_cast<int>(p_.M.rows()); }
  const LinearMdofParams& params() const { return p_; }
  const Eigen::MatrixXd& M() const { return p_.M; }
  const Eigen::MatrixXd& C() const { return p_.C; }
  const Eigen::MatrixXd& K() const { return p_.K; }
  const Eigen::VectorXd& G() const { return p_.G; }
  const Eigen::VectorXd& L() const { return p_.L; }
  const Eigen::MatrixXd& Minv() const { return minv_; }

  // Seed 002 Eq. (8)–(9) and (13)–(14).
  const Eigen::MatrixXd& A() const { return a_; }
  const Eigen::MatrixXd& B() const { return b_; }
  const Eigen::MatrixXd& Cmeas() const { return cmeas_; }
  const Eigen::MatrixXd& Dmeas() const { return dmeas_; }

  // Load vector p = G f − M L x''_g written into out (size n); allocation-free.
  void Load(double f, double ag, Eigen::Ref<Eigen::VectorXd> out) const noexcept;
  // Absolute accelerations M⁻¹(G f − C v − K x) into out; allocation-free.
  void AbsoluteAcceleration(const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& v, double f,
                            Eigen::Ref<Eigen::VectorXd> out) const noexcept;
  // Damper elongation d = −Gᵀ x and its rate.
  double InterfaceDisplacement(const Eigen::Ref<const Eigen::VectorXd>& x) const noexcept {
    // Three floors (the step path, every step): Eigen's dot product in its order, the first
    // two terms as one SSE2 pair, then the third, without its reduction machinery (the same
    // bits; core/small_product.h).
    if (x.size() == 3 && p_.G.size() == 3) {
      const double* g = p_.G.data();
      return -((g[0] * x[0] + g[1] * x[1]) + g[2] * x[2]);
    }
    return -p_.G.dot(x);
  }
  // Undamped natural frequencies (Hz), ascending.
  Eigen::VectorXd NaturalFrequenciesHz() const;

 private:
  LinearMdofParams p_;
  Eigen::MatrixXd minv_, minv_c_, minv_k_, a_, b_, cmeas_, dmeas_;
  Eigen::VectorXd minv_g_, ml_;
};

}  // namespace rths::structures
