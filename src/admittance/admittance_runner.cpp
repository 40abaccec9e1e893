#include "passive_force_control/admittance/admittance_runner.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>

namespace passive_force_control::admittance {

namespace {

// A clock difference as ROS measures a Duration (whole nanoseconds, then sec + 1e-9 nsec), so
// that an age of exactly stale_timeout on a simulated clock is not stale by a rounding residue.
double durationSeconds(double seconds) {
  const std::int64_t ns = std::llround(seconds * 1e9);
  const std::int64_t sec = ns / 1000000000;
  return static_cast<double>(sec) + 1e-9 * static_cast<double>(ns - sec * 1000000000);
}

void formatLine(AdmittanceLogKind kind, AdmittanceLogSeverity severity, bool repeats,
                const char* format, va_list args, AdmittanceLogLine* line) {
  line->kind = kind;
  line->severity = severity;
  line->repeats = repeats;
  std::vsnprintf(line->text.data(), line->text.size(), format, args);
}

AdmittanceLogLine makeLine(AdmittanceLogKind kind, const char* format, ...)
    __attribute__((format(printf, 2, 3)));
AdmittanceLogLine makeLine(AdmittanceLogKind kind, const char* format, ...) {
  AdmittanceLogLine line;
  va_list args;
  va_start(args, format);
  formatLine(kind, AdmittanceLogSeverity::kWarning, true, format, args, &line);
  va_end(args);
  return line;
}

}  // namespace

const char* toString(AdmittanceWrenchResult r) {
  switch (r) {
    case AdmittanceWrenchResult::kStepped:
      return "stepped";
    case AdmittanceWrenchResult::kNoDesired:
      return "no desired_pose/desired_trajectory yet: no reference";
    case AdmittanceWrenchResult::kNotFinite:
      return "external_wrench is not finite (NaN/Inf): ignored";
    case AdmittanceWrenchResult::kNoStamp:
      return "external_wrench has no stamp: ignored";
    case AdmittanceWrenchResult::kNotAfter:
      return "external_wrench stamp is not after the previous one: ignored";
  }
  return "unknown";
}

const char* toString(AdmittanceCommand c) {
  switch (c) {
    case AdmittanceCommand::kEngage:
      return "engage";
    case AdmittanceCommand::kDisengage:
      return "disengage";
    case AdmittanceCommand::kRecalibrate:
      return "recalibrate";
    case AdmittanceCommand::kReset:
      return "reset";
  }
  return "unknown";
}

AdmittanceLogLine& AdmittanceLog::add(AdmittanceLogKind kind, AdmittanceLogSeverity severity,
                                      bool repeats, const char* format, ...) {
  AdmittanceLogLine& line = lines[count < kCapacity ? count++ : kCapacity - 1];
  va_list args;
  va_start(args, format);
  formatLine(kind, severity, repeats, format, args, &line);
  va_end(args);
  return line;
}

AdmittanceRunner::AdmittanceRunner(const AdmittanceParameters& parameters)
    : controller_(parameters), period_(parameters.controlPeriod()) {}

AdmittanceWrenchOutcome AdmittanceRunner::rejectWrench(AdmittanceWrenchResult why) {
  AdmittanceWrenchOutcome out;
  out.result = why;
  out.log.lines[0] = reject(AdmittanceInput::kWrench, toString(why));
  out.log.count = 1;
  return out;
}

AdmittanceWrenchOutcome AdmittanceRunner::addWrench(double stamp, const Eigen::Vector4d& wrench,
                                                    double now) {
  if (!wrench.allFinite()) return rejectWrench(AdmittanceWrenchResult::kNotFinite);
  if (!(stamp > 0.0)) return rejectWrench(AdmittanceWrenchResult::kNoStamp);

  AdmittanceWrenchOutcome out;
  int steps = 1;
  if (have_wrench_) {
    const double gap = stamp - last_wrench_stamp_;
    const double stale_timeout = parameters().stale_timeout;
    if (gap < -kAdmittanceStampRebase) {
      ++counters_.clock_resets;
      out.clock_reset = true;
      out.stamp_jump = -gap;
      out.log.add(AdmittanceLogKind::kClockReset, AdmittanceLogSeverity::kWarning, true,
                  "wrench stamps jumped back %.3f s (clock reset?): restarting the time base",
                  -gap);
      pending_time_ = 0.0;
    } else if (gap <= 0.0) {
      return rejectWrench(AdmittanceWrenchResult::kNotAfter);
    } else if (gap > stale_timeout) {
      pending_time_ = 0.0;  // resuming after a gap: the hold already froze the reference
    } else {
      // One exact step per control period of elapsed stamp time (phase accumulator): the
      // remainder carries over, so the step count follows the stamps on average exactly.
      pending_time_ += gap;
      steps = static_cast<int>(std::floor(pending_time_ / period_ + 0.5));
      pending_time_ -= steps * period_;
    }
  }
  have_wrench_ = true;
  last_wrench_stamp_ = stamp;
  last_wrench_arrival_ = now;
  if (stale_) {
    stale_ = false;
    out.released = true;
    out.log.add(AdmittanceLogKind::kReleased, AdmittanceLogSeverity::kInfo, false,
                "external_wrench stream live, reference released");
  }

  AdmittancePose desired;
  if (!desiredAt(stamp, &desired)) {
    out.result = AdmittanceWrenchResult::kNoDesired;
    out.log.add(AdmittanceLogKind::kNoDesired, AdmittanceLogSeverity::kWarning, true, "%s",
                toString(out.result));
    return out;
  }
  const AdmittanceVehicleState vehicle = vehicleAt(stamp);
  for (int i = 0; i < steps; ++i) {
    const AdmittanceOutput& step = controller_.step(wrench, desired, vehicle);
    if (step.resume == AdmittanceResumeResult::kOnGround) {
      const AdmittanceFsm& fsm = controller_.fsm();
      out.log.add(AdmittanceLogKind::kTransition, AdmittanceLogSeverity::kWarning, false,
                  "stored calibration of t = %.2f s not resumed: on the ground (F_z - offset = "
                  "%.2f N > %.1f N); calibrating anew once hovering",
                  resume_time_, wrench[kAxisZ] - fsm.resumeOffset()[kAxisZ],
                  parameters().landing.force_threshold);
    }
    if (step.transition == AdmittanceTransition::kNone) continue;
    if (out.transition_count < AdmittanceWrenchOutcome::kMaxTransitions) {
      out.transitions[out.transition_count++] = step.transition;
    }
    logTransition(step.transition, &out.log);
  }
  out.result = AdmittanceWrenchResult::kStepped;
  out.steps = steps;
  // A sample that completes no period before the first step ever has no law output yet: the
  // idle reference, never the zero pose of an unstepped controller.
  out.reference = controller_.hasReference() ? controller_.output().reference
                                             : controller_.referenceFor(desired);
  return out;
}

bool AdmittanceRunner::heldReference(double time, AdmittancePose* reference) const {
  if (have_wrench_ && controller_.hasReference()) {
    *reference = controller_.lastReference();
    return true;
  }
  AdmittancePose desired;
  if (desiredAt(time, &desired)) {
    *reference = controller_.referenceFor(desired);
    return true;
  }
  if (!have_start_pose_) return false;
  *reference = start_pose_;
  return true;
}

void AdmittanceRunner::holdStartPose(const AdmittancePose& pose) {
  if (have_start_pose_ || !pose.position.allFinite() || !std::isfinite(pose.yaw)) return;
  start_pose_ = pose;
  have_start_pose_ = true;
}

AdmittanceTickOutcome AdmittanceRunner::tick(double now) {
  AdmittanceTickOutcome out;
  if (!have_wrench_) {
    // No stream yet (the estimator is starting): idle, the reference is the desired pose.
    stale_ = true;
    out.waiting = true;
    out.stale = true;
    out.log.add(AdmittanceLogKind::kWaiting, AdmittanceLogSeverity::kWarning, true,
                "waiting for the first external_wrench; idle, reference = desired pose");
    AdmittancePose desired;
    if (desiredAt(now, &desired)) {
      out.publish = true;
      out.reference = controller_.referenceFor(desired);
    }
    return out;
  }
  if (now < last_wrench_arrival_) last_wrench_arrival_ = now;  // the node's clock was reset
  out.wrench_age = durationSeconds(now - last_wrench_arrival_);
  out.stale = out.wrench_age > parameters().stale_timeout;
  if (out.stale && !stale_) {
    stale_ = true;
    ++counters_.stale_events;
    controller_.hold();
    out.went_stale = true;
    out.log.add(AdmittanceLogKind::kWentStale, AdmittanceLogSeverity::kWarning, false,
                "no external_wrench for %.3f s (> %.3f s): reference frozen (hold)", out.wrench_age,
                parameters().stale_timeout);
  } else if (out.stale) {
    out.log.add(AdmittanceLogKind::kHolding, AdmittanceLogSeverity::kWarning, true,
                "external_wrench stale, holding");
  }
  if (out.stale && controller_.hasReference()) {
    out.publish = true;
    out.reference = controller_.lastReference();
  }
  return out;
}

std::optional<AdmittanceLogLine> AdmittanceRunner::setDesiredPose(const AdmittancePose& pose) {
  if (!pose.position.allFinite() || !std::isfinite(pose.yaw)) {
    return reject(AdmittanceInput::kDesired, "desired_pose is not finite: ignored");
  }
  desired_pose_ = pose;
  have_desired_pose_ = true;
  use_trajectory_ = false;
  return std::nullopt;
}

std::optional<AdmittanceLogLine> AdmittanceRunner::setDesiredTrajectory(
    std::vector<AdmittanceDesiredTrajectory::Point> points) {
  std::string why;
  if (!trajectory_.set(std::move(points), &why)) {
    return reject(AdmittanceInput::kDesired, ("desired_trajectory refused: " + why).c_str());
  }
  use_trajectory_ = true;
  return std::nullopt;
}

std::optional<AdmittanceLogLine> AdmittanceRunner::setOdometry(
    double stamp, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity_world) {
  if (!std::isfinite(stamp) || !position.allFinite() || !velocity_world.allFinite()) {
    return reject(AdmittanceInput::kOdometry, "odometry is not finite: ignored");
  }
  vehicle_.valid = true;
  vehicle_.position = position;
  vehicle_.velocity = velocity_world;
  odometry_stamp_ = stamp;
  return std::nullopt;
}

unsigned AdmittanceRunner::count(AdmittanceInput input) {
  switch (input) {
    case AdmittanceInput::kWrench:
      return ++counters_.rejected_wrench;
    case AdmittanceInput::kDesired:
      return ++counters_.rejected_desired;
    case AdmittanceInput::kOdometry:
      break;
  }
  return ++counters_.rejected_odometry;
}

AdmittanceLogLine AdmittanceRunner::reject(AdmittanceInput input, const char* why) {
  constexpr AdmittanceLogKind kKinds[] = {AdmittanceLogKind::kRejectedWrench,
                                          AdmittanceLogKind::kRejectedDesired,
                                          AdmittanceLogKind::kRejectedOdometry};
  const unsigned n = count(input);
  return makeLine(kKinds[static_cast<int>(input)], "%s (%u so far)", why, n);
}

bool AdmittanceRunner::desiredAt(double time, AdmittancePose* desired) const {
  if (use_trajectory_ && !trajectory_.empty()) {
    *desired = trajectory_.sample(time);
    return true;
  }
  if (have_desired_pose_) {
    *desired = desired_pose_;
    return true;
  }
  return false;
}

AdmittanceVehicleState AdmittanceRunner::vehicleAt(double stamp) const {
  AdmittanceVehicleState v = vehicle_;
  v.valid = vehicle_.valid && std::abs(stamp - odometry_stamp_) < parameters().odometry_timeout;
  return v;
}

AdmittanceResumeOutcome AdmittanceRunner::resume(const AdmittanceStoredCalibration* stored,
                                                 const std::string& current_run_id) {
  AdmittanceResumeOutcome out;
  out.result = stored == nullptr
                   ? (parameters().resume_calibration ? AdmittanceResumeResult::kMissing
                                                      : AdmittanceResumeResult::kDisabled)
                   : controller_.resume(*stored, current_run_id);
  AdmittanceLog log;
  if (out.result == AdmittanceResumeResult::kPending) {
    resume_time_ = stored->time;
    const Eigen::Vector4d& b = controller_.fsm().resumeOffset();
    log.add(AdmittanceLogKind::kTransition, AdmittanceLogSeverity::kInfo, false,
            "stored calibration of t = %.2f s (offset [%.3f %.3f %.3f N, %.3f N m]) accepted: "
            "resumed after %.2f s without a ground reaction",
            stored->time, b[0], b[1], b[2], b[3], parameters().landing.duration);
  } else {
    // Nothing stored, or off: the ordinary start. A bad or foreign entry: say so.
    const bool ordinary = out.result == AdmittanceResumeResult::kMissing ||
                          out.result == AdmittanceResumeResult::kDisabled;
    log.add(AdmittanceLogKind::kTransition,
            ordinary ? AdmittanceLogSeverity::kInfo : AdmittanceLogSeverity::kWarning, false,
            "stored calibration not resumed: %s; calibrating anew once hovering",
            toString(out.result));
  }
  out.log = log.lines[0];
  return out;
}

AdmittanceCommandResult AdmittanceRunner::command(AdmittanceCommand command, double now) {
  switch (command) {
    case AdmittanceCommand::kEngage:
      return controller_.engage();
    case AdmittanceCommand::kDisengage:
      return controller_.disengage();
    case AdmittanceCommand::kRecalibrate:
      return controller_.recalibrate();
    case AdmittanceCommand::kReset:
      break;
  }
  AdmittancePose desired = controller_.lastReference();
  desiredAt(now, &desired);
  return controller_.reset(desired);
}

void AdmittanceRunner::logTransition(AdmittanceTransition t, AdmittanceLog* log) const {
  const AdmittanceFsm& fsm = controller_.fsm();
  const AdmittanceParameters& p = parameters();
  constexpr AdmittanceLogKind kKind = AdmittanceLogKind::kTransition;
  if (t == AdmittanceTransition::kCollision) {
    const Eigen::Vector3d& s = controller_.safeReference().position;
    log->add(kKind, AdmittanceLogSeverity::kError, false,
             "COLLISION |F| = %.1f N > %.1f N: safe reference [%.2f %.2f %.2f] until ~reset",
             fsm.correctedWrench().head<3>().norm(), p.collision.force_threshold, s.x(), s.y(),
             s.z());
  } else if (t == AdmittanceTransition::kLanded) {
    log->add(kKind, AdmittanceLogSeverity::kWarning, false,
             "landing detected (F_z > %.1f N for %.2f s): disengaged", p.landing.force_threshold,
             p.landing.duration);
  } else if (t == AdmittanceTransition::kResumed) {
    const Eigen::Vector4d& b = fsm.bias();
    log->add(kKind, AdmittanceLogSeverity::kInfo, false,
             "resumed the calibration of t = %.2f s: engaged, wrench offset [%.3f %.3f %.3f N, "
             "%.3f N m]",
             resume_time_, b[0], b[1], b[2], b[3]);
  } else if (t == AdmittanceTransition::kEngaged) {
    const Eigen::Vector4d& b = fsm.bias();
    log->add(kKind, AdmittanceLogSeverity::kInfo, false,
             "engaged, wrench offset [%.3f %.3f %.3f N, %.3f N m]", b[0], b[1], b[2], b[3]);
  } else {
    log->add(kKind, AdmittanceLogSeverity::kInfo, false, "%s -> %s", toString(t),
             toString(fsm.state()));
  }
}

AdmittanceLogSeverity AdmittanceRunner::health(const char** text) const {
  const AdmittanceState state = controller_.fsm().state();
  if (state == AdmittanceState::kCollision) {
    *text = "collision: safe reference";
    return AdmittanceLogSeverity::kError;
  }
  if (stale_) {
    *text = "external_wrench stale: reference frozen";
    return AdmittanceLogSeverity::kWarning;
  }
  *text = toString(state);
  return AdmittanceLogSeverity::kInfo;
}

}  // namespace passive_force_control::admittance
