#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "passive_force_control/model/firefly_parameters.h"
#include "passive_force_control/model/rigid_body_state.h"
#include "passive_force_control/mpc/linear_mpc_disturbance_observer.h"
#include "passive_force_control/mpc/linear_mpc_model.h"
#include "passive_force_control/mpc/linear_mpc_parameters.h"
#include "passive_force_control/mpc/linear_mpc_qp_solver.h"
#include "passive_force_control/mpc/linear_mpc_reference.h"

namespace passive_force_control::mpc {

/// What goes to the autopilot (AttitudeThrust): body roll and pitch (ZYX), yaw rate, thrust.
struct AttitudeThrustCommand {
  double roll = 0.0;      // rad
  double pitch = 0.0;     // rad
  double yaw_rate = 0.0;  // rad/s
  double thrust = 0.0;    // N
};

/// What the MPC needs of the admittance controller (paper V), world frame.
struct AdmittanceCoupling {
  bool engaged = false;                                      // its FSM is ENGAGED
  std::array<bool, 3> axis_enabled{};                        // x, y, z may move the reference
  Eigen::Vector3d force_offset = Eigen::Vector3d::Zero();    // calibrated offset [N]
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();          // e = reference - desired [m]
  Eigen::Vector3d offset_rate = Eigen::Vector3d::Zero();     // e' [m/s]
  Eigen::Vector3d admitted_force = Eigen::Vector3d::Zero();  // F it integrates (gated) [N]
  // Its axes (eq. 25): virtual_mass e'' + damping e' + stiffness e = F. The MPC predicts the
  // reference over its horizon with this model under the current F; virtual_mass <= 0 on an
  // axis: no prediction there (the reference is held).
  Eigen::Vector3d virtual_mass = Eigen::Vector3d::Zero();  // kg
  Eigen::Vector3d damping = Eigen::Vector3d::Zero();       // N s/m
  Eigen::Vector3d stiffness = Eigen::Vector3d::Zero();     // N/m
  double time = 0.0;                                       // s, on the clock of computeCommand

  /// virtual_mass, damping, stiffness of the x, y, z axes from an admittance configuration
  /// (`admittance.axes.<x|y|z>`, config/admittance.yaml); ParameterError naming a bad key.
  void readModel(const ParameterReader& root);
};

/// Facts about the last computeCommand(), for diagnostics and tests.
struct MpcSolveInfo {
  bool solved = false;    // the QP solver succeeded
  bool fallback = false;  // the LQR fallback made the command
  int iterations = 0;     // solver iterations of the last solve
  double cost = 0.0;      // QP objective 1/2 U'HU + g'U at the solution
};

/// Linear MPC for position and attitude of a multirotor after Kamel et al. (condensed QP over
/// the inputs, box limits on roll/pitch command and thrust, penalties on state, input and
/// input rate). Solved in the heading frame (world rotated by the current yaw), so the roll and
/// pitch limits bound the body angles that are sent. Yaw by a P law with a rate limit.
/// Offset-free by a disturbance acceleration (internal observer or measured wrench) that shifts
/// the prediction and the steady-state input reference. No allocation per computeCommand().
class LinearMpc {
 public:
  LinearMpc(const LinearMpcParameters& params, std::unique_ptr<LinearMpcQpSolver> solver = nullptr);

  /// Holds one pose (velocity and acceleration zero). Validation is the caller's (see
  /// checkReference); non-finite values are refused here too and return false.
  bool setReference(const MpcReferencePoint& hold);
  /// Follows a time-stamped trajectory; false (and the old reference kept) if not finite.
  bool setTrajectory(const MpcReferenceTrajectory& trajectory);
  const MpcReferenceTrajectory& reference() const { return reference_; }

  /// The force estimator's world-frame external force [N] at `time`: the measured disturbance
  /// of the external_wrench source, and of the observer source while the admittance is engaged.
  void setMeasuredForce(const Eigen::Vector3d& force_world, double time);
  /// The admittance controller's state (docs/control_design.md). While it is engaged (and it
  /// and the force are fresh) the observer source takes the measured force minus the offset on
  /// the enabled axes as known, its observer estimates only the rest (model error), and the
  /// reference moves on at the admittance's rate over the horizon; otherwise the observer is
  /// the full offset-free one. False (and nothing changed) if a value is not finite.
  bool setAdmittanceState(const AdmittanceCoupling& state);

  /// One control step on the state measured at `time` (s): feeds the observer, solves the QP,
  /// returns the command. On solver failure the LQR fallback (saturated) is used and counted.
  AttitudeThrustCommand computeCommand(const model::RigidBodyState& state, double time);

  /// Forget observer, warm start and input history (e.g. after a long gap or re-arming).
  void reset();

  const MpcSolveInfo& lastSolve() const { return info_; }
  int fallbackCount() const { return fallback_count_; }
  /// Disturbance acceleration currently used, world frame [m/s^2].
  const Eigen::Vector3d& disturbance() const { return disturbance_world_; }
  /// Its known (measured) part, world frame [m/s^2]; the rest is the observer's.
  const Eigen::Vector3d& knownDisturbance() const { return known_accel_; }
  /// True while the measured force is a known disturbance (external_wrench with a fresh
  /// wrench, or observer with the admittance engaged).
  bool forceKnown() const { return known_split_.active; }
  /// Estimated input bias of the attitude loop [roll, pitch command, rad].
  const Eigen::Vector2d& attitudeBias() const { return attitude_bias_; }
  /// Predicted positions (world) at t, t + dt, ..., t + N dt of the last solve.
  const std::vector<Eigen::Vector3d>& predictedPositions() const { return predicted_world_; }
  /// Optimal input sequence of the last solve, heading frame, linear thrust (3N).
  const Eigen::VectorXd& inputSequence() const { return inputs_; }

