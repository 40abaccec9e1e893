#include "linear_mpc_messages.h"

namespace passive_force_control {

void fillAttitudeThrust(const mpc::AttitudeThrustCommand& cmd, const ros::Time& stamp,
                        const std::string& frame, AttitudeThrust* out) {
  out->header.stamp = stamp;
  out->header.frame_id = frame;
  out->roll = cmd.roll;
  out->pitch = cmd.pitch;
  out->yaw_rate = cmd.yaw_rate;
  out->thrust = cmd.thrust;
}

mpc::AdmittanceCoupling couplingFromMsg(const AdmittanceCoupling& msg,
                                        const mpc::AdmittanceCoupling& model) {
  mpc::AdmittanceCoupling state = model;
  state.engaged = msg.engaged;
  for (int i = 0; i < 3; ++i) {
    state.axis_enabled[i] = msg.axis_enabled[i];
    state.force_offset[i] = msg.force_offset[i];
    state.offset[i] = msg.offset[i];
    state.offset_rate[i] = msg.offset_rate[i];
    state.admitted_force[i] = msg.admitted_force[i];
  }
  state.time = msg.header.stamp.toSec();
  return state;
}

void diagnoseLinearMpc(const mpc::LinearMpcSupervisor& supervisor,
                       const mpc::ReferencePairing& pairing,
                       diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const mpc::LinearMpc& mpc = supervisor.mpc();
  const mpc::SupervisorCounters& c = supervisor.counters();
  const char* summary = "";
  stat.summary(static_cast<std::uint8_t>(supervisor.health(&summary)), summary);
  stat.add("solver", mpc.solverName());
  stat.add("disturbance_source", mpc::toString(mpc.parameters().disturbance_source));
  for (const auto& [name, value] : c.named()) stat.add(name, value);
  stat.add("solve_time_last_us", c.last_solve_us);
  stat.add("solve_time_mean_us", c.mean_solve_us);
  stat.add("solve_time_max_us", c.max_solve_us);
  stat.add("solver_iterations_last", mpc.lastSolve().iterations);
  stat.add("fallback_count", mpc.fallbackCount());
  stat.add("last_rejection", c.last_rejection);
  stat.add("chain_wait_for_reference", pairing.parameters().wait_for_reference);
  for (const auto& [name, value] : pairing.counters().named()) stat.add(name, value);
  const Eigen::Vector3d& d = mpc.disturbance();
  stat.addf("disturbance_accel", "%.3f %.3f %.3f", d.x(), d.y(), d.z());
  const Eigen::Vector3d& known = mpc.knownDisturbance();
  stat.addf("known_disturbance_accel", "%.3f %.3f %.3f", known.x(), known.y(), known.z());
}

}  // namespace passive_force_control
