// MujocoWorld: the MuJoCo world (sim::MujocoWorld) as the vehicles' hardware, run over LCM by
// bridge::LockstepWorld in a world thread (lockstep by default; real-time pacing for
// interactive use). This nodelet only adds ROS: /clock, ground truth, tf, markers, diagnostics.
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <pluginlib/class_list_macros.hpp>

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "passive_force_control/bridge/lockstep_world.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/nodelet_support/nodelet_support.h"
#include "passive_force_control/nodelet_support/worker_thread.h"
#include "world_truth_publisher.h"

namespace passive_force_control {

namespace {

constexpr double kThrottle = 2.0;  // s between repeats of one kind of log line

/// Parameters of the nodelet (config/world.yaml, `world_nodelet:`); ROS params override.
struct WorldNodeletConfig {
  bridge::LockstepConfig run;
  int ground_truth_decimation = 1;  // publish ground truth and tf every n-th control step
  double marker_rate = 20.0;        // Hz wall
  double rtf_report_period = 10.0;  // s wall between real-time-factor log lines
  bool shutdown_on_failure = true;  // a stopped world ends the process (roslaunch required=)

  static WorldNodeletConfig fromYaml(const ParameterReader& root) {
    const ParameterReader r = root.has("world_nodelet") ? root.child("world_nodelet") : root;
    WorldNodeletConfig c;
    c.run = bridge::LockstepConfig::fromYaml(r);
    c.ground_truth_decimation = r.integer("ground_truth_decimation", c.ground_truth_decimation);
    c.marker_rate = r.inRange("marker_rate", 0.0, 1000.0, c.marker_rate);
    c.rtf_report_period = r.positive("rtf_report_period", c.rtf_report_period);
    c.shutdown_on_failure = r.boolean("shutdown_on_failure", c.shutdown_on_failure);
    if (c.ground_truth_decimation < 1) {
      throw ParameterError(r.fullKey("ground_truth_decimation"), "must be >= 1");
    }
    return c;
  }
};

/// An optional double ROS parameter (a launch argument): false when unset, a ParameterError
/// naming the key when it is not a finite number.
bool optionalNumber(const ros::NodeHandle& pnh, const std::string& key, double* value) {
  if (!pnh.hasParam(key)) {
    return false;
  }
  if (!pnh.getParam(key, *value) || !std::isfinite(*value)) {
    throw ParameterError(pnh.resolveName(key), "must be a finite number");
  }
  return true;
}

/// A mismatch fraction from a launch argument: truth = nominal * (1 + f), f in (-0.5, 0.5).
bool optionalFraction(const ros::NodeHandle& pnh, const std::string& key, double* fraction) {
  double f = 0.0;
  if (!optionalNumber(pnh, key, &f)) {
    return false;
  }
  if (!(f > -0.5 && f < 0.5)) {
    throw ParameterError(pnh.resolveName(key),
                         "must be a fraction in (-0.5, 0.5), got " + std::to_string(f));
  }
  *fraction = f;
  return true;
}

/// `~fault` (a fault name) with `~fault_start`, `~fault_duration`, `~fault_magnitude`,
/// `~fault_target`: one more entry of the scene's `faults:` list (docs/faults.md). The other
/// keys without `~fault` are refused (a typo would otherwise inject nothing silently).
void applyFaultOverride(const ros::NodeHandle& pnh, sim::WorldConfig* config) {
  std::string name;
  if (!pnh.getParam("fault", name) || name.empty()) {
    for (const char* key : {"fault_start", "fault_duration", "fault_magnitude", "fault_target"}) {
      if (pnh.hasParam(key)) {
        throw ParameterError(pnh.resolveName(key), "is set but ~fault names no fault");
      }
    }
    return;
  }
  sim::FaultConfig f;
  if (!sim::faultKindFromString(name, &f.kind)) {
    throw ParameterError(pnh.resolveName("fault"),
                         "unknown fault '" + name + "' (known: " + sim::faultKindNames() + ")");
  }
  if (f.kind == sim::FaultKind::kRotorEfficiency) {
    f.magnitude = 1.0;
  }
  optionalNumber(pnh, "fault_start", &f.start);
  optionalNumber(pnh, "fault_duration", &f.duration);
  optionalNumber(pnh, "fault_magnitude", &f.magnitude);
  pnh.getParam("fault_target", f.target);
  try {
    f.validate();
  } catch (const ParameterError& e) {
    throw ParameterError(pnh.resolveName("fault_" + e.key()), e.reason());
  }
  config->faults.push_back(f);
}

/// bridge::LockstepWorld sends every step's estimate (a lockstep vehicle answers each one), so
/// a dropout would silently do nothing here: refused until the link can withhold a state.
void refuseUnsupportedFaults(const sim::WorldConfig& config) {
  for (std::size_t i = 0; i < config.faults.size(); ++i) {
    if (config.faults[i].kind == sim::FaultKind::kOdometryDropout) {
      throw ParameterError(
          "faults[" + std::to_string(i) + "].name",
          "odometry_dropout is not supported by the world nodelet yet (the lockstep link sends "
          "every state; docs/faults.md)");
    }
  }
}

/// Launch-time overrides of the scene (world.launch args, for sweeps): `~mismatch` (one
/// fraction f: mass and inertia +f, thrust constant -f, the pessimistic signs: heavier and
/// weaker than the flight code believes), then `~mismatch_mass`, `~mismatch_inertia`,
/// `~mismatch_thrust_constant` (each truth = nominal * (1 + f)), `~payload_mass` (kg, the
/// scene's payload body) and `~wire_length` (m, every wire the scene lists).
void applyLaunchOverrides(const ros::NodeHandle& pnh, sim::WorldConfig* config) {
  double f = 0.0;
  if (optionalFraction(pnh, "mismatch", &f)) {
    config->mismatch.mass = f;
    config->mismatch.inertia = f;
    config->mismatch.thrust_constant = -f;
  }
  optionalFraction(pnh, "mismatch_mass", &config->mismatch.mass);
  optionalFraction(pnh, "mismatch_inertia", &config->mismatch.inertia);
  optionalFraction(pnh, "mismatch_thrust_constant", &config->mismatch.thrust_constant);
  double payload_mass = 0.0;
  if (optionalNumber(pnh, "payload_mass", &payload_mass)) {
    if (config->payload_body.empty()) {
      throw ParameterError(pnh.resolveName("payload_mass"), "the scene has no payload");
    }
    if (!(payload_mass > 0.0)) {
      throw ParameterError(pnh.resolveName("payload_mass"), "must be > 0 kg");
    }
    bool found = false;
    for (sim::BodyMassOverride& o : config->mass_overrides) {
      if (o.name == config->payload_body) {
        o.mass = payload_mass;
        found = true;
      }
    }
    if (!found) {
      config->mass_overrides.push_back({config->payload_body, payload_mass});
    }
  }
  double wire_length = 0.0;
  if (optionalNumber(pnh, "wire_length", &wire_length)) {
    if (config->wire_overrides.empty()) {
      throw ParameterError(pnh.resolveName("wire_length"), "the scene lists no wires");
    }
    if (!(wire_length > 0.0)) {
      throw ParameterError(pnh.resolveName("wire_length"), "must be > 0 m");
    }
    for (sim::WireOverride& w : config->wire_overrides) {
      w.length = wire_length;
    }
  }
  applyFaultOverride(pnh, config);
  refuseUnsupportedFaults(*config);
  config->validate();
}

}  // namespace

class MujocoWorldNodelet : public nodelet::Nodelet, public bridge::LockstepListener {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    diagnostics_ = std::make_unique<nodelet_support::ComponentDiagnostics>(
        nh, pnh, getName(), "mujoco_world", "MuJoCo world",
        [this](diagnostic_updater::DiagnosticStatusWrapper& s) { diagnose(s); }, &mutex_);
    std::unique_lock<std::mutex> lock(mutex_);  // the timer's task runs once core_ exists
    try {
      configure(pnh);
    } catch (const std::exception& e) {
      NODELET_FATAL("MujocoWorld: %s; the world does not start", e.what());
      diagnostics_->refuse(e.what());
      fail();
      return;
    }
    truth_ = std::make_unique<WorldTruthPublisher>(nh, *world_, world_frame_, config_.marker_rate);
    setInitialStateParameters(pnh, *world_);
    lock.unlock();
    world_thread_.start([this] { run(); });
  }

