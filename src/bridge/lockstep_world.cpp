#include "passive_force_control/bridge/lockstep_world.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>

#include "passive_force_control/bridge/world_lcm_messages.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/sim/world_checkpoint.h"

namespace passive_force_control::bridge {

namespace {

using Clock = Pacer::Clock;

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) {
    s += (s.empty() ? "" : ", ") + n;
  }
  return s;
}

}  // namespace

LockstepConfig LockstepConfig::fromYaml(const ParameterReader& r) {
  LockstepConfig c;
  c.lockstep = r.boolean("lockstep", c.lockstep);
  c.lockstep_timeout = r.inRange("lockstep_timeout", 0.01, 600.0, c.lockstep_timeout);
  c.startup_timeout = r.inRange("startup_timeout", 0.1, 3600.0, c.startup_timeout);
  c.startup_resend = r.inRange("startup_resend", 0.01, 10.0, c.startup_resend);
  c.real_time_factor = r.inRange("real_time_factor", 0.0, 1000.0, c.real_time_factor);
  c.end_time = r.nonNegative("end_time", c.end_time);
  return c;
}

void LockstepConfig::validate() const {
  const auto finite_in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  if (!finite_in(lockstep_timeout, 0.01, 600.0)) {
    throw ParameterError("lockstep_timeout", "must be in [0.01, 600] s");
  }
  if (!finite_in(startup_timeout, 0.1, 3600.0)) {
    throw ParameterError("startup_timeout", "must be in [0.1, 3600] s");
  }
  if (!finite_in(startup_resend, 0.01, 10.0)) {
    throw ParameterError("startup_resend", "must be in [0.01, 10] s");
  }
  if (!finite_in(real_time_factor, 0.0, 1000.0)) {
    throw ParameterError("real_time_factor", "must be in [0, 1000]");
  }
  if (!(end_time >= 0.0) || !std::isfinite(end_time)) {
    throw ParameterError("end_time", "must be a finite time >= 0 s");
  }
  if (!lockstep && real_time_factor <= 0.0) {
    throw ParameterError("real_time_factor",
                         "must be > 0 without lockstep (the vehicles need time to answer)");
  }
}

StepWait stepWait(const LockstepConfig& config) {
  if (!config.lockstep) {
    return StepWait::kRealTimePacing;
  }
  return config.real_time_factor > 0.0 ? StepWait::kLockstepPaced : StepWait::kLockstep;
}

Pacer::Pacer(double control_period, double real_time_factor) {
  if (real_time_factor > 0.0) {
    period_ = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(control_period / real_time_factor));
  }
}

void Pacer::advance() {
  next_tick_ += period_;
}

bool Pacer::resyncIfBehind(Clock::time_point now) {
  if (!paced() || now - next_tick_ <= std::chrono::seconds(1)) {
    return false;
  }
  next_tick_ = now;
  return true;
}

void fillGroundTruthMessage(const sim::GroundTruth& truth, pfc_lcm::ground_truth_t* msg) {
  msg->step = static_cast<int64_t>(truth.step);
  msg->stamp = truth.time;
  msg->vehicles.resize(truth.vehicles.size());
  for (std::size_t i = 0; i < truth.vehicles.size(); ++i) {
    const sim::VehicleTruth& v = truth.vehicles[i];
    const model::RigidBodyState& x = v.state;
    pfc_lcm::vehicle_truth_t& lv = msg->vehicles[i];
    lv.name = v.name;
    for (int a = 0; a < 3; ++a) {
      lv.position[a] = x.position[a];
      lv.velocity[a] = x.velocity[a];
      lv.angular_velocity[a] = x.angular_velocity[a];
      lv.external_force[a] = v.external_wrench.force[a];
      lv.external_torque[a] = v.external_torque_body[a];
    }
    lv.orientation[0] = x.orientation.w();
    lv.orientation[1] = x.orientation.x();
    lv.orientation[2] = x.orientation.y();
    lv.orientation[3] = x.orientation.z();
    for (int r = 0; r < model::kRotorCount; ++r) {
      lv.rotor_speeds[r] = v.rotor_speeds[r];
    }
  }
  msg->has_payload = truth.payload.present;
  // Without a payload: zero position, identity orientation.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  if (truth.payload.present) {
    position = truth.payload.position;
    orientation = truth.payload.orientation;
  }
  for (int a = 0; a < 3; ++a) {
    msg->payload_position[a] = position[a];
  }
  msg->payload_orientation[0] = orientation.w();
  msg->payload_orientation[1] = orientation.x();
  msg->payload_orientation[2] = orientation.y();
  msg->payload_orientation[3] = orientation.z();
  msg->wire_tensions.resize(truth.wires.size());
  for (std::size_t w = 0; w < truth.wires.size(); ++w) {
    msg->wire_tensions[w] = truth.wires[w].tension;
  }
}

