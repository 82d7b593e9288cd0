#include "rths/hybrid/hybrid_test.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace rths::hybrid {

Motion InitialTarget(TestParts& parts) {
  parts.substructure->Reset();
  if (parts.substructure->differentiate_target()) return {};
  return parts.scaling.ToSpecimenMotion(parts.substructure->target());
}

HybridTest::HybridTest(TestParts parts) : p_(std::move(parts)) {
  if (!p_.substructure) throw std::invalid_argument("HybridTest: the numerical substructure is required");
  if (p_.steps < 1) throw std::invalid_argument("HybridTest: steps < 1");
  const Tick excitation = p_.substructure->excitation_steps();
  if (excitation >= 0 && excitation < p_.steps)
    throw std::invalid_argument(
        fmt::format("HybridTest: the excitation has {} samples for {} steps", excitation + 1, p_.steps));
  if (p_.damper_substeps < 1) throw std::invalid_argument("HybridTest: damper_substeps < 1");
  if (!(p_.safe_ramp_s >= 0.0)) throw std::invalid_argument("HybridTest: safe_ramp_s < 0");
  failsafe_ = Failsafe(p_.failsafe, p_.time.dt());
  ramp_ticks_ = static_cast<Tick>(std::llround(p_.safe_ramp_s * p_.time.rate_hz()));
  if (!p_.lab) {
    auto lab = std::make_unique<EmulatedLab>(p_.time.dt(), p_.damper_substeps, p_.actuator.get(), p_.damper.get(),
                                             p_.lvdt.get(), p_.load_cell.get(), p_.specimen_in_actuator);
    emulated_ = lab.get();
    p_.lab = std::move(lab);
  }
  sensed_.assign(static_cast<std::size_t>(p_.substructure->n_sensed()), 0.0);
  DeclareChannels();
  rec_.Reserve(static_cast<std::size_t>(p_.steps + 1 + ramp_ticks_));
  Reset();
}

// Channels (names and units are the signals.h5 contract read by rths plot): the time, the
// substructure's, the interface's under the kind's names, the blend's, the chain's, the
// utilization and the safe-ramp flag.
void HybridTest::DeclareChannels() {
  const LoopChannels& c = p_.channels;
  auto add = [this](const ChannelName& n, const char* unit) {
    return n.name.empty() ? -1 : rec_.Add(n.name, unit, n.description);
  };
  ch_.t = rec_.Add("t", "s", "time");
  p_.substructure->DeclareChannels(rec_);
  ch_.target = add(c.target, "m");
  ch_.target_v = add(c.target_velocity, "m/s");
  ch_.command = add(c.command, "m");
  ch_.measured = add(c.measured, "m");
  ch_.measured_true = add(c.measured_true, "m");
  ch_.velocity = add(c.velocity, "m/s");
  ch_.force_true = add(c.force_true, "N");
  ch_.force_measured = add(c.force_measured, "N");
  ch_.coil = add(c.coil_current, "A");
  if (p_.blend) p_.blend->DeclareChannels(rec_);
  ch_.fed_back = add(c.force_fed_back, "N");
  if (p_.semi_active) p_.semi_active->DeclareChannels(rec_);
  if (p_.envelope)
    ch_.utilization = rec_.Add("utilization", "-", "actuator capacity utilization |F|/F_max + (v/v_max)^2");
  ch_.safe = add(c.safe_ramp, "1");
}

void HybridTest::Reset() {
  k_ = 0;
  stopped_ = false;
  stop_requested_ = nullptr;
  trip_requested_ = nullptr;
  stop_ = {};
  live_phase_.store(0, std::memory_order_relaxed);
  live_reason_.store(nullptr, std::memory_order_relaxed);
  rec_.Clear();
  failsafe_.Reset();
  env_ = {};
  if (p_.envelope) env_.limit = p_.envelope->limit;
  target_ = InitialTarget(p_);
  if (emulated_) emulated_->SetInitialMotion(target_);
  p_.lab->Reset();
  if (p_.compensator) p_.compensator->Reset();
  lab_cmd_ = {};
  lab_fb_ = {};
  lab_status_ = LabStatus::kOk;
  ramp_left_ = 0;
  in_ramp_ = false;
  pending_reason_ = {};
  d_hist_[0] = d_hist_[1] = d_hist_[2] = 0.0;
  command_ = measured_x_ = measured_f_ = fed_back_f_ = current_ = utilization_ = 0;
  Substructure& sub = *p_.substructure;
  // With direct coupling the specimen starts with the target's motion.
  if (!p_.actuator) lab_fb_.velocity_m_s = target_.v;
  if (p_.blend) p_.blend->Reset(target_);
  if (p_.semi_active) {
    if (!sensed_.empty()) sub.Sense(sensed_);
    p_.semi_active->Reset(sensed_, LabReading{});
    current_ = p_.semi_active->lab_current();
  }
  RecordSample();
}