  void configure(ros::NodeHandle& pnh) {
    if (pnh.hasParam("config_files") || pnh.hasParam("config_file")) {
      config_ = WorldNodeletConfig::fromYaml(nodelet_support::loadComponentConfig(pnh).reader());
    }
    // Individual ROS params override the YAML.
    bridge::LockstepConfig& run = config_.run;
    pnh.param("lockstep", run.lockstep, run.lockstep);
    pnh.param("lockstep_timeout", run.lockstep_timeout, run.lockstep_timeout);
    pnh.param("real_time_factor", run.real_time_factor, run.real_time_factor);
    pnh.param("end_time", run.end_time, run.end_time);
    pnh.param("shutdown_on_failure", config_.shutdown_on_failure, config_.shutdown_on_failure);
    run.validate();
    world_frame_ = nodelet_support::resolveWorldFrame(pnh);

    std::string world_config_file;
    if (!pnh.getParam("world_config", world_config_file) || world_config_file.empty()) {
      throw ParameterError(pnh.resolveName("world_config"), "must name the world's YAML file");
    }
    sim::WorldConfig world_config = sim::WorldConfig::fromYamlFile(world_config_file);
    int seed = -1;
    if (pnh.getParam("seed", seed) && seed >= 0) {
      world_config.seed = static_cast<std::uint64_t>(seed);
    }
    std::string estimator;
    if (pnh.getParam("estimator", estimator) && !estimator.empty()) {
      if (estimator != "vi" && estimator != "mocap") {
        throw ParameterError(pnh.resolveName("estimator"),
                             "must be 'mocap' or 'vi', got '" + estimator + "'");
      }
      const sim::EstimatorType type =
          estimator == "vi" ? sim::EstimatorType::kVi : sim::EstimatorType::kMocap;
      // Keep the YAML's tuning of the same stand-in; another type starts from the scene's
      // preset (ideal or realistic), so a switch keeps an imperfect scene imperfect.
      if (world_config.estimator.type != type) {
        world_config.estimator =
            sim::EstimatorConfig::fromPreset(type, world_config.estimator.preset);
      }
    }
    applyLaunchOverrides(pnh, &world_config);
    sim::installMujocoHandlers();
    world_ = std::make_unique<sim::MujocoWorld>(world_config);

    bridge::WorldServerConfig server_config;
    server_config.url = pnh.param<std::string>("lcm_url", bridge::kDefaultLcmUrl);
    server_config.allow_network = pnh.param("allow_network", false);
    server_config.vehicles = world_->vehicleNames();
    server_config.lockstep = run.lockstep;
    server_config.limits = bridge::CommandLimits::forVehicle(world_->nominalParameters(),
                                                             world_config.autopilot.max_tilt,
                                                             world_config.autopilot.max_yaw_rate);
    server_ = std::make_unique<bridge::LcmWorldServer>(server_config);
    core_ = std::make_unique<bridge::LockstepWorld>(world_.get(), server_.get(), run, this);
    NODELET_INFO(
        "MujocoWorld: scene %s, %d vehicle(s), seed %lu, estimator %s (%s), mismatch mass %+.3f "
        "inertia %+.3f thrust_constant %+.3f, %s, LCM %s",
        world_config.scene_file.c_str(), world_->vehicleCount(),
        static_cast<unsigned long>(world_config.seed),
        world_config.estimator.type == sim::EstimatorType::kVi ? "vi" : "mocap",
        world_config.estimator.preset == sim::EstimatorPreset::kRealistic ? "realistic" : "ideal",
        world_config.mismatch.mass, world_config.mismatch.inertia,
        world_config.mismatch.thrust_constant, run.lockstep ? "lockstep" : "real-time pacing",
        server_config.url.c_str());
  }