LockstepWorld::LockstepWorld(sim::MujocoWorld* world, LcmWorldServer* server,
                             const LockstepConfig& config, LockstepListener* listener)
    : world_(world),
      server_(server),
      config_(config),
      listener_(listener != nullptr ? listener : &no_listener_) {
  config_.validate();
  if (world_ == nullptr || server_ == nullptr) {
    throw ParameterError("LockstepWorld", "needs a world and a server");
  }
  if (server_->vehicleCount() != world_->vehicleCount()) {
    throw ParameterError("vehicles", "the LCM server and the world have different vehicles");
  }
  for (int i = 0; i < world_->vehicleCount(); ++i) {
    if (server_->vehicleName(i) != world_->vehicleNames()[i]) {
      throw ParameterError("vehicles", "the LCM server's vehicle " + std::to_string(i) + " is '" +
                                           server_->vehicleName(i) + "', the world's '" +
                                           world_->vehicleNames()[i] + "'");
    }
  }
  for (const sim::FaultConfig& f : world_->config().faults) {
    if (f.kind != sim::FaultKind::kWorldRestart) continue;
    if (!config_.lockstep) {
      throw ParameterError("lockstep",
                           "world_restart needs lockstep (the restored world must "
                           "continue where every vehicle answered)");
    }
    if (config_.checkpoint_file.empty()) {
      throw ParameterError("checkpoint_file", "world_restart needs a file for the checkpoint");
    }
  }
  autopilot_modes_.assign(world_->vehicleCount(), sim::AutopilotMode::kNormal);
  delayed_.resize(world_->vehicleCount());
  link_faults_.resize(world_->vehicleCount());
  status_.autopilot_modes = autopilot_modes_;
  status_.link_faults = link_faults_;
  status_.link.resize(world_->vehicleCount());
  snapshot();
}

LockstepOutcome LockstepWorld::run(const std::function<bool()>& keep_running) {
  LockstepOutcome outcome;
  bool stopped = false;
  try {
    // A restored world continues a run whose vehicles answered long ago: no handshake.
    stopped = config_.lockstep && !restored_ ? !start(keep_running, &outcome) : false;
    if (!stopped) {
      stopped = !loop(keep_running, &outcome);
    }
  } catch (const std::exception& e) {
    return stop(pfc_lcm::world_status_t::STOPPED_ERROR, std::string("world error: ") + e.what());
  }
  if (stopped) {
    return outcome;
  }
  return stop(pfc_lcm::world_status_t::STOPPED_SHUTDOWN,
              endTimeReached() ? "end_time reached" : "shut down");
}

/// Step 0 is re-sent until every vehicle answered it: vehicle stacks come up in their own time.
/// Returns false if the run must end (timeout: `outcome` set; shut down: not set).
bool LockstepWorld::start(const std::function<bool()>& keep_running, LockstepOutcome* outcome) {
  const auto start = Clock::now();
  server_->openStep(0);
  listener_->onTime(*world_);
  publishVehicles();
  while (keep_running()) {
    const LockstepResult r = server_->waitForAllCommands(config_.startup_resend);
    if (r.complete) {
      listener_->onStarted(seconds(Clock::now() - start));
      return true;
    }
    if (seconds(Clock::now() - start) > config_.startup_timeout) {
      *outcome = stop(pfc_lcm::world_status_t::STOPPED_LOCKSTEP_TIMEOUT,
                      "no answer to step 0 from " + join(r.missing) + " within startup_timeout " +
                          std::to_string(config_.startup_timeout) + " s");
      return false;
    }
    listener_->onWaitingForStart(r.missing);
    listener_->onTime(*world_);
    publishVehicles();  // same step, same data: a re-send
  }
  *outcome = stop(pfc_lcm::world_status_t::STOPPED_SHUTDOWN, "shut down");
  return false;
}

