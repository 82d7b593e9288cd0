// rths hybrid: one real-time hybrid test — the one loop every test kind steps, and the only place
// that knows the loop order. A test is made of parts (loop_parts.h): a numerical substructure,
// the lab side (actuator, specimen, sensors), a force blend, a semi-active chain, an envelope
// monitor; the building of seed 002, the rotor blade of seed 000 and the rail vehicle of seed 003
// are substructures, and any part combines with any other.
//
// Loop order for the step t_k -> t_{k+1} (all quantities at t_k known; seed 002 Fig. 1, seed 000
// Fig. 4, seed 003 Fig. 12, and the DESIGN loop):
//   1. excitation and numerical substructure, first half (Substructure::Predict): the model
//      advances to t_{k+1} with the fed-back force of t_k held (the building: p_k = G f_k −
//      M L x''_g,k and, for schemes that integrate the whole step, the estimate p̂_{k+1} =
//      G f_k − M L x''_g,k+1; the blade: one RK4 step; the vehicle: one exact step with the
//      track linear over the step);
//   2. interface kinematics and scaling: the target motion at the specimen's scale, d_t =
//      s_d × the substructure's interface motion; where the substructure gives the displacement
//      only, the velocity and acceleration are backward differences of d_t (BDF2 and its 4-point
//      analogue, both second order; first order until the history fills);
//   3. compensator (with an actuator): the command from the target, the last measured
//      displacement and the coil current; with direct coupling the command is the target;
//   4. lab side (lab_side.h): the actuator advances one step, the specimen integrates its
//      substeps (or the rig co-simulates it), the LVDT and the load cell read x_m, F_m — in this
//      process (EmulatedLab) or in an `rths lab` process over the lab link;
//   5. force blend: the force to feed back, F_fb = F_m (no blend) or seed 000's
//      (1 − γ) F_num + γ F_m;
//   6. numerical substructure, second half (Substructure::Correct) with s_f × F_fb;
//   7. semi-active chain: the damper current over the next step from the substructure's sensors
//      and the lab's readings at t_{k+1};
//   8. envelope monitor (the actuator's capacity utilization), failsafe on what a rig controller
//      sees (x_m, the rod velocity, F_m, the tracking error x_m − d_t, the substructure's
//      response), then sample k+1 is recorded.
//
// Safe stop: when the failsafe trips, the loop does not stop at once. For `safe_ramp_s` it keeps
// stepping the lab with the actuator held at its last measured position and the damper current
// ramped linearly to zero, the numerical model frozen (the samples are recorded with
// safe_ramp = 1); then it stops with the trip's reason, stop.time_s being the trip time. A lost
// lab link (failsafe:link) cannot be ramped through: the loop stops at once and the rig holds on
// its own (docs/lab-link.md). safe_ramp_s = 0 stops at the trip.
// Step() allocates nothing, takes no lock and does no I/O (a test proves it).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rths/actuators/actuator.h"
#include "rths/actuators/performance_envelope.h"
#include "rths/actuators/sensors.h"
#include "rths/compensation/compensator.h"
#include "rths/core/recording.h"
#include "rths/core/time.h"
#include "rths/dampers/damper.h"
#include "rths/hybrid/failsafe.h"
#include "rths/hybrid/lab_side.h"
#include "rths/hybrid/loop_parts.h"