void HybridTest::SetLab(std::unique_ptr<LabSide> lab) {
  if (!lab) throw std::invalid_argument("HybridTest::SetLab: null lab");
  emulated_ = nullptr;
  p_.lab = std::move(lab);
  Reset();
}

void HybridTest::RequestStop(const char* reason) noexcept { stop_requested_ = reason; }

bool HybridTest::Finish(std::string_view reason) noexcept {
  stopped_ = true;
  live_reason_.store(reason.data(), std::memory_order_relaxed);  // static, NUL-terminated strings
  live_phase_.store(2, std::memory_order_relaxed);
  stop_.reason = reason;
  stop_.tick = k_;
  stop_.time_s = p_.time.TimeOf(k_);
  stop_.safe_ramp_s = 0.0;
  return false;
}

// Safe stop: hold the actuator where it was last measured (or at rest if that is not finite)
// and ramp the current to zero.
bool HybridTest::BeginSafeStop(std::string_view reason) noexcept {
  pending_reason_ = reason;
  trip_tick_ = k_;
  trip_time_ = p_.time.TimeOf(k_);
  hold_x_ = std::isfinite(measured_x_) ? measured_x_ : 0.0;
  ramp_current0_ = std::isfinite(current_) ? current_ : 0.0;
  ramp_left_ = ramp_ticks_;
  in_ramp_ = true;
  live_reason_.store(reason.data(), std::memory_order_relaxed);
  live_phase_.store(1, std::memory_order_relaxed);
  return true;
}

// One step of the safe stop: the lab holds the actuator at the position measured at the trip and
// the current goes linearly to zero; the numerical model is frozen.
bool HybridTest::SafeRampStep() noexcept {
  const double s = static_cast<double>(ramp_left_ - 1) / static_cast<double>(ramp_ticks_);
  current_ = ramp_current0_ * s;
  if (p_.semi_active) p_.semi_active->Override(current_);
  lab_cmd_ = {hold_x_, 0.0, 0.0, current_};
  command_ = hold_x_;
  const LabStatus st = p_.lab->Exchange(k_, lab_cmd_, lab_fb_);
  measured_x_ = lab_fb_.displacement_m;
  measured_f_ = lab_fb_.force_N;
  ++k_;
  --ramp_left_;
  RecordSample();
  if (ramp_left_ == 0 || st == LabStatus::kLost) {
    stopped_ = true;
    stop_.reason = pending_reason_;
    stop_.tick = trip_tick_;
    stop_.time_s = trip_time_;
    stop_.safe_ramp_s = p_.time.TimeOf(k_) - trip_time_;
    live_phase_.store(2, std::memory_order_relaxed);
    return false;
  }
  return true;
}

// A trip asked for from outside starts the safe stop; a stop request ends the test at once.
bool HybridTest::StopRequested() noexcept {
  if (const char* trip = trip_requested_.load()) {
    if (ramp_ticks_ == 0) return !Finish(trip);
    BeginSafeStop(trip);
    SafeRampStep();
    return true;
  }
  const char* why = stop_requested_.load();
  if (!why && external_stop_) why = external_stop_->load();
  if (why) return !Finish(why);
  return false;
}

bool HybridTest::Step() noexcept {
  if (stopped_) return false;
  if (ramp_left_ > 0) return SafeRampStep();
  if (StopRequested()) return !stopped_;
  Substructure& sub = *p_.substructure;
  // 1. Excitation and numerical substructure, first half.
  sub.Predict(k_);
  // 2. Interface kinematics and scaling.
  TargetMotion();
  // 3-4. Compensator and lab side.
  ExchangeWithLab(current_);
  // 5. Force blend.
  fed_back_f_ = p_.blend ? p_.blend->Blend(k_, p_.time.TimeOf(k_ + 1), target_, measured_f_) : measured_f_;
  // 6. Numerical substructure, second half.
  sub.Correct(k_, p_.scaling.ToModelForce(fed_back_f_));
  ++k_;
  // 7. Semi-active chain.
  SenseAndControl();
  // 8. Envelope, failsafe and recording.
  MonitorEnvelope();
  return CheckAndRecord();
}

