#include "passive_force_control/mpc/linear_mpc_supervisor.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <utility>

#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control::mpc {

const char* toString(OdometryUse use) {
  switch (use) {
    case OdometryUse::kUsed:
      return "used";
    case OdometryUse::kUnusable:
      return "unusable";
    case OdometryUse::kStale:
      return "stale";
    case OdometryUse::kBackwards:
      return "stamp not after the previous one";
  }
  return "?";
}

std::array<std::pair<const char*, unsigned>, 8> SupervisorCounters::named() const {
  return {{{"commands", commands},
           {"failsafe_commands", failsafe_commands},
           {"rejected_reference", rejected_reference},
           {"rejected_trajectory", rejected_trajectory},
           {"rejected_odometry", rejected_odometry},
           {"stale_odometry", stale_odometry},
           {"odometry_backwards", odometry_backwards},
           {"rejected_wrench", rejected_wrench}}};
}

LinearMpcSupervisor::LinearMpcSupervisor(const LinearMpcParameters& params,
                                         const LinearMpcSafetyParameters& safety,
                                         std::unique_ptr<LinearMpcQpSolver> solver)
    : params_(params), safety_(safety), mpc_(params, std::move(solver)) {
  safety_.validate();
}

ReferenceCheck LinearMpcSupervisor::setReference(const MpcReferencePoint& hold) {
  ReferenceCheck check = checkReference(hold, safety_.flight_volume);
  if (check == ReferenceCheck::kAccepted && !mpc_.setReference(hold)) {
    check = ReferenceCheck::kNotFinite;
  }
  if (check != ReferenceCheck::kAccepted) {
    countRejectedReference(std::string("reference ") + toString(check));
    return check;
  }
  has_reference_ = true;
  return check;
}

ReferenceCheck LinearMpcSupervisor::setTrajectory(const MpcReferenceTrajectory& trajectory) {
  ReferenceCheck check = trajectory.check(safety_.flight_volume);
  if (check == ReferenceCheck::kAccepted && !mpc_.setTrajectory(trajectory)) {
    check = ReferenceCheck::kNotFinite;
  }
  if (check != ReferenceCheck::kAccepted) {
    countRejectedTrajectory(toString(check));
    return check;
  }
  has_reference_ = true;
  return check;
}

void LinearMpcSupervisor::countRejectedReference(const std::string& why) {
  ++counters_.rejected_reference;
  counters_.last_rejection = why;
}

void LinearMpcSupervisor::countRejectedTrajectory(const std::string& why) {
  ++counters_.rejected_trajectory;
  counters_.last_rejection = "trajectory: " + why;
}

void LinearMpcSupervisor::countRejectedWrench(const std::string& why) {
  ++counters_.rejected_wrench;
  counters_.last_rejection = why;
}

SupervisorStep LinearMpcSupervisor::onOdometry(const model::RigidBodyState& state, double stamp,
                                               double now, double wall_now) {
  const double age = now - stamp;
  if (age > safety_.odometry_timeout) {
    ++counters_.stale_odometry;
    SupervisorStep step =
        failsafe(OdometryUse::kStale, "stale (" + std::to_string(age) + " s old)", now);
    step.age = age;
    return step;
  }
  if (has_odometry_ && !(stamp > last_stamp_)) {
    ++counters_.odometry_backwards;
    SupervisorStep step = failsafe(OdometryUse::kBackwards, toString(OdometryUse::kBackwards), now);
    step.age = age;
    return step;
  }
  SupervisorStep step;
  step.age = age;
  if (!has_reference_ && !holding_initial_) {
    // No reference yet: hold where the vehicle is (not checked against the flight volume: it
    // is where the vehicle already flies).
    MpcReferencePoint hold;
    hold.position = state.position;
    hold.yaw = model::yawFromQuaternion(state.orientation);
    mpc_.setReference(hold);
    holding_initial_ = true;
    step.initial_hold = true;
  }
  if (lost_since_) {
    // Observer and warm start are stale after a failsafe: start the MPC over.
    step.resumed_after = now - *lost_since_;
    mpc_.reset();
    lost_since_.reset();
  }
  const auto start = std::chrono::steady_clock::now();
  step.command = mpc_.computeCommand(state, stamp);
  step.solve_microseconds =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  has_odometry_ = true;
  last_stamp_ = stamp;
  // The silence is counted from the odometry's stamp, not from when it was handled: `now` (the
  // simulated clock in lockstep) may lag behind the chain, so a handling time would make the
  // watchdog depend on the machine's load; a stamp cannot.
  last_used_time_ = stamp;
  last_used_wall_ = wall_now;
  ++counters_.commands;
  counters_.last_solve_us = step.solve_microseconds;
  counters_.max_solve_us = std::max(counters_.max_solve_us, step.solve_microseconds);
  counters_.mean_solve_us +=
      (step.solve_microseconds - counters_.mean_solve_us) / counters_.commands;
  return step;
}

SupervisorLevel LinearMpcSupervisor::health(const char** summary) const {
  if (lost_since_) {
    *summary = "no usable odometry: failsafe";
    return SupervisorLevel::kError;
  }
  if (!has_odometry_ || mpc_.lastSolve().fallback) {
    *summary = has_odometry_ ? "QP failed: LQR fallback" : "waiting for odometry";
    return SupervisorLevel::kWarn;
  }
  *summary = "tracking";
  return SupervisorLevel::kOk;
}

SupervisorStep LinearMpcSupervisor::onUnusableOdometry(const std::string& why, double now) {
  ++counters_.rejected_odometry;
  return failsafe(OdometryUse::kUnusable, why, now);
}

std::optional<AttitudeThrustCommand> LinearMpcSupervisor::onWatchdog(double now, double wall_now) {
  if (!has_odometry_) return std::nullopt;  // never armed: nothing to keep in the air
  if (now - last_used_time_ <= safety_.odometry_timeout ||
      wall_now - last_used_wall_ <= safety_.odometry_timeout) {
    return std::nullopt;
  }
  return failsafe(OdometryUse::kUnusable, "", now).command;
}

double LinearMpcSupervisor::watchdogDelay(double now, double wall_now) const {
  if (!has_odometry_) return std::numeric_limits<double>::infinity();
  // onWatchdog needs both silences beyond the timeout: the later of the two deadlines.
  return std::max(last_used_time_ + safety_.odometry_timeout - now,
                  last_used_wall_ + safety_.odometry_timeout - wall_now);
}

SupervisorStep LinearMpcSupervisor::failsafe(OdometryUse use, const std::string& why, double now) {
  if (!why.empty()) counters_.last_rejection = "odometry " + why;
  // The failsafe clock runs from the last usable odometry (or from now, if none came yet).
  if (!lost_since_) lost_since_ = has_odometry_ ? last_used_time_ : now;
  ++counters_.failsafe_commands;
  SupervisorStep step;
  step.use = use;
  step.failsafe = true;
  step.command = failsafeCommand(params_, safety_, now - *lost_since_);
  return step;
}

}  // namespace passive_force_control::mpc