/// Returns false if the run stopped (`outcome` set), true at end_time or shutdown.
bool LockstepWorld::loop(const std::function<bool()>& keep_running, LockstepOutcome* outcome) {
  const StepWait wait = stepWait(config_);
  Pacer pacer(world_->controlPeriod(), config_.real_time_factor);
  pacer.start(Clock::now());
  rtf_window_start_wall_ = Clock::now();
  rtf_window_start_sim_ = world_->time();
  run_start_wall_ = rtf_window_start_wall_;
  run_start_sim_ = rtf_window_start_sim_;
  running_ = true;
  bool restart_due = false;
  bool answers_applied = restored_;  // the stopped world applied them before its checkpoint
  while (keep_running()) {
    if (!answers_applied) applyCommands();
    answers_applied = false;
    if (restart_due) {
      // world_restart: every answer to step k is in and applied; the file holds all of it.
      sim::writeCheckpointFile(config_.checkpoint_file, linkCheckpoint());
      *outcome = stop(pfc_lcm::world_status_t::STOPPED_FOR_RESTART,
                      "world_restart at step " + std::to_string(world_->step()) +
                          ": checkpoint written to " + config_.checkpoint_file);
      return false;
    }
    const double before = world_->time();
    world_->stepControlPeriod();
    restart_due = worldRestartBetween(before, world_->time());
    listener_->onTime(*world_);
    listener_->onStepped(*world_);
    publishGroundTruth();
    server_->openStep(static_cast<int64_t>(world_->step()));
    publishVehicles();
    measureRealTimeFactor();
    reportAutopilotModes();
    snapshot();
    if (endTimeReached()) {
      return true;
    }
    pacer.advance();
    if (wait != StepWait::kRealTimePacing) {
      paceRestartWindow();
      if (!restartHandshake(keep_running, outcome)) {
        return false;
      }
      if (!keep_running()) {
        return true;  // shut down while waiting for a restarted stack
      }
    }
    if (wait == StepWait::kRealTimePacing) {
      // Take commands until the tick; a late vehicle's autopilot fails safe.
      while (Clock::now() < pacer.deadline()) {
        server_->pollCommands(seconds(pacer.deadline() - Clock::now()));
      }
    } else {
      const LockstepResult r = server_->waitForAllCommands(config_.lockstep_timeout);
      if (!r.complete) {
        *outcome = stop(pfc_lcm::world_status_t::STOPPED_LOCKSTEP_TIMEOUT,
                        "lockstep timeout: no command for step " + std::to_string(world_->step()) +
                            " from " + join(r.missing) + " within " +
                            std::to_string(config_.lockstep_timeout) + " s");
        return false;
      }
      if (wait == StepWait::kLockstepPaced) {
        std::this_thread::sleep_until(pacer.deadline());
      }
    }
    pacer.resyncIfBehind(Clock::now());
    reportLinkProblems();
    listener_->onIteration();
  }
  return true;
}