  // --- world thread ----------------------------------------------------------------------------
  void run() {
    const bridge::LockstepOutcome end =
        core_->run([this] { return world_thread_.running() && ros::ok(); });
    if (!end.failed()) {
      NODELET_INFO("MujocoWorld: %s; %.2f s simulated, overall real_time_factor %.1f",
                   end.reason.c_str(), world_->time(), end.overall_real_time_factor);
      return;
    }
    NODELET_FATAL("MujocoWorld STOPPED at t = %.3f s (step %lu): %s", world_->time(),
                  static_cast<unsigned long>(world_->step()), end.reason.c_str());
    diagnostics_->forceUpdate();
    fail();
  }

  void onTime(const sim::MujocoWorld& world) override { truth_->publishClock(world.time()); }

  void onStarted(double wall_seconds) override {
    NODELET_INFO("MujocoWorld: every vehicle answered step 0 after %.2f s, running", wall_seconds);
  }

  void onWaitingForStart(const std::vector<std::string>& missing) override {
    std::string names;
    for (const std::string& n : missing) names += (names.empty() ? "" : ", ") + n;
    NODELET_INFO_THROTTLE(5.0, "MujocoWorld: waiting for %s to answer step 0", names.c_str());
  }

  void onCommandRejected(int vehicle, const bridge::ReceivedCommand& cmd) override {
    NODELET_WARN_THROTTLE(kThrottle,
                          "MujocoWorld: the autopilot of %s rejected the command of step %ld "
                          "(stamp %.4f)",
                          server_->vehicleName(vehicle).c_str(), static_cast<long>(cmd.step),
                          cmd.stamp);
  }