namespace rths::hybrid {

// The names (and descriptions) the loop's interface channels have in a kind's recording — the
// signals.h5 contract its users read (docs/scenarios.md, its signals.h5 lists). An empty name is not recorded.
struct ChannelName {
  std::string name, description;
};
struct LoopChannels {
  ChannelName target{"xd", "desired (target) interface displacement, specimen scale"};
  ChannelName target_velocity{};
  ChannelName command{"xc", "actuator command"};
  ChannelName measured{"xm", "measured actuator displacement"};
  ChannelName measured_true{};
  ChannelName velocity{"vm", "actuator velocity"};
  ChannelName force_true{"fd", "damper force (specimen, true)"};
  ChannelName force_measured{"fm", "measured damper force (load cell, specimen scale)"};
  ChannelName coil_current{"i_coil", "damper coil current"};
  ChannelName force_fed_back{};
  ChannelName safe_ramp{"safe_ramp", "1 while the safe stop after a failsafe trip holds the actuator and ramps the current to zero"};
};

// The actuator's capacity utilization against its envelope (seed 000 Fig. 9) from F_m and the
// rod velocity: U = |F|/F_max + (v/v_max)²; the maximum and the fractions of steps above 0.5,
// 0.75 and the envelope's limit.
struct EnvelopeStats {
  double max_utilization = 0.0;
  Tick steps = 0, above_0p5 = 0, above_0p75 = 0, above_limit = 0;
  double limit = 0.75;
  double fraction_above_0p5() const { return steps ? static_cast<double>(above_0p5) / steps : 0.0; }
  double fraction_above_0p75() const { return steps ? static_cast<double>(above_0p75) / steps : 0.0; }
  double fraction_above_limit() const { return steps ? static_cast<double>(above_limit) / steps : 0.0; }
};

struct TestParts {
  std::unique_ptr<Substructure> substructure;              // required
  std::unique_ptr<dampers::Damper> damper;                // null: no specimen (zero force)
  int damper_substeps = 1;
  std::unique_ptr<actuators::Actuator> actuator;          // null: direct coupling
  // The actuator advances the specimen itself (an actuators::RigActuator; the test attaches the
  // specimen to it).
  bool specimen_in_actuator = false;
  std::unique_ptr<compensation::Compensator> compensator;  // null: command = target
  std::unique_ptr<actuators::DisplacementSensor> lvdt;    // null: ideal
  std::unique_ptr<ForceSensor> load_cell;                 // null: ideal
  std::unique_ptr<LabSide> lab;                           // null: EmulatedLab over the parts above
  std::unique_ptr<ForceBlend> blend;                      // null: F_fb = F_m
  std::unique_ptr<SemiActive> semi_active;                // null: zero current
  std::optional<actuators::PerformanceEnvelope> envelope;  // the utilization monitor (optional)
  TimeBase time{1024.0};
  Tick steps = 0;
  InterfaceScaling scaling;
  FailsafeConfig failsafe;
  double safe_ramp_s = 0.5;  // safe stop after a failsafe trip (0: stop at once)
  LoopChannels channels;
};

struct StopInfo {
  // completed | failsafe:<limit> | signal | operator: always a static string, so setting it in
  // the step path allocates nothing.
  std::string_view reason = "completed";
  double time_s = 0.0;  // when the stop was decided (a trip's time, before the safe ramp)
  Tick tick = 0;
  double safe_ramp_s = 0.0;  // length of the safe ramp that followed (0: none)
};

// The target interface motion at t = 0 (specimen side) of these parts: the substructure reset and
// its target scaled (zero for a substructure whose target is differentiated). What an emulated
// lab with direct coupling starts its specimen with (EmulatedLab::SetInitialMotion).
Motion InitialTarget(TestParts& parts);

class HybridTest {
 public:
  // Throws std::invalid_argument when the substructure is missing, steps < 1, the excitation is
  // shorter than the steps, or specimen_in_actuator is set without a RigActuator.
  explicit HybridTest(TestParts parts);

  // Back to t = 0 at rest; clears the recording.
  void Reset();
  // One loop step. Returns false when the test has stopped (end reached or failsafe trip).
  bool Step() noexcept;
  // Steps until the end or a stop; progress(tick, steps) is called every `progress_every` ticks.
  StopInfo Run(const std::function<void(Tick, Tick)>& progress = {}, Tick progress_every = 0);
  // Asks the loop to stop at the next step; safe to call from another thread or a signal
  // handler. reason: a static string such as "signal" or "operator".
  void RequestStop(const char* reason) noexcept;
  // Asks for a failsafe trip at the next step (e.g. "failsafe:overrun" from the real-time
  // executive): the safe stop runs, then the test stops with that reason. Thread-safe.
  void RequestTrip(const char* reason) noexcept { trip_requested_ = reason; }
  // Also stop when *flag becomes non-null (e.g. set by a SIGINT handler to "signal").
  void WatchStopFlag(const std::atomic<const char*>* flag) noexcept { external_stop_ = flag; }
  // The dashboard's live `current_scale` for the semi-active chain (SemiActive::SetCurrentScale).
  void SetCurrentScale(const std::atomic<double>* scale) noexcept {
    if (p_.semi_active) p_.semi_active->SetCurrentScale(scale);
  }