/// After a stack_restart window (lockstep only): the open step's state is re-sent to each
/// restarting vehicle until it answers, at most startup_timeout, as step 0 is at start-up.
/// The step is fixed by the schedule, so when the new stack came up changes nothing but the
/// wall time. The other vehicles' answers to the step are taken meanwhile (they answered it
/// once; the bridge passes no re-send on). Returns false if the run must end (`outcome` set).
bool LockstepWorld::restartHandshake(const std::function<bool()>& keep_running,
                                     LockstepOutcome* outcome) {
  std::vector<int> restarting;
  for (int i = 0; i < world_->vehicleCount(); ++i) {
    if (world_->linkFaults(i).restart_handshake) restarting.push_back(i);
  }
  if (restarting.empty()) {
    return true;
  }
  for (const int i : restarting) server_->expectNewSender(i);
  const auto start = Clock::now();
  std::vector<std::string> missing;
  const auto missingNow = [&] {
    missing.clear();
    for (const int i : restarting) {
      if (!server_->answered(i)) missing.push_back(server_->vehicleName(i));
    }
    return !missing.empty();
  };
  while (keep_running()) {
    // Not waitForAllCommands: a re-send is no lockstep timeout.
    const Clock::time_point resend_at =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(config_.startup_resend));
    while (missingNow() && Clock::now() < resend_at) {
      server_->pollCommands(seconds(resend_at - Clock::now()));
    }
    if (missing.empty()) {
      std::vector<std::string> names;
      for (const int i : restarting) {
        names.push_back(server_->vehicleName(i));
        ++link_faults_[i].restarts;
        link_faults_[i].restart_wait_s += seconds(Clock::now() - start);
      }
      listener_->onRestarted(names, seconds(Clock::now() - start));
      snapshot();
      return true;
    }
    if (seconds(Clock::now() - start) > config_.startup_timeout) {
      *outcome = stop(pfc_lcm::world_status_t::STOPPED_LOCKSTEP_TIMEOUT,
                      "stack_restart: no answer to step " + std::to_string(world_->step()) +
                          " from the restarted " + join(missing) + " within startup_timeout " +
                          std::to_string(config_.startup_timeout) + " s");
      return false;
    }
    listener_->onWaitingForRestart(missing, world_->step());
    listener_->onTime(*world_);  // a new stack's nodes need the time before they answer
    const int64_t k = static_cast<int64_t>(world_->step());
    for (const int i : restarting) {
      if (server_->answered(i)) continue;
      server_->publishState(i, vehicleStateMessage(k, world_->time(), world_->stateEstimate(i)));
      fillRotorSpeedsMessage(k, world_->measuredRotorSpeeds(i), &rotor_msg_);
      server_->publishRotorSpeeds(i, rotor_msg_);
    }
  }
  // Shut down while waiting: the caller's loop ends.
  return true;
}

/// Inside a stack_restart window the world waits for nobody (the hover's only vehicle is
/// down) and would step through it in a fraction of a second: it is held to real time
/// instead, so that a harness that kills the stack when /clock reaches the window's start
/// (and roslaunch's respawn) act within the window. Wall time only: the steps are the same.
void LockstepWorld::paceRestartWindow() {
  bool down = false;
  for (int i = 0; i < world_->vehicleCount(); ++i) {
    down = down || world_->linkFaults(i).stack_down;
  }
  if (!down) {
    restart_pacing_ = false;
    return;
  }
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(world_->controlPeriod()));
  restart_tick_ = restart_pacing_ ? restart_tick_ + period : Clock::now() + period;
  restart_pacing_ = true;
  std::this_thread::sleep_until(restart_tick_);
}

/// The step that reaches a world_restart's start stops the world (decided on the step grid).
/// A restored world starts at that step without stepping into it, so it does not stop again.
bool LockstepWorld::worldRestartBetween(double before, double after) const {
  for (const sim::FaultConfig& f : world_->config().faults) {
    if (f.kind == sim::FaultKind::kWorldRestart && before < f.start - 1e-9 &&
        after >= f.start - 1e-9) {
      return true;
    }
  }
  return false;
}

namespace {

void writeCounters(sim::CheckpointWriter& w, const WorldVehicleCounters& c) {
  for (const uint64_t v :
       {c.commands, c.malformed, c.rejected, c.clamped, c.late, c.future, c.duplicate,
        c.sequence_gaps, c.sequence_missed, c.out_of_order, c.lockstep_timeouts}) {
    w.pod(v);
  }
}

void readCounters(sim::CheckpointReader& r, WorldVehicleCounters& c) {
  for (uint64_t* v :
       {&c.commands, &c.malformed, &c.rejected, &c.clamped, &c.late, &c.future, &c.duplicate,
        &c.sequence_gaps, &c.sequence_missed, &c.out_of_order, &c.lockstep_timeouts}) {
    r.pod(*v);
  }
}

}  // namespace