// The target at specimen scale from the substructure's interface motion at t_{k+1}. The
// velocity and acceleration of a displacement-only target are BDF2 and its 4-point analogue
// (both second order), first-order differences until the history fills at the start from rest.
void HybridTest::TargetMotion() noexcept {
  const Motion m = p_.substructure->target();
  if (!p_.substructure->differentiate_target()) {
    target_ = p_.scaling.ToSpecimenMotion(m);
    return;
  }
  const double dt = p_.time.dt();
  const double d1 = p_.scaling.ToSpecimenDisplacement(m.x);
  const double d0 = d_hist_[0], dm1 = d_hist_[1], dm2 = d_hist_[2];
  target_ = {d1, (3.0 * d1 - 4.0 * d0 + dm1) / (2.0 * dt), (2.0 * d1 - 5.0 * d0 + 4.0 * dm1 - dm2) / (dt * dt)};
  if (k_ < 2) {
    target_.v = (d1 - d0) / dt;
    target_.a = k_ == 0 ? 0.0 : (d1 - 2.0 * d0 + dm1) / (dt * dt);
  }
  d_hist_[2] = dm1;
  d_hist_[1] = d0;
  d_hist_[0] = d1;
}

// The compensator turns the target into the actuator command from the last measured
// displacement and coil current; the lab steps once and returns its readings.
void HybridTest::ExchangeWithLab(double current) noexcept {
  if (p_.actuator && p_.compensator)
    command_ = p_.compensator->Command(target_, measured_x_, lab_fb_.coil_current_A);
  else
    command_ = target_.x;
  lab_cmd_ = {command_, target_.v, target_.a, current};
  lab_status_ = p_.lab->Exchange(k_, lab_cmd_, lab_fb_);
  measured_x_ = lab_fb_.displacement_m;
  measured_f_ = p_.damper ? lab_fb_.force_N : 0.0;
}

void HybridTest::SenseAndControl() noexcept {
  if (!p_.semi_active) return;
  if (!sensed_.empty()) p_.substructure->Sense(sensed_);
  p_.semi_active->Update(sensed_, LabReading{measured_x_, lab_fb_.velocity_m_s, measured_f_, lab_fb_.coil_current_A});
  current_ = p_.semi_active->lab_current();
}

void HybridTest::MonitorEnvelope() noexcept {
  if (!p_.envelope) return;
  utilization_ = p_.envelope->Utilization(measured_f_, lab_fb_.velocity_m_s);
  ++env_.steps;
  if (utilization_ > env_.max_utilization || !std::isfinite(utilization_)) env_.max_utilization = utilization_;
  if (utilization_ > 0.5) ++env_.above_0p5;
  if (utilization_ > 0.75) ++env_.above_0p75;
  if (utilization_ > env_.limit) ++env_.above_limit;
}

// The failsafe sees what a rig controller sees: the measured displacement and force, the rod's
// velocity, the tracking error and the substructure's response; a failed model (the specimen's,
// the blend's, the substructure's) is failsafe:nonfinite.
bool HybridTest::CheckAndRecord() noexcept {
  const Substructure& sub = *p_.substructure;
  Trip trip = failsafe_.Check(measured_x_, lab_fb_.velocity_m_s, measured_f_,
                              p_.actuator ? measured_x_ - target_.x : 0.0, sub.response(), target_.x);
  if (trip == Trip::kNone && (!p_.lab->healthy() || !sub.healthy() || (p_.blend && !p_.blend->healthy())))
    trip = Trip::kNonFinite;
  RecordSample();
  if (lab_status_ == LabStatus::kLost) return Finish("failsafe:link");
  if (trip != Trip::kNone) {
    if (ramp_ticks_ == 0) return Finish(TripReason(trip));
    return BeginSafeStop(TripReason(trip));
  }
  if (k_ >= p_.steps) return Finish("completed");
  return true;
}

void HybridTest::RecordSample() noexcept {
  auto set = [this](int ch, double v) {
    if (ch >= 0) rec_.Set(ch, v);
  };
  rec_.Set(ch_.t, p_.time.TimeOf(k_));
  p_.substructure->Record(rec_, k_);
  set(ch_.target, target_.x);
  set(ch_.target_v, target_.v);
  set(ch_.command, command_);
  set(ch_.measured, p_.actuator ? measured_x_ : target_.x);
  set(ch_.measured_true, p_.actuator ? lab_fb_.displacement_true_m : target_.x);
  set(ch_.velocity, lab_fb_.velocity_m_s);
  set(ch_.force_true, lab_fb_.force_true_N);
  set(ch_.force_measured, measured_f_);
  set(ch_.coil, p_.damper ? lab_fb_.coil_current_A : 0.0);
  if (p_.blend) p_.blend->Record(rec_);
  set(ch_.fed_back, fed_back_f_);
  if (p_.semi_active) p_.semi_active->Record(rec_);
  set(ch_.utilization, utilization_);
  set(ch_.safe, in_ramp_ ? 1.0 : 0.0);
  rec_.Commit();
}

StopInfo HybridTest::Run(const std::function<void(Tick, Tick)>& progress, Tick every) {
  while (Step()) {
    if (progress && every > 0 && k_ % every == 0) progress(k_, p_.steps);
  }
  if (progress) progress(k_, p_.steps);
  return stop_;
}

}  // namespace rths::hybrid
