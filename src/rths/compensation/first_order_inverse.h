// rths compensation: exact inverse of a first-order nominal model of the transfer system (seed 000
// Sec. 3.1 Step 3; the nominal model is Eq. (17), G_n(s) = 166.5 / (s + 169.3)).
//
// With G_n(s) = g / (s + p) (identification/first_order_model.h), the feed-forward cancellation
// controller is exactly its inverse, G_n^-1(s) = (s + p) / g. It is improper, but the numerical
// substructure gives the target's displacement AND velocity, so no differentiation is needed:
//   command u_k = (v_t + p x_t) / g,
// with (x_t, v_t) the target at t_k+1 (the end of the step over which u_k is held). Through the
// plant x' = -p x + g u this reproduces x = x_t exactly for a continuous command; the held
// command leaves only the hold's error (the staircase of end-of-step values leads the
// continuous command by dt/2 on average: x - x_t ~ (dt/2) v_t, O(dt)).
// Phase lead of the inverse at w: arg((i w + p) / g) = atan(w / p), a lead of atan(w/p)/w
// (seed 000: 5.87 ms at 3.5 Hz for the inverse of Eq. (17); analysis/phase_delay.h).
// Reduced-accuracy compensators for the Eq. (20) scan: any (s + a) / b, i.e. FirstOrderModel
// {gain = b, pole = a}; FirstOrderModel::Scaled(lambda) keeps the DC gain and lengthens the time
// constant ((s + 245) / 241 is lambda = 1.447 applied to Eq. (17)).
// The measured displacement and the current are not used (pure feed-forward). Step path:
// allocation-free, never throws.
#pragma once

#include "rths/compensation/compensator.h"
#include "rths/identification/first_order_model.h"

namespace rths::compensation {

class FirstOrderInverse final : public Compensator {
 public:
  // Throws rths::ConfigError unless gain > 0 and pole >= 0, both finite.
  explicit FirstOrderInverse(identification::FirstOrderModel model);

  std::string_view name() const override { return "first_order_inverse"; }
  void Reset() override {}
  double Command(const Motion& target, double measured, double current) noexcept override {
    return (target.v + model_.pole * target.x) / model_.gain;
  }
  const identification::FirstOrderModel& model() const { return model_; }
  // Lead of the compensator at f (s, positive = lead): atan(2 pi f / p) / (2 pi f).
  double PhaseLead(double frequency_hz) const;

 private:
  identification::FirstOrderModel model_;
};

}  // namespace rths::compensation