std::vector<std::uint8_t> LockstepWorld::linkCheckpoint() const {
  sim::CheckpointWriter w;
  w.section("lockstep");
  const std::vector<std::uint8_t> world = world_->checkpoint();
  w.string(std::string(world.begin(), world.end()));
  w.section("server");
  const WorldLinkState link = server_->linkState();
  w.pod(link.open_step);
  w.pod(link.truth_seq);
  w.pod(link.status_seq);
  w.pod(link.unknown_vehicle);
  w.pod(link.problem_count);
  w.pod<uint64_t>(link.vehicles.size());
  for (const WorldLinkState::Vehicle& v : link.vehicles) {
    w.pod(v.state_seq);
    w.pod(v.rotor_seq);
    w.pod(v.last_accepted_step);
    w.boolean(v.command_seq_started);
    w.pod(v.command_seq_last);
    w.pod(v.command_seq_gaps);
    w.pod(v.command_seq_missed);
    w.pod(v.command_seq_repeated);
    w.pod(v.command_seq_restarts);
    writeCounters(w, v.counters);
  }
  w.section("runner");
  w.pod(problems_reported_);
  w.pod(world_restarts_);
  for (std::size_t i = 0; i < link_faults_.size(); ++i) {
    const LinkFaultCounters& f = link_faults_[i];
    w.pod(f.states_withheld);
    w.pod(f.commands_lost);
    w.pod(f.commands_delayed);
    w.pod(f.restarts);
    w.pod(f.restart_wait_s);
    w.pod<uint64_t>(delayed_[i].size());
    for (const DelayedCommand& d : delayed_[i]) {
      w.pod(d.apply_step);
      w.pod(d.command.step);
      w.pod(d.command.stamp);
      w.pod(d.command.values.roll);
      w.pod(d.command.values.pitch);
      w.pod(d.command.values.yaw_rate);
      w.pod(d.command.values.thrust);
    }
  }
  return sim::frameCheckpoint(w.data());
}

void LockstepWorld::restoreLinkCheckpoint(const std::uint8_t* data, std::size_t size) {
  sim::CheckpointReader r = sim::openCheckpoint(data, size);
  r.section("lockstep");
  const std::string world = r.string(sim::kMaxCheckpointSize);
  r.section("server");
  WorldLinkState link;
  r.pod(link.open_step);
  r.pod(link.truth_seq);
  r.pod(link.status_seq);
  r.pod(link.unknown_vehicle);
  r.pod(link.problem_count);
  const auto count = r.pod<uint64_t>();
  if (count != static_cast<uint64_t>(world_->vehicleCount())) {
    r.fail("the checkpoint's link has " + std::to_string(count) + " vehicle(s), this world " +
           std::to_string(world_->vehicleCount()));
  }
  link.vehicles.resize(count);
  for (WorldLinkState::Vehicle& v : link.vehicles) {
    r.pod(v.state_seq);
    r.pod(v.rotor_seq);
    r.pod(v.last_accepted_step);
    v.command_seq_started = r.boolean();
    r.pod(v.command_seq_last);
    r.pod(v.command_seq_gaps);
    r.pod(v.command_seq_missed);
    r.pod(v.command_seq_repeated);
    r.pod(v.command_seq_restarts);
    readCounters(r, v.counters);
  }
  r.section("runner");
  const auto problems = r.pod<uint64_t>();
  const auto restarts = r.pod<uint64_t>();
  std::vector<LinkFaultCounters> faults(count);
  std::vector<std::deque<DelayedCommand>> delayed(count);
  for (std::size_t i = 0; i < count; ++i) {
    LinkFaultCounters& f = faults[i];
    r.pod(f.states_withheld);
    r.pod(f.commands_lost);
    r.pod(f.commands_delayed);
    r.pod(f.restarts);
    f.restart_wait_s = r.finite();
    const auto queued = r.pod<uint64_t>();
    if (queued > 100000) r.fail("a delay queue of " + std::to_string(queued) + " commands");
    for (uint64_t q = 0; q < queued; ++q) {
      DelayedCommand d;
      r.pod(d.apply_step);
      r.pod(d.command.step);
      d.command.stamp = r.finite();
      d.command.values.roll = r.finite();
      d.command.values.pitch = r.finite();
      d.command.values.yaw_rate = r.finite();
      d.command.values.thrust = r.finite();
      delayed[i].push_back(d);
    }
  }
  r.expectEnd();
  // Everything read: the world refuses its part (then nothing changed), or all of it applies.
  world_->restore(reinterpret_cast<const std::uint8_t*>(world.data()), world.size());
  if (link.open_step != static_cast<int64_t>(world_->step())) {
    throw sim::CheckpointError("world_restart checkpoint: the link's open step " +
                               std::to_string(link.open_step) + " is not the world's step " +
                               std::to_string(world_->step()));
  }
  server_->resumeLinkState(link);
  problems_reported_ = problems;
  world_restarts_ = restarts + 1;
  link_faults_ = faults;
  delayed_ = delayed;
  for (int i = 0; i < world_->vehicleCount(); ++i) autopilot_modes_[i] = world_->autopilotMode(i);
  restored_ = true;
  snapshot();
}