  // Where the test is, for monitors on other threads: 0 running, 1 safe ramp after a trip,
  // 2 stopped; live_reason() is the trip reason during the ramp and the stop reason once
  // stopped (null while running normally). Relaxed atomics: any thread.
  int live_phase() const noexcept { return live_phase_.load(std::memory_order_relaxed); }
  const char* live_reason() const noexcept { return live_reason_.load(std::memory_order_relaxed); }

  const Recording& recording() const { return rec_; }
  Recording& recording() { return rec_; }  // e.g. to attach a sink (the journal) before Run
  const StopInfo& stop() const { return stop_; }
  const FailsafeWatch& failsafe_watch() const { return failsafe_.watch(); }
  const EnvelopeStats& envelope_stats() const { return env_; }
  Tick tick() const { return k_; }
  const TestParts& parts() const { return p_; }
  Substructure& substructure() { return *p_.substructure; }
  const Substructure& substructure() const { return *p_.substructure; }
  bool has_damper() const { return p_.damper != nullptr; }
  bool has_transfer_system() const { return p_.actuator != nullptr; }
  // Replaces the lab side (e.g. by the lab-link client); call before Run. Resets the test.
  void SetLab(std::unique_ptr<LabSide> lab);
  // Recording capacity: steps + 1 samples plus the safe ramp.
  std::size_t capacity() const { return rec_.capacity(); }

 private:
  void DeclareChannels();
  void RecordSample() noexcept;
  bool Finish(std::string_view reason) noexcept;  // sets stop_ and returns false
  bool SafeRampStep() noexcept;
  bool BeginSafeStop(std::string_view reason) noexcept;
  bool StopRequested() noexcept;                   // a stop or trip asked for from outside
  void TargetMotion() noexcept;                    // step 2
  void ExchangeWithLab(double current) noexcept;   // steps 3-4 (sets lab_status_)
  void SenseAndControl() noexcept;                 // step 7
  void MonitorEnvelope() noexcept;
  bool CheckAndRecord() noexcept;                  // step 8

  TestParts p_;
  EmulatedLab* emulated_ = nullptr;  // the lab side, when it is the in-process one made here
  Recording rec_;
  StopInfo stop_;
  Failsafe failsafe_;
  EnvelopeStats env_;
  Tick k_ = 0;
  bool stopped_ = false;
  std::atomic<const char*> stop_requested_{nullptr};
  std::atomic<const char*> trip_requested_{nullptr};
  const std::atomic<const char*>* external_stop_ = nullptr;
  std::atomic<int> live_phase_{0};
  std::atomic<const char*> live_reason_{nullptr};

  // Loop state at t_k.
  std::vector<double> sensed_;   // the substructure's sensors (n_sensed values)
  Motion target_;                // target interface motion, specimen scale
  double d_hist_[3] = {0, 0, 0};  // target interface displacement at t_k, t_{k-1}, t_{k-2}
  double command_ = 0, measured_x_ = 0, measured_f_ = 0, fed_back_f_ = 0, current_ = 0;
  double utilization_ = 0;
  LabStatus lab_status_ = LabStatus::kOk;
  LabCommand lab_cmd_;
  LabFeedback lab_fb_;
  // Safe stop after a trip.
  Tick ramp_ticks_ = 0, ramp_left_ = 0;
  std::string_view pending_reason_;
  double ramp_current0_ = 0, hold_x_ = 0, trip_time_ = 0;
  Tick trip_tick_ = 0;
  bool in_ramp_ = false;

  // Recording channel handles (-1: not recorded).
  struct Channels {
    int t = -1, target = -1, target_v = -1, command = -1, measured = -1, measured_true = -1, velocity = -1,
        force_true = -1, force_measured = -1, coil = -1, fed_back = -1, utilization = -1, safe = -1;
  } ch_{};
};

}  // namespace rths::hybrid
