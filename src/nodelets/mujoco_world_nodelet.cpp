// MujocoWorld: the MuJoCo world (sim::MujocoWorld) as the vehicles' hardware, run over LCM by
// bridge::LockstepWorld in a world thread (lockstep by default; real-time pacing for
// interactive use). This nodelet only adds ROS: /clock, ground truth, tf, markers, diagnostics.
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <pluginlib/class_list_macros.hpp>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "passive_force_control/bridge/lockstep_world.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/nodelet_support/nodelet_support.h"
#include "passive_force_control/nodelet_support/worker_thread.h"
#include "passive_force_control/sim/world_checkpoint.h"
#include "world_launch_overrides.h"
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

}  // namespace

// The world thread (run) owns the simulation; ROS callbacks and the diagnostics timer only read
// what it publishes, under mutex_.
class MujocoWorldNodelet : public nodelet::Nodelet, public bridge::LockstepListener {
 private:
  void onInit() override {
    diagnostics_ = nodelet_support::makeDiagnostics(getNodeHandle(), getPrivateNodeHandle(),
                                                    getName(), this, &MujocoWorldNodelet::diagnose,
                                                    &mutex_, "mujoco_world", "MuJoCo world");
    std::unique_lock<std::mutex> lock(mutex_);  // the timer's task runs once core_ exists
    try {
      configure(getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL("MujocoWorld: %s; the world does not start", e.what());
      diagnostics_->refuse(e.what());
      // Nothing of a refused world stays: no LCM sockets, no scene (core_ points into both).
      core_.reset();
      server_.reset();
      world_.reset();
      fail();
      return;
    }
    truth_ = std::make_unique<WorldTruthPublisher>(getNodeHandle(), *world_, world_frame_,
                                                   config_.marker_rate);
    setInitialStateParameters(getPrivateNodeHandle(), *world_);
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
    // world_restart (docs/faults.md): where the world writes its checkpoint at the fault, and
    // (set by the driver for the reload) the checkpoint a new world continues from.
    pnh.param<std::string>("checkpoint_file", run.checkpoint_file, "");
    pnh.setParam("stopped_for_restart", false);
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
    applyWorldLaunchOverrides(pnh, &world_config);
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
    std::string restore;
    if (pnh.hasParam("restore_checkpoint") && !pnh.getParam("restore_checkpoint", restore)) {
      // Not a path: starting a fresh world instead would hide the failed restart.
      throw ParameterError(pnh.resolveName("restore_checkpoint"), "must be a file path");
    }
    if (!restore.empty()) {
      try {
        core_->restoreFrom(restore);
      } catch (const sim::CheckpointError& e) {
        // Refused, the world does not start; the reason names the key, the path, the problem.
        throw ParameterError(pnh.resolveName("restore_checkpoint"), e.what());
      }
      restored_ = true;
      NODELET_INFO("MujocoWorld: world_restart: restored %s at t = %.3f s (step %lu)",
                   restore.c_str(), world_->time(), static_cast<unsigned long>(world_->step()));
    }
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
    if (restored_) waitForRestoredSubscribers();
    const bridge::LockstepOutcome end =
        core_->run([this] { return world_thread_.running() && ros::ok(); });
    if (end.stoppedForRestart()) {
      // Not a failure: the driver unloads this nodelet and loads a restored one.
      NODELET_WARN("MujocoWorld: %s; stopped for the restart at t = %.3f s", end.reason.c_str(),
                   world_->time());
      // Who listened: the restored world waits for as many before it steps (below).
      std::vector<std::string> topics;
      std::vector<int> counts;
      for (const auto& [topic, count] : truth_->subscriberCounts()) {
        topics.push_back(topic);
        counts.push_back(count);
      }
      getPrivateNodeHandle().setParam("restart_subscriber_topics", topics);
      getPrivateNodeHandle().setParam("restart_subscriber_counts", counts);
      getPrivateNodeHandle().setParam("stopped_at_step", static_cast<int>(world_->step()));
      getPrivateNodeHandle().setParam("stopped_for_restart", true);
      diagnostics_->forceUpdate();
      return;
    }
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

  /// world_restart: the restored world steps at once (no handshake), so its new publishers
  /// (/clock, ground truth) must first be connected to the subscribers the stopped world had,
  /// or the first steps' /clock and truth would be lost. /clock is re-sent at the checkpoint's
  /// time meanwhile. Wall time only: nothing in sim time depends on it.
  void waitForRestoredSubscribers() {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::vector<std::string> topics;
    std::vector<int> counts;
    pnh.getParam("restart_subscriber_topics", topics);
    pnh.getParam("restart_subscriber_counts", counts);
    const double timeout = pnh.param("restore_connect_timeout", 10.0);
    const ros::WallTime start = ros::WallTime::now();
    std::string missing;
    while (world_thread_.running() && ros::ok()) {
      missing.clear();
      for (const auto& [topic, count] : truth_->subscriberCounts()) {
        for (std::size_t i = 0; i < topics.size() && i < counts.size(); ++i) {
          if (topics[i] == topic && count < counts[i]) {
            missing += (missing.empty() ? "" : ", ") + topic;
          }
        }
      }
      if (missing.empty() || (ros::WallTime::now() - start).toSec() > timeout) break;
      truth_->publishClock(world_->time());
      ros::WallDuration(0.05).sleep();
    }
    if (!missing.empty()) {
      NODELET_WARN("MujocoWorld: world_restart: %s not reconnected after %.1f s, stepping on",
                   missing.c_str(), timeout);
    } else {
      NODELET_INFO("MujocoWorld: world_restart: subscribers back after %.2f s wall",
                   (ros::WallTime::now() - start).toSec());
    }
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

  void onWaitingForRestart(const std::vector<std::string>& missing, uint64_t step) override {
    std::string names;
    for (const std::string& n : missing) names += (names.empty() ? "" : ", ") + n;
    NODELET_INFO_THROTTLE(5.0, "MujocoWorld: stack_restart: waiting for %s to answer step %lu",
                          names.c_str(), static_cast<unsigned long>(step));
  }

  void onRestarted(const std::vector<std::string>& vehicles, double wall_seconds) override {
    std::string names;
    for (const std::string& n : vehicles) names += (names.empty() ? "" : ", ") + n;
    NODELET_INFO("MujocoWorld: stack_restart: %s answered at t = %.2f s after %.2f s, running",
                 names.c_str(), world_->time(), wall_seconds);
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
    } else if (s.stopped && s.outcome.stoppedForRestart()) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, s.outcome.reason);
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
    stat.add("world_restarts", s.world_restarts);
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
      const bridge::LinkFaultCounters& f = s.link_faults[i];
      stat.add(p + "states_withheld", f.states_withheld);
      stat.add(p + "commands_lost", f.commands_lost);
      stat.add(p + "commands_delayed", f.commands_delayed);
      stat.add(p + "restarts", f.restarts);
      stat.add(p + "restart_wait_s", f.restart_wait_s);
    }
  }

  void fail() {
    if (config_.shutdown_on_failure) {
      ros::requestShutdown();
    }
  }

  WorldNodeletConfig config_;
  bool restored_ = false;  // world_restart: continues a checkpoint (run: wait for subscribers)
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