void LockstepWorld::restoreFrom(const std::string& path) {
  const std::vector<std::uint8_t> bytes = sim::readCheckpointFile(path);
  try {
    restoreLinkCheckpoint(bytes.data(), bytes.size());
  } catch (const sim::CheckpointError& e) {
    throw sim::CheckpointError(path + ": " + e.what());
  }
}

bool LockstepWorld::endTimeReached() const {
  return config_.end_time > 0.0 && world_->time() >= config_.end_time - 1e-9;
}

/// The answers to the current step k, with the link faults at the world's end: a lost answer
/// is discarded (the autopilot keeps its last command, then fails safe); a delayed one is
/// queued and handed over at step k + delay / control period, stamped with that time (the
/// autopilot receives it then). Commands keep their order: none overtakes a delayed one.
void LockstepWorld::applyCommands() {
  const uint64_t k = world_->step();
  for (int i = 0; i < server_->vehicleCount(); ++i) {
    std::optional<ReceivedCommand> cmd = server_->takeCommand(i);
    const sim::LinkFaults& link = world_->linkFaults(i);
    std::deque<DelayedCommand>& queue = delayed_[i];
    if (cmd && link.command_lost) {
      ++link_faults_[i].commands_lost;
      cmd.reset();
    }
    if (cmd) {
      const auto delay_steps =
          static_cast<uint64_t>(std::llround(link.command_delay / world_->controlPeriod()));
      if (delay_steps > 0 || !queue.empty()) {
        const uint64_t after = queue.empty() ? 0 : queue.back().apply_step;
        queue.push_back({std::max(k + delay_steps, after), *cmd});
        link_faults_[i].commands_delayed += delay_steps > 0 ? 1 : 0;
        cmd.reset();
      }
    }
    bool from_queue = false;
    while (!queue.empty() && queue.front().apply_step <= k) {
      cmd = queue.front().command;
      queue.pop_front();
      from_queue = true;
    }
    if (!cmd) {
      continue;  // no (usable) command: the autopilot keeps the last one, then fails safe
    }
    const sim::AttitudeThrustCommand c{cmd->values.roll, cmd->values.pitch, cmd->values.yaw_rate,
                                       cmd->values.thrust};
    const double stamp = from_queue ? world_->time() : cmd->stamp;
    if (world_->setCommand(i, c, stamp) == sim::CommandResult::kRejected) {
      listener_->onCommandRejected(i, *cmd);
    }
  }
}