  /// The autopilot's failsafe is a vehicle behaviour the user must hear about.
  void onAutopilotMode(int vehicle, sim::AutopilotMode mode) override {
    const std::string& name = world_->vehicleNames()[vehicle];
    if (mode == sim::AutopilotMode::kNormal) {
      NODELET_INFO("MujocoWorld: %s autopilot back to normal at t = %.2f s", name.c_str(),
                   world_->time());
    } else {
      NODELET_WARN("MujocoWorld: %s autopilot in %s at t = %.2f s (no usable command)",
                   name.c_str(), sim::toString(mode), world_->time());
    }
  }

  void onRealTimeFactor(double real_time_factor) override {
    NODELET_INFO_THROTTLE(config_.rtf_report_period,
                          "MujocoWorld: t = %.2f s, real_time_factor %.1f (%s)", world_->time(),
                          real_time_factor, config_.run.lockstep ? "lockstep" : "paced");
  }

  void onLinkProblem(const std::string& what, uint64_t count) override {
    NODELET_WARN_THROTTLE(kThrottle, "MujocoWorld: LCM link: %s (%lu so far)", what.c_str(),
                          static_cast<unsigned long>(count));
  }

  void onStepped(const sim::MujocoWorld& world) override {
    if (world.step() % config_.ground_truth_decimation == 0) {
      truth_->publish(world);
    }
  }

  // --- diagnostics (timer thread; the core's status is a thread-safe copy) ---------------------
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const bridge::LockstepStatus s = core_->status();
    if (s.stopped && s.outcome.failed()) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, s.outcome.reason);
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK,
                   s.stopped ? s.outcome.reason : std::string("running"));
    }
    stat.add("time", s.time);
    stat.add("step", s.step);
    stat.add("real_time_factor", s.real_time_factor);
    stat.add("accepted_commands", s.world.accepted_commands);
    stat.add("clamped_commands", s.world.clamped_commands);
    stat.add("rejected_commands", s.world.rejected_commands);
    stat.add("failsafe_activations", s.world.failsafe_activations);
    stat.add("mujoco_warnings", s.world.mujoco_warnings);
    stat.add("unknown_vehicle_commands", s.unknown_vehicle_commands);
    for (std::size_t i = 0; i < s.link.size(); ++i) {
      const bridge::WorldVehicleCounters& v = s.link[i];
      const std::string p = world_->vehicleNames()[i] + "/";
      stat.add(p + "autopilot_mode", sim::toString(s.autopilot_modes[i]));
      stat.add(p + "commands", v.commands);
      stat.add(p + "malformed", v.malformed);
      stat.add(p + "rejected", v.rejected);
      stat.add(p + "clamped", v.clamped);
      stat.add(p + "late", v.late);
      stat.add(p + "future", v.future);
      stat.add(p + "duplicate", v.duplicate);
      stat.add(p + "sequence_gaps", v.sequence_gaps);
      stat.add(p + "out_of_order", v.out_of_order);
      stat.add(p + "lockstep_timeouts", v.lockstep_timeouts);
    }
  }

  void fail() {
    if (config_.shutdown_on_failure) {
      ros::requestShutdown();
    }
  }

  WorldNodeletConfig config_;
  std::string world_frame_ = "world";
  std::unique_ptr<sim::MujocoWorld> world_;
  std::unique_ptr<bridge::LcmWorldServer> server_;
  std::unique_ptr<bridge::LockstepWorld> core_;
  std::unique_ptr<WorldTruthPublisher> truth_;
  std::mutex mutex_;  // held by the diagnostics timer (the core's status has its own lock)
  std::unique_ptr<nodelet_support::ComponentDiagnostics> diagnostics_;
  nodelet_support::WorkerThread world_thread_;  // last: joined before the rest goes
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::MujocoWorldNodelet, nodelet::Nodelet)
