// rths lablink: an OpenFresco / OpenSees "SimApp" TCP server, so that an OpenSees
// GenericClient element (or another OpenFresco SimApp client) can drive an rths specimen.
//
// Protocol (OpenFresco's SimAppElemServer conventions; docs/lab-link.md has the message table):
//   1. The client connects and sends int32[11], native byte order: sizeCtrl[5], sizeDaq[5]
//      (disp, vel, accel, force, time), dataSize. The server answers nothing. GenericClient
//      sends sizeCtrl = {n, n, n, 0, 1}, sizeDaq = {0, 0, 0, n, 0}, dataSize >= max(1+3n+1, n²).
//   2. Every message after that is exactly dataSize f64, native byte order, the action in slot 0:
//        1 open, 2 setup        no-ops (as OpenFresco), no reply
//        3 set trial response   disp[n], vel, accel, force, time follow from slot 1 in that
//                               order, each present when its sizeCtrl is non-zero; no reply
//        5 commit state         no reply
//        6 get daq response     reply: disp, vel, accel, force, time packed from slot 0 per sizeDaq
//        7/8/9/10/11            get disp/vel/accel/force/time: reply with that part alone at its
//                               sizeDaq offset (for GenericClient: forces from slot 0)
//        12/13/14/15            initial stiffness / tangent stiffness / damping / mass:
//                               reply an n×n matrix, column-major, from slot 0
//        99 end                 the server closes the connection, no reply
//      Replies are dataSize f64, zero where nothing is written. Any other action (4 execute,
//      98 shutdown, …) is an error: the server closes the connection and Serve throws.
// Unlike OpenFresco, the socket has TCP_NODELAY and receive/send timeouts, handshake sizes are
// checked against the specimen, and only loopback is served unless allow_remote.
#pragma once

#include <array>
#include <span>
#include <string>

#include "rths/dampers/damper.h"
#include "rths/dampers/linear_viscous.h"
#include "rths/lablink/endpoint.h"

namespace rths::lablink {

// What a SimApp server drives: n = size() degrees of freedom.
class SimAppSpecimen {
 public:
  virtual ~SimAppSpecimen() = default;
  virtual int size() const = 0;
  // A trial response; v and a are empty when the client does not send them, t is NaN when it
  // sends no time.
  virtual void SetTrial(std::span<const double> d, std::span<const double> v,
                        std::span<const double> a, double t) = 0;
  virtual void GetForce(std::span<double> f) = 0;
  virtual void Commit() = 0;
  // action 12 initial stiffness, 13 tangent stiffness, 14 damping, 15 mass: n×n, column-major.
  virtual void Matrix(int action, std::span<double> nxn) = 0;
};

// The handshake's sizes, in OpenFresco's order (disp, vel, accel, force, time).
struct SimAppSizes {
  std::array<int, 5> ctrl{}, daq{};
  int data_size = 0;
};
inline constexpr int kSimAppMaxDataSize = 1 << 16;
// "" when a specimen of n DOF can be served with these sizes, else what is wrong, in one line.
std::string CheckSimAppSizes(const SimAppSizes& s, int n);

class SimAppServer {
 public:
  // Binds and listens (port 0: ephemeral). Refuses a non-loopback address unless allow_remote.
  explicit SimAppServer(const Endpoint& listen, bool allow_remote = false);
  ~SimAppServer();
  SimAppServer(const SimAppServer&) = delete;
  SimAppServer& operator=(const SimAppServer&) = delete;
  int port() const { return port_; }

  // Accepts one client (waiting up to timeout_s) and serves it until action 99; returns the
  // number of trial steps (action 3). timeout_s is also the receive and send timeout of every
  // message. Throws std::runtime_error naming the problem (bad handshake, unsupported action,
  // timeout, connection closed without 99) after closing the connection.
  long Serve(SimAppSpecimen& specimen, double timeout_s = 10.0);
  const SimAppSizes& sizes() const { return sizes_; }  // of the last handshake

 private:
  int fd_ = -1;
  int port_ = 0;
  bool allow_remote_ = false;
  SimAppSizes sizes_;
};

// A rths damper as a 1-DOF SimApp specimen.
//
// The Damper interface cannot copy or revert its state, so the adapter treats the damper as a
// physical specimen would be treated (and as OpenFresco's GenericClient, which refuses
// revertToLastCommit): every trial whose time t is later than the last one advances the damper
// from the last trial motion to the new one over h = t − t_last (Damper::Advance, motion linear
// over the interval, the command held); a trial at the same time (an implicit integrator's
// iteration) does not advance it and is counted in retrials(). With one trial per committed
// step (explicit integrators, the RTHS case) this is exactly "stepped from the committed state
// over the time since the last commit". Without a velocity channel v = (x − x_last)/h; without
// a time channel each trial lasts step_s. Force = the damper's force (positive resisting
// positive motion, as OpenSees' resisting force). Matrices are the documented small-signal
// values given in the options (for a linear viscous damper: k and c, SmallSignal()).
struct DamperSpecimenOptions {
  double command = 0;    // held command (A for MR dampers)
  double stiffness = 0;  // N/m: replies to 12 and 13
  double damping = 0;    // N·s/m: reply to 14
  double mass = 0;       // kg: reply to 15
  double step_s = 0;     // s per trial when the client sends no time (0: time required)
};
DamperSpecimenOptions SmallSignal(const dampers::LinearViscousParams& p);

class DamperSpecimen final : public SimAppSpecimen {
 public:
  explicit DamperSpecimen(dampers::Damper& damper, DamperSpecimenOptions options = {});
  int size() const override { return 1; }
  void SetTrial(std::span<const double> d, std::span<const double> v, std::span<const double> a,
                double t) override;
  void GetForce(std::span<double> f) override;
  void Commit() override { ++commits_; }
  void Matrix(int action, std::span<double> nxn) override;
  long advances() const { return advances_; }
  long retrials() const { return retrials_; }
  long commits() const { return commits_; }

 private:
  dampers::Damper& damper_;
  DamperSpecimenOptions o_;
  Motion last_{};
  double last_t_ = 0;
  long advances_ = 0, retrials_ = 0, commits_ = 0;
};

}  // namespace rths::lablink
