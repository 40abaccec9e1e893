#include "admittance_status_message.h"

#include <tf2_eigen/tf2_eigen.h>

namespace passive_force_control {

void fillAdmittanceStatus(const admittance::AdmittanceRunner& runner, AdmittanceStatus* s) {
  const admittance::AdmittanceController& c = runner.controller();
  const admittance::AdmittanceOutput& out = c.output();
  const admittance::AdmittanceFsm& fsm = c.fsm();
  const admittance::AdmittanceCounters& n = runner.counters();
  s->state = static_cast<std::uint8_t>(fsm.state());
  s->state_name = admittance::toString(fsm.state());
  s->last_transition = admittance::toString(fsm.lastTransition());
  s->stale_wrench = runner.stale();
  for (int i = 0; i < admittance::kAdmittanceAxisCount; ++i) {
    s->axis_enabled[i] = c.parameters().axes[i].enabled;
    s->axis_active[i] = out.axis_active[i] && !runner.stale();
    s->axis_limited[i] = out.axis_limited[i];
    s->offset[i] = c.axis(i).offset();
    s->offset_rate[i] = c.axis(i).rate();
    s->wrench_offset[i] = fsm.bias()[i];
    s->wrench[i] = out.corrected_wrench[i];
    s->admitted_wrench[i] = out.admitted_wrench[i];
  }
  s->landing_progress = fsm.landingProgress();
  s->calibration_progress = fsm.calibrationProgress();
  s->safe_position = tf2::toMsg(c.safeReference().position);
  s->rejected_wrench = n.rejected_wrench;
  s->rejected_desired = n.rejected_desired;
  s->rejected_odometry = n.rejected_odometry;
  s->stale_events = n.stale_events;
}

void fillAdmittanceCoupling(const admittance::AdmittanceRunner& runner, AdmittanceCoupling* m) {
  const admittance::AdmittanceController& c = runner.controller();
  m->engaged = c.fsm().state() == admittance::AdmittanceState::kEngaged;
  for (int i = 0; i < 3; ++i) {
    m->axis_enabled[i] = c.parameters().axes[i].enabled;
    m->force_offset[i] = c.fsm().bias()[i];
    m->offset[i] = c.axis(i).offset();
    m->offset_rate[i] = c.axis(i).rate();
    m->admitted_force[i] = c.output().admitted_wrench[i];
  }
}

}  // namespace passive_force_control