/// A vehicle whose state is withheld this step (odometry_dropout, or the state lost by
/// lcm_loss; never step 0, the start-up handshake) gets nothing (no rotor speeds either: the stack
/// never runs unsynchronised with the world), and the server does not wait for its answer.
void LockstepWorld::publishVehicles() {
  const int64_t k = static_cast<int64_t>(world_->step());
  for (int i = 0; i < world_->vehicleCount(); ++i) {
    // Step 0 is the start-up handshake: every vehicle gets it, whatever the faults.
    const bool withheld =
        k > 0 && (!world_->stateEstimateAvailable(i) || world_->linkFaults(i).state_lost);
    if (withheld) {
      server_->skipAnswer(i);
      ++link_faults_[i].states_withheld;
      continue;
    }
    server_->publishState(i, vehicleStateMessage(k, world_->time(), world_->stateEstimate(i)));
    fillRotorSpeedsMessage(k, world_->measuredRotorSpeeds(i), &rotor_msg_);
    server_->publishRotorSpeeds(i, rotor_msg_);
  }
}

void LockstepWorld::publishGroundTruth() {
  fillGroundTruthMessage(world_->groundTruth(), &truth_msg_);
  server_->publishGroundTruth(truth_msg_);
}

void LockstepWorld::measureRealTimeFactor() {
  const auto now = Clock::now();
  const double wall = seconds(now - rtf_window_start_wall_);
  if (wall < 1.0) {
    return;
  }
  real_time_factor_ = (world_->time() - rtf_window_start_sim_) / wall;
  rtf_window_start_wall_ = now;
  rtf_window_start_sim_ = world_->time();
  publishStatus(pfc_lcm::world_status_t::RUNNING, "");
  listener_->onRealTimeFactor(real_time_factor_);
}

/// The autopilot's failsafe is a vehicle behaviour the user must hear about.
void LockstepWorld::reportAutopilotModes() {
  for (int i = 0; i < world_->vehicleCount(); ++i) {
    const sim::AutopilotMode mode = world_->autopilotMode(i);
    if (mode != autopilot_modes_[i]) {
      autopilot_modes_[i] = mode;
      listener_->onAutopilotMode(i, mode);
    }
  }
}

void LockstepWorld::reportLinkProblems() {
  if (server_->problemCount() != problems_reported_) {
    problems_reported_ = server_->problemCount();
    listener_->onLinkProblem(server_->lastProblem(), problems_reported_);
  }
}

void LockstepWorld::publishStatus(int8_t state, const std::string& detail) {
  pfc_lcm::world_status_t status{};
  status.step = static_cast<int64_t>(world_->step());
  status.stamp = world_->time();
  status.lockstep = config_.lockstep;
  status.state = state;
  status.real_time_factor = real_time_factor_;
  status.detail = detail;
  server_->publishWorldStatus(status);
}

void LockstepWorld::snapshot() {
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.time = world_->time();
  status_.step = world_->step();
  status_.real_time_factor = real_time_factor_;
  status_.world = world_->counters();
  for (int i = 0; i < world_->vehicleCount(); ++i) {
    status_.autopilot_modes[i] = autopilot_modes_[i];
    status_.link[i] = server_->counters(i);
    status_.link_faults[i] = link_faults_[i];
  }
  status_.unknown_vehicle_commands = server_->unknownVehicleCommands();
  status_.world_restarts = world_restarts_;
}

/// Loud stop: never a silent hang. Every end is published with its reason.
LockstepOutcome LockstepWorld::stop(int8_t state, const std::string& why) {
  publishStatus(state, why);
  LockstepOutcome outcome;
  outcome.state = state;
  outcome.reason = why;
  if (running_) {
    const double wall = seconds(Clock::now() - run_start_wall_);
    outcome.overall_real_time_factor = wall > 0.0 ? (world_->time() - run_start_sim_) / wall : 0.0;
  }
  snapshot();
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.stopped = true;
  status_.outcome = outcome;
  return outcome;
}

LockstepStatus LockstepWorld::status() const {
  std::lock_guard<std::mutex> lock(status_mutex_);
  return status_;
}

}  // namespace passive_force_control::bridge
