#pragma once

#include <Eigen/Core>
#include <array>

#include "passive_force_control/admittance/admittance_axis.h"
#include "passive_force_control/admittance/admittance_force_gate.h"
#include "passive_force_control/admittance/admittance_fsm.h"
#include "passive_force_control/admittance/admittance_parameters.h"

namespace passive_force_control::admittance {

/// A pose reference for the position controller: world position (ENU) and yaw in (-pi, pi].
/// Roll and pitch are the position controller's business.
struct AdmittancePose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

/// What the controller knows about the vehicle (from odometry). Used for the automatic
/// engagement (hovering) and the collision retreat point.
struct AdmittanceVehicleState {
  bool valid = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // world
};

/// Everything one step produced, for the reference topic, the status and the diagnostics.
struct AdmittanceOutput {
  AdmittancePose reference;
  AdmittanceState state = AdmittanceState::kIdle;
  AdmittanceTransition transition = AdmittanceTransition::kNone;
  AdmittanceResumeResult resume = AdmittanceResumeResult::kNone;  // a pending resume decided
  Eigen::Vector4d offset = Eigen::Vector4d::Zero();               // e = Lambda_r - Lambda_d
  Eigen::Vector4d offset_rate = Eigen::Vector4d::Zero();          // e'
  Eigen::Vector4d corrected_wrench = Eigen::Vector4d::Zero();     // estimate - calibrated offset
  Eigen::Vector4d admitted_wrench = Eigen::Vector4d::Zero();      // what the axes integrated
  std::array<bool, kAdmittanceAxisCount> axis_active{};           // above the hysteresis gate
  std::array<bool, kAdmittanceAxisCount> axis_limited{};          // a safety limit acted
};

/// Paper V: the FSM plus four independent admittance axes around a desired pose. The reference
/// is Lambda_r = Lambda_d + e per axis (yaw wrapped to (-pi, pi]); the offset e persists when
/// the desired pose moves, so a stepped desired trajectory (Lambda_d' = Lambda_d'' = 0 between
/// steps, as in the paper) carries the compliance along. Master and slave differ only by their
/// parameters (the master's axes disabled or stiff).
class AdmittanceController {
 public:
  explicit AdmittanceController(const AdmittanceParameters& parameters);

  /// One control period: `raw_wrench` = [F_x, F_y, F_z (world, N), tau_z (about z_B, N m)] from
  /// the estimator, all finite (the caller rejects NaN). No allocation.
  const AdmittanceOutput& step(const Eigen::Vector4d& raw_wrench, const AdmittancePose& desired,
                               const AdmittanceVehicleState& vehicle);

  /// The reference for `desired` without advancing time: desired + frozen offset, or the safe
  /// reference in collision mode.
  AdmittancePose referenceFor(const AdmittancePose& desired) const;

  /// Input stream lost: zero every rate so that the offset stays where it is.
  void hold();

  AdmittanceCommandResult engage();
  AdmittanceCommandResult disengage();
  AdmittanceCommandResult recalibrate();
  /// Leaves collision mode; the offset is set so that the reference stays at the safe point.
  AdmittanceCommandResult reset(const AdmittancePose& desired);
  /// A stored calibration (AdmittanceFsm::resume; resume_calibration of the parameters).
  AdmittanceResumeResult resume(const AdmittanceStoredCalibration& stored,
                                const std::string& current_run_id);

  const AdmittanceFsm& fsm() const { return fsm_; }
  const AdmittanceAxis& axis(int i) const { return axes_[i]; }
  const AdmittanceOutput& output() const { return output_; }
  const AdmittancePose& safeReference() const { return safe_reference_; }
  /// The last reference a step (or ~reset) produced; the one a stale hold keeps publishing.
  const AdmittancePose& lastReference() const { return last_reference_; }
  /// False until the first step.
  bool hasReference() const { return have_reference_; }
  const AdmittanceParameters& parameters() const { return parameters_; }

 private:
  void stopAxes();
  void computeSafeReference(const AdmittanceVehicleState& vehicle);
  void fillOutput(const AdmittancePose& desired);
  void limitTranslationalSpeed(const Eigen::Vector3d& before);
  void limitReferenceLead(const AdmittancePose& desired, const AdmittanceVehicleState& vehicle);

  AdmittanceParameters parameters_;
  AdmittanceFsm fsm_;
  std::array<AdmittanceAxis, kAdmittanceAxisCount> axes_;
  std::array<AdmittanceForceGate, kAdmittanceAxisCount> gates_;
  Eigen::Vector4d landing_snapshot_ = Eigen::Vector4d::Zero();
  AdmittancePose safe_reference_;
  AdmittancePose last_reference_;
  bool have_reference_ = false;
  bool translational_limited_ = false;
  AdmittanceOutput output_;
};

}  // namespace passive_force_control::admittance