  const LinearMpcParameters& parameters() const { return params_; }
  const LinearMpcModel& model() const { return model_; }
  const MpcStateMatrix& terminalWeight() const { return terminal_weight_; }
  const Eigen::Matrix<double, kMpcInputSize, kMpcStateSize>& lqrGain() const { return lqr_gain_; }
  const char* solverName() const { return solver_->name(); }

  /// Builds the heading-frame MPC state from a rigid-body state (helper for tests, tools).
  static MpcState headingState(const model::RigidBodyState& state, double* yaw = nullptr);

 private:
  void buildCondensedProblem();
  void fillReferences(double time, double yaw);
  /// Which part of the measured force is known: active, per-axis mask and offset [N].
  struct KnownSplit {
    bool active = false;
    Eigen::Vector3d mask = Eigen::Vector3d::Zero();
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    bool operator==(const KnownSplit& o) const {
      return active == o.active && mask == o.mask && offset == o.offset;
    }
    Eigen::Vector3d accel(const Eigen::Vector3d& force, double mass) const {
      return active ? Eigen::Vector3d(mask.cwiseProduct(force - offset) / mass)
                    : Eigen::Vector3d::Zero();
    }
  };
  KnownSplit knownSplit(double time) const;
  void estimateDisturbance(const MpcState& x0, const Eigen::Vector3d& velocity, double time);
  void predictDisturbance(const MpcState& x0, double yaw, const MpcInput& u, double time);
  MpcInput fallbackInput(const MpcState& x0) const;

  LinearMpcParameters params_;
  LinearMpcModel model_;
  std::unique_ptr<LinearMpcQpSolver> solver_;
  MpcDisturbanceObserver observer_;
  int n_;  // horizon steps

  MpcStateMatrix q_ = MpcStateMatrix::Zero();
  MpcStateMatrix terminal_weight_ = MpcStateMatrix::Zero();
  Eigen::Matrix<double, kMpcInputSize, kMpcStateSize> lqr_gain_ =
      Eigen::Matrix<double, kMpcInputSize, kMpcStateSize>::Zero();

  // Condensed prediction X = Phi x0 + S w + Gamma U (X stacks x_1..x_N), w = E (d - g e_z).
  Eigen::MatrixXd phi_;             // 8N x 8
  Eigen::MatrixXd gamma_;           // 8N x 3N
  Eigen::MatrixXd s_;               // 8N x 8: sum of A^i
  Eigen::MatrixXd hessian_;         // 3N x 3N
  Eigen::MatrixXd gradient_state_;  // 3N x 8N: Gamma' Qbar
  Eigen::VectorXd r_bar_;           // 3N: input weights
  Eigen::MatrixXd rate_previous_;   // 3N x 3: D' Rd e (u_{-1} term)
  Eigen::VectorXd lower_, upper_;   // 3N

  // Per-solve buffers (allocated once).
  Eigen::VectorXd free_response_;         // 8N
  Eigen::VectorXd state_ref_;             // 8N
  Eigen::VectorXd input_ref_;             // 3N
  Eigen::VectorXd gradient_;              // 3N
  Eigen::VectorXd inputs_;                // 3N
  Eigen::VectorXd hessian_times_inputs_;  // 3N
  Eigen::VectorXd predicted_;             // 8N
  std::vector<Eigen::Vector3d> predicted_world_;

  MpcReferenceTrajectory reference_;
  MpcInput previous_input_;
  Eigen::Vector3d disturbance_world_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d measured_force_ = Eigen::Vector3d::Zero();
  // Attitude-loop input bias [rad of command] (offset-free against a gain error).
  Eigen::Vector2d attitude_bias_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d bias_angles_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d bias_inputs_ = Eigen::Vector2d::Zero();
  double bias_time_ = 0.0;
  bool has_bias_sample_ = false;
  double measured_force_time_ = -1e300;
  AdmittanceCoupling admittance_;
  Eigen::Vector3d admittance_mask_ = Eigen::Vector3d::Zero();
  bool has_admittance_ = false;
  // The admittance axes discretized at prediction_dt (zero-order hold of F): per axis
  // [e; e'] <- a [e; e'] + b F. Recomputed only when its parameters change.
  std::array<Eigen::Matrix2d, 3> admittance_a_{};
  std::array<Eigen::Vector2d, 3> admittance_b_{};
  std::array<bool, 3> admittance_predicts_{};
  Eigen::Matrix<double, 3, 3> admittance_model_ = Eigen::Matrix3d::Zero();  // cols M, D, K
  std::vector<Eigen::Vector3d> admittance_shift_;  // N+1 predicted reference shifts [m]
  std::vector<Eigen::Vector3d> admittance_rate_;   // N+1 predicted reference rates [m/s]
  std::vector<Eigen::Vector3d> admittance_accel_;  // N+1 predicted accelerations [m/s^2]
  void predictAdmittance();
  KnownSplit known_split_;  // the split of the last step (bumpless transfer on a change)
  Eigen::Vector3d known_accel_ = Eigen::Vector3d::Zero();
  MpcSolveInfo info_;
  int fallback_count_ = 0;
};

}  // namespace passive_force_control::mpc
