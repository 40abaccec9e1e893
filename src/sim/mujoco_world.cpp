#include "passive_force_control/sim/mujoco_world.h"

#include <mujoco/mujoco.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>

#include "passive_force_control/model/quaternion_utils.h"
#include "passive_force_control/sim/autopilot.h"
#include "passive_force_control/sim/checkpoint_io.h"
#include "passive_force_control/sim/estimator_stand_in.h"
#include "passive_force_control/sim/imu_attitude.h"
#include "passive_force_control/sim/noise_source.h"
#include "passive_force_control/sim/rotor_forces.h"
#include "passive_force_control/sim/scene_generator.h"
#include "passive_force_control/sim/world_checkpoint.h"

namespace passive_force_control::sim {
namespace {

constexpr double kPhysicsPeriod = 0.001;
constexpr int kStepsPerControl = 10;
static_assert(kStepsPerControl == kPhysicsStepsPerControlPeriod,
              "the truth's per-step contact samples hold one control period");

// Noise stream ids: one per consumer, so that adding a vehicle changes no other stream.
constexpr std::uint64_t kEstimatorStream = 1000;
constexpr std::uint64_t kRotorStream = 2000;
constexpr std::uint64_t kWindStream = 3000;
constexpr std::uint64_t kImuStream = 4000;
constexpr std::uint64_t kForceSensorStream = 5000;
constexpr double kBatterySagPeriod = 600.0;  // s: battery_sag is the loss per 10 minutes
constexpr double kSampleTolerance = 1e-9;    // s, for sample schedules on the 1 ms grid
// wire_snag: the spring-damper that holds the wire's payload end at its place. Stiff enough that
// a vehicle's full pull (~20 N) moves it by 4 mm; critically damped for the 0.37 kg payload, and
// D dt / m < 1 for the smallest effective mass at a tube's end (~0.09 kg), so the explicit
// 1 kHz step stays stable.
constexpr double kSnagStiffness = 5000.0;  // N/m
constexpr double kSnagDamping = 50.0;      // N s/m

std::string objectName(const mjModel* m, int type, int id, const char* fallback) {
  const char* name = mj_id2name(m, type, id);
  return name ? std::string(name) : std::string(fallback) + std::to_string(id);
}

struct Vehicle {
  Vehicle(const std::string& vehicle_name, const model::FireflyParameters& nominal,
          const model::FireflyParameters& truth, const WorldConfig& config, std::uint64_t index)
      : name(vehicle_name),
        true_params(truth),
        autopilot(nominal, config.autopilot),
        forces(truth),
        motors(truth.motor_time_constant, truth.max_rotor_speed, kPhysicsPeriod),
        estimator(config.estimator, kPhysicsPeriod,
                  NoiseSource(config.seed, kEstimatorStream + index)),
        imu(config.imu, kPhysicsPeriod, NoiseSource(config.seed, kImuStream + index)),
        rotor_noise(config.seed, kRotorStream + index),
        sensor_noise(config.seed, kForceSensorStream + index) {}

  std::string name;
  int body = -1;
  int qpos_adr = -1;
  int dof_adr = -1;
  model::FireflyParameters true_params;
  Autopilot autopilot;
  RotorForces forces;
  FirstOrderMotors motors;
  EstimatorStandIn estimator;
  ImuAttitude imu;
  NoiseSource rotor_noise;
  RotorSpeedMeasurement rotor_measurement;
  std::uint64_t rotor_samples = 0;
  // Force sensor at the bottom site: the wires tied there (index into the world's wires and
  // the site at the other end of the segment), its filter state and latest reading.
  int bottom_site = -1;
  std::vector<std::pair<std::size_t, int>> sensor_wires;
  NoiseSource sensor_noise;
  Eigen::Vector3d sensor_filtered = Eigen::Vector3d::Zero();
  Eigen::Vector3d sensor_true = Eigen::Vector3d::Zero();
  ForceSensorReading sensor;
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();  // world frame, this physics step
  bool odometry_available = true;                  // no odometry_dropout at the output time
  LinkFaults link;                                 // lcm_loss / lcm_delay at the output time
  Eigen::Vector3d odometry_jump = Eigen::Vector3d::Zero();           // odometry_jump offsets, world
  model::RotorVector rotor_efficiency = model::RotorVector::Ones();  // rotor_efficiency faults
  std::array<bool, model::kRotorCount> rotor_failed{};               // rotor_failure faults
  // Sums over the physics steps of this control period (the truth's period mean):
  // external force (world) and torque (body).
  Eigen::Vector3d force_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_sum = Eigen::Vector3d::Zero();
  // Contact force of each physics step of this control period (the truth's 1 kHz contacts).
  std::array<ContactSample, kPhysicsStepsPerControlPeriod> contact_samples{};
  int contact_sample_count = 0;
};

struct Actor {
  Actor(const ActorConfig& c, NoiseSource noise) : config(c), gust_noise(noise) {}
  ActorConfig config;
  int mocap = -1;    // kMocapBody
  int tendon = -1;   // kWireLength
  int vehicle = -1;  // kWind
  NoiseSource gust_noise;
  Eigen::Vector3d gust = Eigen::Vector3d::Zero();
  int arm_body = -1;                                     // kMocapBody with an arm
  std::array<int, 3> arm_qpos{{-1, -1, -1}};             // its three slide joints
  std::array<Eigen::Vector3d, 3> arm_axes{};             // world axes of those joints
  Eigen::Vector3d arm_origin = Eigen::Vector3d::Zero();  // body position at qpos = 0
};

/// A wire of the scene: a limited tendon, rigid (MuJoCo's limit) or elastic (the world's
/// tension-only spring-damper).
struct Wire {
  int tendon = -1;
  double stiffness = 0.0;  // N/m, 0 = rigid
  double damping = 0.0;    // N s/m
  double tension = 0.0;    // N, this physics step
  bool broken = false;     // wire_break fault: no tension from then on
};

/// A wire_snag fault's hold: the site at the wire's payload end, its body (free-floating,
/// not a vehicle), and where the snag caught it.
struct Snag {
  int site = -1;  // -1: the fault is not a wire_snag
  int body = -1;
  bool holding = false;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
};

}  // namespace

class MujocoWorld::Impl {
 public:
  explicit Impl(const WorldConfig& config);
  ~Impl() { release(); }
  // Also on a constructor that throws after loading (the destructor does not run then).
  void release() {
    if (data_) mj_deleteData(data_);
    if (model_) mj_deleteModel(model_);
    data_ = nullptr;
    model_ = nullptr;
  }

  void loadScene();
  void loadSceneFile();
  void setUpVehicles();
  void applyOverrides();
  void setUpActors();
  void setUpArm(Actor& a, int body, const std::string& key);
  void setInitialState();
  void setUpFaults();
  void applyFaults(double time);
  void applySnags(double time);
  Snag snagOf(int wire, const std::string& key) const;
  void updateOdometryFaults(double time);

  model::RigidBodyState readState(const Vehicle& v) const;
  void applyActors(double time, bool advance_gusts);
  void applyArms(double time);
  void applyElasticWires();
  double elasticTension(const Wire& w) const;
  template <typename F>
  void forEachTendonJacobianEntry(int tendon, F&& f) const;
  Eigen::Matrix<double, 6, 1> elasticForceOn(int dof_adr) const;
  void updateForceSensors(double time);
  void sampleRotorSpeeds(Vehicle& v, double time);
  void physicsStep();
  void accumulateTruth(double step_time);
  ContactSample contactOn(const Vehicle& v, double step_time) const;
  double wireTension(int tendon) const;
  void refreshOutputs(int steps_in_period);
  void refreshTruth(int steps_in_period);
  void forward();
  std::uint64_t modelHash() const;
  SceneFingerprint fingerprint() const;
  void save(CheckpointWriter& w) const;
  void restore(CheckpointReader& r);
  void saveVehicle(CheckpointWriter& w, const Vehicle& v) const;
  void restoreVehicle(CheckpointReader& r, Vehicle& v);
  void countWarnings();
  void checkDivergence();

  CommandResult setCommand(int vehicle, const AttitudeThrustCommand& command, double stamp);
  void stepControlPeriod();
  const Vehicle& vehicle(int index) const;

  WorldConfig config_;
  model::FireflyParameters nominal_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::vector<Vehicle> vehicles_;
  std::vector<std::string> names_;
  std::vector<Actor> actors_;
  std::vector<Wire> wires_;
  std::vector<double> tension_sums_;  // per wire, this control period
  int payload_body_ = -1;
  GroundTruth truth_;
  WorldCounters counters_;
  std::uint64_t warnings_seen_ = 0;
  FaultSchedule faults_;
  std::vector<int> fault_targets_;  // per fault: vehicle index, or wire index (wire faults)
  std::vector<Snag> snags_;         // per fault (site -1 unless a wire_snag)
  // The qpos and qacc_warmstart the last output forward pass (forward()) started from: it
  // normalises the quaternions in qpos and writes its own qacc into the warm start, so a
  // restore needs the ones before to redo that pass bit for bit.
  std::vector<double> forward_qpos_;
  std::vector<double> forward_warmstart_;
  std::uint64_t model_hash_ = 0;  // of the model as constructed (fingerprint())
};

MujocoWorld::Impl::Impl(const WorldConfig& config) : config_(config) {
  installMujocoHandlers();
  config_.validate();
  nominal_ = model::FireflyParameters::fromYamlFile(config_.firefly_parameters_file);
  try {
    loadScene();
    setUpVehicles();
    applyOverrides();
    setUpActors();
    setUpFaults();
    setInitialState();
    model_hash_ = modelHash();
  } catch (...) {
    release();  // found by the world_config fuzzer: a scene refused after loading leaked it
    throw;
  }
}

void MujocoWorld::Impl::setUpFaults() {
  faults_ = FaultSchedule(config_.faults);
  for (std::size_t i = 0; i < config_.faults.size(); ++i) {
    const FaultConfig& f = config_.faults[i];
    const std::string key = "faults[" + std::to_string(i) + "].target '" + f.target + "'";
    int target = -1;
    if (targetsWire(f.kind)) {
      for (std::size_t w = 0; w < wires_.size(); ++w) {
        const std::string name = objectName(model_, mjOBJ_TENDON, wires_[w].tendon, "tendon");
        if (f.target.empty() ? w == 0 : name == f.target) target = static_cast<int>(w);
      }
      if (target < 0) throw MujocoError(key + ": no wire (limited tendon) of that name");
    } else {
      for (std::size_t k = 0; k < vehicles_.size(); ++k) {
        if (f.target.empty() ? k == 0 : vehicles_[k].name == f.target) {
          target = static_cast<int>(k);
        }
      }
      if (target < 0) throw MujocoError(key + ": not a vehicle of this world");
    }
    fault_targets_.push_back(target);
    snags_.push_back(f.kind == FaultKind::kWireSnag ? snagOf(target, key) : Snag{});
  }
}

Snag MujocoWorld::Impl::snagOf(int wire, const std::string& key) const {
  // The payload end: the last site on the wire's path (a wire runs from a vehicle's bottom
  // site to the payload in every scene). Only a free body can be held by a force.
  const int tendon = wires_[wire].tendon;
  const int last = model_->tendon_adr[tendon] + model_->tendon_num[tendon] - 1;
  if (model_->wrap_type[last] != mjWRAP_SITE) {
    throw MujocoError(key + ": wire_snag needs a wire that ends at a site");
  }
  Snag snag;
  snag.site = model_->wrap_objid[last];
  snag.body = model_->site_bodyid[snag.site];
  const bool free_body = snag.body > 0 && model_->body_jntnum[snag.body] == 1 &&
                         model_->jnt_type[model_->body_jntadr[snag.body]] == mjJNT_FREE &&
                         model_->body_mocapid[snag.body] < 0;
  const bool vehicle = std::any_of(vehicles_.begin(), vehicles_.end(),
                                   [&snag](const Vehicle& v) { return v.body == snag.body; });
  if (!free_body || vehicle) {
    throw MujocoError(key + ": wire_snag needs a wire whose last site is on a free body (the " +
                      "payload), not on a vehicle, a mocap body or the world");
  }
  return snag;
}

void MujocoWorld::Impl::applySnags(double time) {
  // At the state mj_step1 just computed: F = K (anchor - p) - D v at the held site, applied
  // at the body's centre of mass with its moment. The snag bodies are free bodies nobody else
  // pushes, so the world owns their xfrc_applied: zero unless a snag holds them.
  for (const Snag& snag : snags_) {
    if (snag.site >= 0) std::fill_n(data_->xfrc_applied + 6 * snag.body, 6, 0.0);
  }
  const std::vector<FaultConfig>& faults = faults_.faults();
  for (std::size_t i = 0; i < snags_.size(); ++i) {
    Snag& snag = snags_[i];
    if (snag.site < 0) continue;
    const double* x = data_->site_xpos + 3 * snag.site;
    const Eigen::Vector3d p(x[0], x[1], x[2]);
    if (!faults[i].activeAt(time)) {
      snag.holding = false;
      continue;
    }
    if (!snag.holding) {
      snag.holding = true;
      snag.anchor = p;
    }
    std::array<double, 6> vel{};  // [angular; linear], world orientation, at the site
    mj_objectVelocity(model_, data_, mjOBJ_SITE, snag.site, vel.data(), 0);
    const Eigen::Vector3d f =
        kSnagStiffness * (snag.anchor - p) - kSnagDamping * Eigen::Vector3d(vel[3], vel[4], vel[5]);
    const double* c = data_->xipos + 3 * snag.body;
    const Eigen::Vector3d torque = (p - Eigen::Vector3d(c[0], c[1], c[2])).cross(f);
    double* xfrc = data_->xfrc_applied + 6 * snag.body;
    for (int k = 0; k < 3; ++k) {
      xfrc[k] += f[k];
      xfrc[3 + k] += torque[k];
    }
  }
}

void MujocoWorld::Impl::applyFaults(double time) {
  // Physical faults at the start of a physics step: gusts and wind add to the vehicles'
  // external force (after applyActors reset it), rotor faults set each vehicle's rotor
  // factors, a wire break switches the tendon's limit off for good. (A snag holds its payload
  // after mj_step1: applySnags.)
  for (Vehicle& v : vehicles_) {
    v.rotor_efficiency.setOnes();
    v.rotor_failed.fill(false);
  }
  const std::vector<FaultConfig>& faults = faults_.faults();
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const FaultConfig& f = faults[i];
    if (!f.activeAt(time)) continue;
    const int target = fault_targets_[i];
    switch (f.kind) {
      case FaultKind::kGust:
        vehicles_[target].wind += f.magnitude * f.direction.normalized();
        break;
      case FaultKind::kWind: {
        // The rotor drag the world already applies (RotorForces::rotorDrag), on the velocity
        // relative to the moving air instead of over ground: the difference is the wind's
        // force, counted in the truth like a gust. Rotor speeds of the last physics step.
        Vehicle& v = vehicles_[target];
        const model::RigidBodyState s = readState(v);
        const Eigen::Matrix3d r = s.orientation.toRotationMatrix();
        const Eigen::Vector3d v_body = r.transpose() * s.velocity;
        const Eigen::Vector3d wind_body = r.transpose() * (f.magnitude * f.direction.normalized());
        const model::RotorVector& n = v.motors.speeds();
        v.wind += r * (v.forces.rotorDrag(v_body - wind_body, n) - v.forces.rotorDrag(v_body, n));
        break;
      }
      case FaultKind::kRotorEfficiency:
        vehicles_[target].rotor_efficiency[f.rotor] *= f.magnitude;
        break;
      case FaultKind::kRotorFailure:
        vehicles_[target].rotor_failed[f.rotor] = true;
        break;
      case FaultKind::kWireBreak: {
        Wire& w = wires_[target];
        if (!w.broken) {
          w.broken = true;
          w.stiffness = 0.0;
          w.damping = 0.0;
          model_->tendon_limited[w.tendon] = 0;
        }
        break;
      }
      case FaultKind::kOdometryDropout:
      case FaultKind::kStackRestart:
      case FaultKind::kWorldRestart:  // the link's (bridge::LockstepWorld): stop and restore
      case FaultKind::kOdometryJump:
      case FaultKind::kLcmLoss:
      case FaultKind::kLcmDelay:
        break;  // the estimator output and the link: updateOdometryFaults
      case FaultKind::kWireSnag:
        break;  // after mj_step1: applySnags
    }
  }
}

void MujocoWorld::Impl::updateOdometryFaults(double time) {
  // At the output time t_k: a dropout withholds this step's estimate, a jump offsets it.
  for (Vehicle& v : vehicles_) {
    v.odometry_available = true;
    v.odometry_jump.setZero();
    v.link = LinkFaults{};
  }
  // The step whose estimate is output now (the control steps are on the 10 ms grid).
  const auto step =
      static_cast<std::uint64_t>(std::llround(time / (kPhysicsPeriod * kStepsPerControl)));
  const std::vector<FaultConfig>& faults = faults_.faults();
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const FaultConfig& f = faults[i];
    if (!f.activeAt(time + kSampleTolerance)) continue;
    Vehicle& v = vehicles_[fault_targets_[i]];
    if (f.kind == FaultKind::kOdometryDropout) v.odometry_available = false;
    if (f.kind == FaultKind::kOdometryJump)
      v.odometry_jump += f.magnitude * f.direction.normalized();
    if (f.kind == FaultKind::kLcmLoss) {
      const int index = fault_targets_[i];
      v.link.state_lost = v.link.state_lost || linkPacketLost(config_.seed, index, step,
                                                              LinkDirection::kState, f.magnitude);
      v.link.command_lost =
          v.link.command_lost ||
          linkPacketLost(config_.seed, index, step, LinkDirection::kCommand, f.magnitude);
    }
    if (f.kind == FaultKind::kLcmDelay) v.link.command_delay += f.magnitude;
  }
  // stack_restart: no state in the window (the stack is down), and at the first output time
  // after it the start-up handshake with the new stack. Decided on the step grid only.
  const double period = kPhysicsPeriod * kStepsPerControl;
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const FaultConfig& f = faults[i];
    if (f.kind != FaultKind::kStackRestart) continue;
    Vehicle& v = vehicles_[fault_targets_[i]];
    if (f.activeAt(time + kSampleTolerance)) {
      v.odometry_available = false;
      v.link.stack_down = true;
    } else if (f.activeAt(time - period + kSampleTolerance)) {
      v.link.restart_handshake = true;
    }
  }
  for (Vehicle& v : vehicles_) v.estimator.setFaultOffset(v.odometry_jump);
}

void MujocoWorld::Impl::loadScene() {
  if (config_.generate_transport_scene) {
    // Written to a private temporary file (MuJoCo loads from files), removed after loading.
    static std::atomic<unsigned> counter{0};
    const std::filesystem::path file =
        std::filesystem::temp_directory_path() /
        ("pfc_transport_" + std::to_string(config_.transport_scene.vehicle_count) + "_" +
         std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".xml");
    try {
      writeTransportScene(config_.transport_scene, config_.models_directory, file.string());
    } catch (const std::exception& e) {
      throw MujocoError(std::string("transport_n: ") + e.what());
    }
    config_.scene_file = file.string();
    try {
      loadSceneFile();
    } catch (...) {
      std::filesystem::remove(file);
      throw;
    }
    std::filesystem::remove(file);
    return;
  }
  loadSceneFile();
}

void MujocoWorld::Impl::loadSceneFile() {
  const std::string& path = config_.scene_file;
  if (!std::filesystem::is_regular_file(path)) {
    throw MujocoError("scene file '" + path + "' does not exist");
  }
  std::array<char, 1024> error{};
  model_ = mj_loadXML(path.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
  if (!model_) {
    throw MujocoError("scene '" + path + "' does not load: " + std::string(error.data()));
  }
  if (std::abs(model_->opt.timestep - kPhysicsPeriod) > 1e-12) {
    throw MujocoError("scene '" + path + "': option timestep must be 0.001 (1 kHz physics)");
  }
  if (model_->opt.integrator != mjINT_EULER) {
    throw MujocoError("scene '" + path +
                      "': option integrator must be Euler (the world splits mj_step)");
  }
  data_ = mj_makeData(model_);
  if (!data_) throw MujocoError("scene '" + path + "': mj_makeData failed");
  forward_qpos_.assign(static_cast<std::size_t>(model_->nq), 0.0);
  forward_warmstart_.assign(static_cast<std::size_t>(model_->nv), 0.0);
}

void MujocoWorld::Impl::setUpVehicles() {
  model::FireflyParameters truth = nominal_;
  const ModelMismatch& f = config_.mismatch;
  truth.body_mass *= 1.0 + f.mass;
  truth.rotor_mass *= 1.0 + f.mass;
  truth.inertia = physicalInertia(nominal_.inertia) * (1.0 + f.inertia);
  truth.thrust_constant *= 1.0 + f.thrust_constant;
  truth.drag_coefficient *= 1.0 + f.rotor_drag;
  truth.motor_time_constant *= 1.0 + f.motor_time_constant;

  vehicles_.reserve(config_.vehicles.size());
  for (std::size_t i = 0; i < config_.vehicles.size(); ++i) {
    const std::string& name = config_.vehicles[i].name;
    const int body = mj_name2id(model_, mjOBJ_BODY, name.c_str());
    if (body < 0) {
      throw MujocoError("vehicle '" + name + "': the scene '" + config_.scene_file +
                        "' has no body of that name");
    }
    if (model_->body_parentid[body] != 0 || model_->body_jntnum[body] != 1 ||
        model_->jnt_type[model_->body_jntadr[body]] != mjJNT_FREE) {
      throw MujocoError("vehicle '" + name +
                        "': its body must be a child of the world with exactly one free joint");
    }
    Vehicle& v = vehicles_.emplace_back(name, nominal_, truth, config_, i);
    v.body = body;
    v.qpos_adr = model_->jnt_qposadr[model_->body_jntadr[body]];
    v.dof_adr = model_->jnt_dofadr[model_->body_jntadr[body]];
    // Truth from config/firefly.yaml (the MJCF values are placeholders): centre of mass at
    // the body origin, principal axes = body axes.
    model_->body_mass[body] = truth.totalMass();
    for (int k = 0; k < 3; ++k) {
      model_->body_inertia[3 * body + k] = truth.inertia[k];
      model_->body_ipos[3 * body + k] = 0.0;
    }
    model_->body_iquat[4 * body] = 1.0;
    for (int k = 1; k < 4; ++k) model_->body_iquat[4 * body + k] = 0.0;
    names_.push_back(name);
  }
  if (!config_.payload_body.empty()) {
    payload_body_ = mj_name2id(model_, mjOBJ_BODY, config_.payload_body.c_str());
    if (payload_body_ < 0) {
      throw MujocoError("payload_body '" + config_.payload_body + "': no such body in the scene");
    }
  }
  for (int t = 0; t < model_->ntendon; ++t) {
    if (model_->tendon_limited[t]) wires_.push_back(Wire{t});
  }
  tension_sums_.assign(wires_.size(), 0.0);
  // Force sensor: every wire with the vehicle's bottom site on its path; the neighbouring
  // site on the path gives the direction of the segment at the sensor.
  for (Vehicle& v : vehicles_) {
    if (!config_.force_sensor.enabled) break;
    v.bottom_site = mj_name2id(model_, mjOBJ_SITE, (v.name + "_bottom").c_str());
    if (v.bottom_site < 0) continue;
    for (std::size_t w = 0; w < wires_.size(); ++w) {
      const int t = wires_[w].tendon;
      const int adr = model_->tendon_adr[t];
      const int num = model_->tendon_num[t];
      for (int j = 0; j < num; ++j) {
        if (model_->wrap_type[adr + j] != mjWRAP_SITE ||
            model_->wrap_objid[adr + j] != v.bottom_site) {
          continue;
        }
        const int n = j + 1 < num ? j + 1 : j - 1;
        if (n >= 0 && model_->wrap_type[adr + n] == mjWRAP_SITE) {
          v.sensor_wires.emplace_back(w, model_->wrap_objid[adr + n]);
        }
      }
    }
    v.sensor.present = true;
  }
}

void MujocoWorld::Impl::applyOverrides() {
  for (const BodyMassOverride& o : config_.mass_overrides) {
    const int body = mj_name2id(model_, mjOBJ_BODY, o.name.c_str());
    if (body < 0) throw MujocoError("body_masses: no body '" + o.name + "' in the scene");
    for (const Vehicle& v : vehicles_) {
      if (v.body == body) {
        throw MujocoError("body_masses: '" + o.name +
                          "' is a vehicle; its mass comes from firefly_parameters and mismatch");
      }
    }
    if (!(model_->body_mass[body] > 0.0)) {
      throw MujocoError("body_masses: body '" + o.name + "' has no mass to scale");
    }
    const double scale = o.mass / model_->body_mass[body];
    model_->body_mass[body] = o.mass;
    for (int k = 0; k < 3; ++k) model_->body_inertia[3 * body + k] *= scale;
  }
  for (const WireOverride& o : config_.wire_overrides) {
    const int t = mj_name2id(model_, mjOBJ_TENDON, o.name.c_str());
    if (t < 0 || !model_->tendon_limited[t]) {
      throw MujocoError("wires: no wire (limited tendon) '" + o.name + "' in the scene");
    }
    model_->tendon_range[2 * t] = 0.0;
    model_->tendon_range[2 * t + 1] = o.length;
    if (o.stiffness > 0.0) {
      // Elastic: the world applies the spring; MuJoCo's limit constraint is switched off
      // (the range stays the rest length, which wire_length actors move).
      for (Wire& w : wires_) {
        if (w.tendon == t) {
          w.stiffness = o.stiffness;
          w.damping = o.damping;
        }
      }
      model_->tendon_limited[t] = 0;
    }
  }
  mj_setConst(model_, data_);  // masses changed: recompute the derived constants
}

void MujocoWorld::Impl::setUpActors() {
  for (std::size_t i = 0; i < config_.actors.size(); ++i) {
    const ActorConfig& c = config_.actors[i];
    Actor a{c, NoiseSource(config_.seed, kWindStream + i)};
    const std::string key = "actors[" + std::to_string(i) + "].target '" + c.target + "'";
    switch (c.kind) {
      case ActorKind::kMocapBody: {
        const int body = mj_name2id(model_, mjOBJ_BODY, c.target.c_str());
        if (c.arm) {
          setUpArm(a, body, key);
          break;
        }
        if (body < 0 || model_->body_mocapid[body] < 0) {
          throw MujocoError(key + ": no mocap body of that name in the scene");
        }
        a.mocap = model_->body_mocapid[body];
        break;
      }
      case ActorKind::kWireLength: {
        a.tendon = mj_name2id(model_, mjOBJ_TENDON, c.target.c_str());
        const bool is_wire = std::any_of(wires_.begin(), wires_.end(),
                                         [&a](const Wire& w) { return w.tendon == a.tendon; });
        if (a.tendon < 0 || !is_wire) {
          throw MujocoError(key + ": no wire (limited tendon) of that name in the scene");
        }
        break;
      }
      case ActorKind::kWind: {
        for (std::size_t k = 0; k < vehicles_.size(); ++k) {
          if (vehicles_[k].name == c.target) a.vehicle = static_cast<int>(k);
        }
        if (a.vehicle < 0) throw MujocoError(key + ": not a vehicle of this world");
        break;
      }
    }
    actors_.push_back(std::move(a));
  }
  mj_setConst(model_, data_);  // arm masses may have changed
}

void MujocoWorld::Impl::setUpArm(Actor& a, int body, const std::string& key) {
  // A person's hand: a body of the world with three orthogonal slide joints (no rotation),
  // pulled to the scripted position by the arm's spring-damper.
  if (body < 0 || model_->body_mocapid[body] >= 0 || model_->body_parentid[body] != 0 ||
      model_->body_jntnum[body] != 3) {
    throw MujocoError(key + ": an arm needs a non-mocap child body of the world with three " +
                      "slide joints");
  }
  const double* bq = model_->body_quat + 4 * body;
  const Eigen::Quaterniond body_rotation(bq[0], bq[1], bq[2], bq[3]);
  for (int j = 0; j < 3; ++j) {
    const int joint = model_->body_jntadr[body] + j;
    if (model_->jnt_type[joint] != mjJNT_SLIDE) {
      throw MujocoError(key + ": the arm's joints must be slide joints");
    }
    a.arm_qpos[j] = model_->jnt_qposadr[joint];
    const double* ax = model_->jnt_axis + 3 * joint;
    a.arm_axes[j] = body_rotation.normalized() * Eigen::Vector3d(ax[0], ax[1], ax[2]).normalized();
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      if (std::abs(a.arm_axes[i].dot(a.arm_axes[j])) > 1e-6) {
        throw MujocoError(key + ": the arm's slide joints must be orthogonal");
      }
    }
  }
  for (int k = 0; k < 3; ++k) a.arm_origin[k] = model_->body_pos[3 * body + k];
  a.arm_body = body;
  if (a.config.arm_mass > 0.0) {
    const double scale = a.config.arm_mass / model_->body_mass[body];
    model_->body_mass[body] = a.config.arm_mass;
    for (int k = 0; k < 3; ++k) model_->body_inertia[3 * body + k] *= scale;
  }
  if (!(model_->body_mass[body] > 0.0)) throw MujocoError(key + ": the arm's hand has no mass");
}

void MujocoWorld::Impl::setInitialState() {
  mj_resetData(model_, data_);
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    Vehicle& v = vehicles_[i];
    const VehicleConfig& c = config_.vehicles[i];
    if (c.override_pose) {
      const Eigen::Quaterniond q(Eigen::AngleAxisd(c.initial_yaw, Eigen::Vector3d::UnitZ()));
      double* qpos = data_->qpos + v.qpos_adr;
      for (int k = 0; k < 3; ++k) qpos[k] = c.initial_position[k];
      qpos[3] = q.w();
      qpos[4] = q.x();
      qpos[5] = q.y();
      qpos[6] = q.z();
    }
    if (c.airborne) {
      v.motors.reset(model::RotorVector::Constant(v.true_params.hoverRotorSpeed()));
      v.autopilot.setHover(0.0);
    } else {
      v.motors.reset(model::RotorVector::Zero());
      v.autopilot.setCommand(AttitudeThrustCommand{}, 0.0);
    }
  }
  for (const Actor& a : actors_) {
    if (a.arm_body < 0) continue;
    const Eigen::Vector3d offset = a.config.profile.valueAt(0.0) - a.arm_origin;
    for (int j = 0; j < 3; ++j) data_->qpos[a.arm_qpos[j]] = a.arm_axes[j].dot(offset);
  }
  applyActors(0.0, false);
  applyFaults(0.0);
  forward();
  truth_.vehicles.resize(vehicles_.size());
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    truth_.vehicles[i].name = vehicles_[i].name;
    vehicles_[i].estimator.reset(readState(vehicles_[i]), 0.0);
    vehicles_[i].imu.reset(readState(vehicles_[i]).orientation);
    sampleRotorSpeeds(vehicles_[i], 0.0);
  }
  truth_.payload.present = payload_body_ >= 0;
  truth_.payload.name = config_.payload_body;
  truth_.wires.resize(wires_.size());
  for (std::size_t w = 0; w < wires_.size(); ++w) {
    truth_.wires[w].name = objectName(model_, mjOBJ_TENDON, wires_[w].tendon, "tendon");
  }
  refreshOutputs(0);  // no period yet: the means are the instant values
}

model::RigidBodyState MujocoWorld::Impl::readState(const Vehicle& v) const {
  // Free joint: qpos = [position (world), quaternion w x y z (body -> world)],
  // qvel = [linear velocity (world), angular velocity (body)].
  const double* qpos = data_->qpos + v.qpos_adr;
  const double* qvel = data_->qvel + v.dof_adr;
  model::RigidBodyState s;
  s.position = Eigen::Vector3d(qpos[0], qpos[1], qpos[2]);
  s.orientation = Eigen::Quaterniond(qpos[3], qpos[4], qpos[5], qpos[6]).normalized();
  s.velocity = Eigen::Vector3d(qvel[0], qvel[1], qvel[2]);
  s.angular_velocity = Eigen::Vector3d(qvel[3], qvel[4], qvel[5]);
  return s;
}

void MujocoWorld::Impl::applyActors(double time, bool advance_gusts) {
  for (Vehicle& v : vehicles_) v.wind.setZero();
  for (Actor& a : actors_) {
    const Eigen::Vector3d value = a.config.profile.valueAt(time);
    switch (a.config.kind) {
      case ActorKind::kMocapBody:
        for (int k = 0; k < 3; ++k) data_->mocap_pos[3 * a.mocap + k] = value[k];
        break;
      case ActorKind::kWireLength:
        model_->tendon_range[2 * a.tendon + 1] = value.x();
        break;
      case ActorKind::kWind: {
        if (advance_gusts && a.config.gust_noise > 0.0) {
          // Ornstein-Uhlenbeck gust: stationary standard deviation gust_noise.
          const double tau = a.config.gust_time_constant;
          a.gust +=
              -a.gust * (kPhysicsPeriod / tau) +
              a.gust_noise.gaussian3(a.config.gust_noise * std::sqrt(2.0 * kPhysicsPeriod / tau));
        }
        vehicles_[a.vehicle].wind += value + a.gust;
        break;
      }
    }
  }
}

void MujocoWorld::Impl::physicsStep() {
  const double time = data_->time;
  applyActors(time, true);
  applyFaults(time);
  mj_step1(model_, data_);
  applyArms(time);
  applySnags(time);
  applyElasticWires();
  const double thrust_scale = 1.0 - config_.battery_sag * time / kBatterySagPeriod;
  for (Vehicle& v : vehicles_) {
    const model::RigidBodyState s = readState(v);
    // The autopilot flies on its own IMU attitude estimate (the truth when it is disabled).
    if (v.autopilot.update(time, v.imu.update(s))) ++counters_.failsafe_activations;
    // A failed rotor's motor gets no drive whatever the mixer asks (it spins down).
    model::RotorVector setpoints = v.autopilot.rotorSpeedSetpoints();
    for (int k = 0; k < model::kRotorCount; ++k) {
      if (v.rotor_failed[k]) setpoints[k] = 0.0;
    }
    const model::RotorVector& n = v.motors.step(setpoints);
    v.forces.setThrustScale(thrust_scale);
    v.forces.setRotorEfficiency(v.rotor_efficiency);
    const Eigen::Matrix3d r = s.orientation.toRotationMatrix();
    const BodyWrench w = v.forces.wrench(r.transpose() * s.velocity, s.angular_velocity, n);
    // xfrc_applied: world-frame force and torque at the body's centre of mass.
    const Eigen::Vector3d force = r * w.force + v.wind;
    const Eigen::Vector3d torque = r * w.torque;
    double* xfrc = data_->xfrc_applied + 6 * v.body;
    for (int k = 0; k < 3; ++k) {
      xfrc[k] = force[k];
      xfrc[3 + k] = torque[k];
    }
  }
  mj_step2(model_, data_);
  checkDivergence();
  accumulateTruth(time);
  updateForceSensors(data_->time);
  for (Vehicle& v : vehicles_) {
    v.estimator.record(readState(v), data_->time);
    sampleRotorSpeeds(v, data_->time);
  }
  ++counters_.physics_steps;
}

void MujocoWorld::Impl::sampleRotorSpeeds(Vehicle& v, double time) {
  // The readings' own schedule: sample n at n / rate (on the 1 ms grid), held in between.
  if (time + kSampleTolerance < static_cast<double>(v.rotor_samples) / config_.rotor_speed_rate) {
    return;
  }
  ++v.rotor_samples;
  v.rotor_measurement.stamp = time;
  const double q = config_.rotor_speed_quantization;
  for (int k = 0; k < model::kRotorCount; ++k) {
    double n = v.motors.speeds()[k] + v.rotor_noise.gaussian(config_.rotor_speed_noise);
    if (q > 0.0) n = std::round(n / q) * q;
    v.rotor_measurement.speeds[k] = std::max(0.0, n);
  }
}

void MujocoWorld::Impl::applyArms(double time) {
  // A person holding the wire: F = K (p_ref - p) + D (v_ref - v) + m g_up on the hand (the
  // arm's weight is the person's business), at the state mj_step1 just computed.
  constexpr double kSlopeStep = 1e-4;  // s, central difference of the piecewise-linear path
  for (const Actor& a : actors_) {
    if (a.arm_body < 0) continue;
    const Profile& path = a.config.profile;
    const Eigen::Vector3d p_ref = path.valueAt(time);
    const Eigen::Vector3d v_ref =
        (path.valueAt(time + kSlopeStep) - path.valueAt(std::max(0.0, time - kSlopeStep))) /
        (time + kSlopeStep - std::max(0.0, time - kSlopeStep));
    const double* x = data_->xpos + 3 * a.arm_body;
    std::array<double, 6> vel{};  // [angular; linear], world orientation
    mj_objectVelocity(model_, data_, mjOBJ_BODY, a.arm_body, vel.data(), 0);
    const Eigen::Vector3d p(x[0], x[1], x[2]);
    const Eigen::Vector3d v(vel[3], vel[4], vel[5]);
    const Eigen::Vector3d g(model_->opt.gravity[0], model_->opt.gravity[1], model_->opt.gravity[2]);
    const Eigen::Vector3d f = a.config.arm_stiffness * (p_ref - p) +
                              a.config.arm_damping * (v_ref - v) -
                              model_->body_mass[a.arm_body] * g;
    double* xfrc = data_->xfrc_applied + 6 * a.arm_body;
    for (int k = 0; k < 3; ++k) {
      xfrc[k] = f[k];
      xfrc[3 + k] = 0.0;
    }
  }
}

template <typename F>
void MujocoWorld::Impl::forEachTendonJacobianEntry(int tendon, F&& f) const {
  // ten_J is dense (ntendon x nv) or sparse (rows with column indices), as the model says.
  const int nv = model_->nv;
  if (mj_isSparse(model_)) {
    const int adr = data_->ten_J_rowadr[tendon];
    for (int k = 0; k < data_->ten_J_rownnz[tendon]; ++k) {
      f(data_->ten_J_colind[adr + k], data_->ten_J[adr + k]);
    }
    return;
  }
  const double* row = data_->ten_J + static_cast<std::ptrdiff_t>(tendon) * nv;
  for (int i = 0; i < nv; ++i) {
    if (row[i] != 0.0) f(i, row[i]);
  }
}

double MujocoWorld::Impl::elasticTension(const Wire& w) const {
  // Tension-only Kelvin-Voigt: stretch beyond the rest length pulls, a slack wire does not
  // push, and the damping cannot make the tension negative.
  const double rest = model_->tendon_range[2 * w.tendon + 1];
  const double stretch = data_->ten_length[w.tendon] - rest;
  if (stretch <= 0.0) return 0.0;
  return std::max(0.0, w.stiffness * stretch + w.damping * data_->ten_velocity[w.tendon]);
}

void MujocoWorld::Impl::applyElasticWires() {
  // The world owns qfrc_applied: each step it holds exactly the elastic wires' forces,
  // -J^T T with J the tendon's Jacobian (ten_J), from mj_step1's kinematics.
  const int nv = model_->nv;
  std::fill(data_->qfrc_applied, data_->qfrc_applied + nv, 0.0);
  for (Wire& w : wires_) {
    if (w.stiffness <= 0.0) continue;
    w.tension = elasticTension(w);
    if (w.tension == 0.0) continue;
    forEachTendonJacobianEntry(
        w.tendon, [this, &w](int i, double j) { data_->qfrc_applied[i] -= j * w.tension; });
  }
}

Eigen::Matrix<double, 6, 1> MujocoWorld::Impl::elasticForceOn(int dof_adr) const {
  // The elastic wires' generalized force on a free joint at the current kinematics.
  Eigen::Matrix<double, 6, 1> f = Eigen::Matrix<double, 6, 1>::Zero();
  for (const Wire& w : wires_) {
    if (w.stiffness <= 0.0) continue;
    const double tension = elasticTension(w);
    forEachTendonJacobianEntry(w.tendon, [&f, tension, dof_adr](int i, double j) {
      if (i >= dof_adr && i < dof_adr + 6) f[i - dof_adr] -= j * tension;
    });
  }
  return f;
}

void MujocoWorld::Impl::updateForceSensors(double time) {
  // The wires' pull at the bottom site, in the body axes, from the kinematics and tensions
  // this step integrated; then the sensor's filter, its sample schedule, noise, resolution
  // and range (docs/sim.md).
  const ForceSensorConfig& c = config_.force_sensor;
  if (!c.enabled) return;
  const double alpha =
      c.filter_cutoff > 0.0 ? 1.0 - std::exp(-2.0 * M_PI * c.filter_cutoff * kPhysicsPeriod) : 1.0;
  for (Vehicle& v : vehicles_) {
    if (!v.sensor.present) continue;
    Eigen::Vector3d f_world = Eigen::Vector3d::Zero();
    const double* xs = data_->site_xpos + 3 * v.bottom_site;
    for (const auto& [w, other] : v.sensor_wires) {
      const double* xo = data_->site_xpos + 3 * other;
      const Eigen::Vector3d d(xo[0] - xs[0], xo[1] - xs[1], xo[2] - xs[2]);
      const double len = d.norm();
      if (len > 1e-9) f_world += wires_[w].tension * d / len;
    }
    const double* xm = data_->xmat + 9 * v.body;  // row-major body -> world
    const Eigen::Matrix3d r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(xm);
    v.sensor_true = r.transpose() * f_world;
    v.sensor_filtered += alpha * (v.sensor_true - v.sensor_filtered);
    if (time + kSampleTolerance < static_cast<double>(v.sensor.samples + 1) / c.rate) continue;
    ++v.sensor.samples;
    v.sensor.stamp = time;
    v.sensor.true_force = v.sensor_true;
    const auto reading = [&v](double value, double noise, double step, double lo, double hi) {
      double x = value + v.sensor_noise.gaussian(noise);
      if (step > 0.0) x = std::round(x / step) * step;
      return std::clamp(x, lo, hi);
    };
    v.sensor.force.x() =
        reading(v.sensor_filtered.x(), c.noise_xy, c.resolution_xy, -c.range_xy, c.range_xy);
    v.sensor.force.y() =
        reading(v.sensor_filtered.y(), c.noise_xy, c.resolution_xy, -c.range_xy, c.range_xy);
    v.sensor.force.z() = reading(v.sensor_filtered.z(), c.noise_z, c.resolution_z,
                                 -c.range_z_tension, c.range_z_compression);
  }
}

void MujocoWorld::Impl::accumulateTruth(double step_time) {
  // Right after mj_step2, qfrc_constraint and efc_force are the ones its forward part solved
  // and its Euler update integrated (at the state before the update; qfrc_passive is from
  // mj_step1 at that state, wind is what this step put into xfrc_applied). Summed here, they
  // give the period's impulse; the next step's mj_step1 would not touch them.
  for (Vehicle& v : vehicles_) {
    const double* c = data_->qfrc_constraint + v.dof_adr;
    const double* p = data_->qfrc_passive + v.dof_adr;
    const double* a = data_->qfrc_applied + v.dof_adr;  // elastic wires (0 without)
    v.force_sum +=
        Eigen::Vector3d(c[0] + p[0] + a[0], c[1] + p[1] + a[1], c[2] + p[2] + a[2]) + v.wind;
    v.torque_sum += Eigen::Vector3d(c[3] + p[3] + a[3], c[4] + p[4] + a[4], c[5] + p[5] + a[5]);
    if (v.contact_sample_count < kStepsPerControl) {
      v.contact_samples[v.contact_sample_count++] = contactOn(v, step_time);
    }
  }
  for (std::size_t w = 0; w < wires_.size(); ++w) {
    if (wires_[w].stiffness <= 0.0) wires_[w].tension = wireTension(wires_[w].tendon);
    tension_sums_[w] += wires_[w].tension;
  }
}

ContactSample MujocoWorld::Impl::contactOn(const Vehicle& v, double step_time) const {
  // data_->contact is this step's collision (mj_step1) and efc_force its solve (mj_step2).
  // MuJoCo's contact frame: row 0 the normal from geom1 to geom2, rows 1-2 the tangents; the
  // force in it acts on geom2 (and its opposite on geom1).
  ContactSample sample;
  sample.time = step_time;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& con = data_->contact[i];
    if (con.efc_address < 0) continue;  // excluded: no constraint, no force
    const bool on1 = model_->geom_bodyid[con.geom1] == v.body;
    const bool on2 = model_->geom_bodyid[con.geom2] == v.body;
    if (on1 == on2) continue;  // not the vehicle's, or between its own geoms
    std::array<mjtNum, 6> f{};
    mj_contactForce(model_, data_, i, f.data());
    Eigen::Vector3d world = Eigen::Vector3d::Zero();
    for (int r = 0; r < 3; ++r) {
      world += f[r] * Eigen::Vector3d(con.frame[3 * r], con.frame[3 * r + 1], con.frame[3 * r + 2]);
    }
    sample.force += on2 ? world : Eigen::Vector3d(-world);
    ++sample.contacts;
  }
  return sample;
}

double MujocoWorld::Impl::wireTension(int tendon) const {
  double tension = 0.0;
  for (int r = 0; r < data_->nefc; ++r) {
    if (data_->efc_type[r] == mjCNSTR_LIMIT_TENDON && data_->efc_id[r] == tendon) {
      tension += data_->efc_force[r];
    }
  }
  return tension;
}

void MujocoWorld::Impl::checkDivergence() {
  // MuJoCo answers NaN/huge numbers in qpos/qvel/qacc by resetting mjData to the initial
  // state and warning: a teleport no caller could trust. Stop loudly instead.
  static constexpr std::array<std::pair<int, const char*>, 3> kBad{
      {{mjWARN_BADQPOS, "qpos"}, {mjWARN_BADQVEL, "qvel"}, {mjWARN_BADQACC, "qacc"}}};
  for (const auto& [warning, what] : kBad) {
    if (data_->warning[warning].number > 0) {
      countWarnings();
      throw MujocoError("the simulation diverged near t = " + std::to_string(data_->time) +
                        " s (bad " + what + ", MuJoCo reset its state); the world cannot go on");
    }
  }
}

void MujocoWorld::Impl::countWarnings() {
  std::uint64_t total = 0;
  for (int i = 0; i < mjNWARNING; ++i)
    total += static_cast<std::uint64_t>(data_->warning[i].number);
  if (total > warnings_seen_) counters_.mujoco_warnings += total - warnings_seen_;
  warnings_seen_ = total;
}

void MujocoWorld::Impl::forward() {
  std::copy(data_->qpos, data_->qpos + model_->nq, forward_qpos_.begin());
  std::copy(data_->qacc_warmstart, data_->qacc_warmstart + model_->nv, forward_warmstart_.begin());
  mj_forward(model_, data_);
}

void MujocoWorld::Impl::refreshOutputs(int steps_in_period) {
  refreshTruth(steps_in_period);
  updateOdometryFaults(data_->time);
  for (Vehicle& v : vehicles_) v.estimator.sample(kPhysicsPeriod * kStepsPerControl);
  countWarnings();
}

void MujocoWorld::Impl::refreshTruth(int steps_in_period) {
  // Means over the period's physics steps; with no period yet (t = 0), the instant values.
  // From the world's state only (no noise is drawn): a restored checkpoint calls it again.
  const double mean_scale = steps_in_period > 0 ? 1.0 / steps_in_period : 0.0;
  truth_.time = data_->time;
  truth_.step = counters_.control_steps;
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    Vehicle& v = vehicles_[i];
    VehicleTruth& t = truth_.vehicles[i];
    t.state = readState(v);
    // Generalized constraint + passive force on the free joint: linear part world frame,
    // angular part body frame (about the body origin = centre of mass). Wind is an applied
    // force, so it is added explicitly.
    const double* c = data_->qfrc_constraint + v.dof_adr;
    const double* p = data_->qfrc_passive + v.dof_adr;
    const Eigen::Matrix<double, 6, 1> e = elasticForceOn(v.dof_adr);
    t.external_wrench_instant.force =
        Eigen::Vector3d(c[0] + p[0] + e[0], c[1] + p[1] + e[1], c[2] + p[2] + e[2]) + v.wind;
    t.external_torque_body_instant =
        Eigen::Vector3d(c[3] + p[3] + e[3], c[4] + p[4] + e[4], c[5] + p[5] + e[5]);
    t.external_wrench_instant.yaw_torque = t.external_torque_body_instant.z();
    if (steps_in_period > 0) {
      t.external_wrench.force = v.force_sum * mean_scale;
      t.external_torque_body = v.torque_sum * mean_scale;
    } else {
      t.external_wrench.force = t.external_wrench_instant.force;
      t.external_torque_body = t.external_torque_body_instant;
    }
    t.external_wrench.yaw_torque = t.external_torque_body.z();
    t.contact_samples = v.contact_samples;
    t.contact_sample_count = v.contact_sample_count;
    t.rotor_speeds = v.motors.speeds();
    t.rotor_speed_setpoints = v.autopilot.rotorSpeedSetpoints();
    t.mode = v.autopilot.mode();
    t.force_sensor = v.sensor;
    t.autopilot_attitude = v.imu.attitude();
    t.thrust_scale = v.forces.thrustScale();
  }
  if (payload_body_ >= 0) {
    PayloadTruth& pt = truth_.payload;
    const double* x = data_->xpos + 3 * payload_body_;
    const double* q = data_->xquat + 4 * payload_body_;
    pt.position = Eigen::Vector3d(x[0], x[1], x[2]);
    pt.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
    std::array<double, 6> vel{};  // [angular; linear], world orientation
    mj_objectVelocity(model_, data_, mjOBJ_BODY, payload_body_, vel.data(), 0);
    pt.velocity = Eigen::Vector3d(vel[3], vel[4], vel[5]);
    pt.angular_velocity = pt.orientation.conjugate() * Eigen::Vector3d(vel[0], vel[1], vel[2]);
  }
  for (std::size_t w = 0; w < wires_.size(); ++w) {
    const int t = wires_[w].tendon;
    WireTruth& wt = truth_.wires[w];
    wt.length = data_->ten_length[t];
    wt.max_length = model_->tendon_range[2 * t + 1];
    wt.tension_instant = wires_[w].stiffness > 0.0 ? elasticTension(wires_[w]) : wireTension(t);
    wt.tension = steps_in_period > 0 ? tension_sums_[w] * mean_scale : wt.tension_instant;
  }
}

CommandResult MujocoWorld::Impl::setCommand(int index, const AttitudeThrustCommand& command,
                                            double stamp) {
  if (index < 0 || index >= static_cast<int>(vehicles_.size())) {
    throw std::out_of_range("MujocoWorld::setCommand: no vehicle index " + std::to_string(index));
  }
  Vehicle& v = vehicles_[index];
  const bool finite = std::isfinite(command.roll) && std::isfinite(command.pitch) &&
                      std::isfinite(command.yaw_rate) && std::isfinite(command.thrust) &&
                      std::isfinite(stamp);
  // A stamp from the future or older than the last accepted one is not an answer to any
  // state this world produced.
  if (!finite || stamp > data_->time + 1e-9 || stamp < v.autopilot.lastCommandStamp()) {
    ++counters_.rejected_commands;
    return CommandResult::kRejected;
  }
  AttitudeThrustCommand c = command;
  const bool clamped = v.autopilot.clampToEnvelope(c);
  v.autopilot.setCommand(c, stamp);
  if (clamped) {
    ++counters_.clamped_commands;
    return CommandResult::kClamped;
  }
  ++counters_.accepted_commands;
  return CommandResult::kAccepted;
}

void MujocoWorld::Impl::stepControlPeriod() {
  for (Vehicle& v : vehicles_) {
    v.force_sum.setZero();
    v.torque_sum.setZero();
    v.contact_sample_count = 0;
  }
  std::fill(tension_sums_.begin(), tension_sums_.end(), 0.0);
  for (int i = 0; i < kStepsPerControl; ++i) physicsStep();
  ++counters_.control_steps;
  // Instant outputs at exactly t_k: actors at t_k, then a forward pass for the constraint
  // forces (it changes no state, so the period sums above stay what was integrated).
  applyActors(data_->time, false);
  applyFaults(data_->time);
  forward();
  checkDivergence();
  refreshOutputs(kStepsPerControl);
}

const Vehicle& MujocoWorld::Impl::vehicle(int index) const {
  if (index < 0 || index >= static_cast<int>(vehicles_.size())) {
    throw std::out_of_range("MujocoWorld: no vehicle index " + std::to_string(index));
  }
  return vehicles_[index];
}

// --- checkpoint (docs/faults.md, "world_restart") -------------------------------------------

std::uint64_t MujocoWorld::Impl::modelHash() const {
  // The numbers of the model as the constructor left it (masses, inertias, geometry, joints,
  // wire lengths and elasticity, timestep, gravity): another scene file or another override
  // gives another hash.
  std::uint64_t h = fnv1a64(nullptr, 0);
  const auto add = [&h](const auto* p, int n) {
    if (n > 0) h = fnv1a64(p, sizeof(*p) * static_cast<std::size_t>(n), h);
  };
  const mjModel* m = model_;
  add(m->body_parentid, m->nbody);
  add(m->body_mass, m->nbody);
  add(m->body_inertia, 3 * m->nbody);
  add(m->body_pos, 3 * m->nbody);
  add(m->body_quat, 4 * m->nbody);
  add(m->body_ipos, 3 * m->nbody);
  add(m->jnt_type, m->njnt);
  add(m->jnt_qposadr, m->njnt);
  add(m->geom_type, m->ngeom);
  add(m->geom_size, 3 * m->ngeom);
  add(m->geom_pos, 3 * m->ngeom);
  add(m->tendon_range, 2 * m->ntendon);
  add(m->tendon_limited, m->ntendon);
  add(&m->opt.timestep, 1);
  add(m->opt.gravity, 3);
  for (const Wire& w : wires_) {
    add(&w.stiffness, 1);
    add(&w.damping, 1);
  }
  return h;
}

SceneFingerprint MujocoWorld::Impl::fingerprint() const {
  SceneFingerprint f;
  f.vehicle_names = names_;
  const mjModel* m = model_;
  const auto size = [](int n) { return static_cast<std::uint64_t>(n); };
  f.sizes = {{"nq", size(m->nq)},
             {"nv", size(m->nv)},
             {"na", size(m->na)},
             {"nu", size(m->nu)},
             {"nbody", size(m->nbody)},
             {"njnt", size(m->njnt)},
             {"ngeom", size(m->ngeom)},
             {"nsite", size(m->nsite)},
             {"ntendon", size(m->ntendon)},
             {"nmocap", size(m->nmocap)},
             {"nuserdata", size(m->nuserdata)},
             {"njmax", size(m->njmax)},
             {"nconmax", size(m->nconmax)},
             {"wires", wires_.size()},
             {"actors", actors_.size()},
             {"faults", config_.faults.size()},
             {"seed", config_.seed},
             {"model hash", model_hash_}};
  return f;
}

void MujocoWorld::Impl::saveVehicle(CheckpointWriter& w, const Vehicle& v) const {
  w.section("vehicle");
  v.autopilot.save(w);
  v.forces.save(w);
  v.motors.save(w);
  v.estimator.save(w);
  v.imu.save(w);
  v.rotor_noise.save(w);
  w.section("vehicle outputs");
  w.pod(v.rotor_measurement.stamp);
  w.matrix(v.rotor_measurement.speeds);
  w.pod(v.rotor_samples);
  v.sensor_noise.save(w);
  w.matrix(v.sensor_filtered);
  w.matrix(v.sensor_true);
  w.boolean(v.sensor.present);
  w.pod(v.sensor.samples);
  w.pod(v.sensor.stamp);
  w.matrix(v.sensor.force);
  w.matrix(v.sensor.true_force);
  w.matrix(v.wind);
  w.boolean(v.odometry_available);
  w.boolean(v.link.state_lost);
  w.boolean(v.link.command_lost);
  w.pod(v.link.command_delay);
  w.boolean(v.link.restart_handshake);
  w.boolean(v.link.stack_down);
  w.matrix(v.odometry_jump);
  w.matrix(v.rotor_efficiency);
  for (bool failed : v.rotor_failed) w.boolean(failed);
  w.matrix(v.force_sum);
  w.matrix(v.torque_sum);
  for (const ContactSample& c : v.contact_samples) {
    w.pod(c.time);
    w.matrix(c.force);
    w.pod<std::int32_t>(c.contacts);
  }
  w.pod<std::int32_t>(v.contact_sample_count);
}

void MujocoWorld::Impl::restoreVehicle(CheckpointReader& r, Vehicle& v) {
  r.section("vehicle");
  v.autopilot.restore(r);
  v.forces.restore(r);
  v.motors.restore(r);
  v.estimator.restore(r);
  v.imu.restore(r);
  v.rotor_noise.restore(r);
  r.section("vehicle outputs");
  v.rotor_measurement.stamp = r.finite();
  r.matrix(v.rotor_measurement.speeds);
  r.pod(v.rotor_samples);
  v.sensor_noise.restore(r);
  r.matrix(v.sensor_filtered);
  r.matrix(v.sensor_true);
  if (r.boolean() != v.sensor.present) r.fail("force sensor present in one world only");
  r.pod(v.sensor.samples);
  v.sensor.stamp = r.finite();
  r.matrix(v.sensor.force);
  r.matrix(v.sensor.true_force);
  r.matrix(v.wind);
  v.odometry_available = r.boolean();
  v.link.state_lost = r.boolean();
  v.link.command_lost = r.boolean();
  v.link.command_delay = r.finite();
  v.link.restart_handshake = r.boolean();
  v.link.stack_down = r.boolean();
  r.matrix(v.odometry_jump);
  r.matrix(v.rotor_efficiency);
  for (bool& failed : v.rotor_failed) failed = r.boolean();
  r.matrix(v.force_sum);
  r.matrix(v.torque_sum);
  bool finite = v.rotor_measurement.speeds.allFinite() && v.sensor_filtered.allFinite() &&
                v.sensor_true.allFinite() && v.sensor.force.allFinite() &&
                v.sensor.true_force.allFinite() && v.wind.allFinite() &&
                v.odometry_jump.allFinite() && v.rotor_efficiency.allFinite() &&
                v.force_sum.allFinite() && v.torque_sum.allFinite();
  for (ContactSample& c : v.contact_samples) {
    c.time = r.finite();
    r.matrix(c.force);
    c.contacts = r.pod<std::int32_t>();
    finite = finite && c.force.allFinite() && c.contacts >= 0;
  }
  if (!finite) r.fail("non-finite or negative vehicle output");
  v.contact_sample_count = r.pod<std::int32_t>();
  if (v.contact_sample_count < 0 || v.contact_sample_count > kStepsPerControl) {
    r.fail("contact sample count out of range");
  }
}

void MujocoWorld::Impl::save(CheckpointWriter& w) const {
  fingerprint().write(w);
  w.section("world");
  w.pod(counters_.physics_steps);
  w.pod(counters_.control_steps);
  w.pod(counters_.accepted_commands);
  w.pod(counters_.clamped_commands);
  w.pod(counters_.rejected_commands);
  w.pod(counters_.failsafe_activations);
  w.pod(counters_.mujoco_warnings);
  w.pod(warnings_seen_);
  // mjData: the state (time, qpos, qvel, act), the inputs of a forward pass (ctrl, applied
  // forces, mocap, userdata), the qpos and warm start the last forward pass began with and
  // the qpos and acceleration it left (the restore checks that it finds them again), the
  // warnings.
  const mjModel* m = model_;
  const mjData* d = data_;
  w.section("mjData");
  w.pod(d->time);
  w.doubles(forward_qpos_.data(), forward_qpos_.size());
  w.doubles(d->qvel, m->nv);
  w.doubles(d->act, m->na);
  w.doubles(d->ctrl, m->nu);
  w.doubles(d->qfrc_applied, m->nv);
  w.doubles(d->xfrc_applied, 6 * static_cast<std::size_t>(m->nbody));
  w.doubles(d->mocap_pos, 3 * static_cast<std::size_t>(m->nmocap));
  w.doubles(d->mocap_quat, 4 * static_cast<std::size_t>(m->nmocap));
  w.doubles(d->userdata, m->nuserdata);
  w.doubles(forward_warmstart_.data(), forward_warmstart_.size());
  w.doubles(d->qpos, m->nq);
  w.doubles(d->qacc, m->nv);
  for (const mjWarningStat& s : d->warning) {
    w.pod<std::int32_t>(s.lastinfo);
    w.pod<std::int32_t>(s.number);
  }
  // The model's numbers the world changes as it runs: a wire_length actor's rest length,
  // a broken wire's limit.
  w.section("wires");
  for (const Wire& wire : wires_) {
    w.pod(wire.stiffness);
    w.pod(wire.damping);
    w.pod(wire.tension);
    w.boolean(wire.broken);
    w.boolean(m->tendon_limited[wire.tendon] != 0);
    w.pod(m->tendon_range[2 * wire.tendon + 1]);
  }
  w.doubles(tension_sums_.data(), tension_sums_.size());
  for (const Vehicle& v : vehicles_) saveVehicle(w, v);
  w.section("actors");
  for (const Actor& a : actors_) {
    a.gust_noise.save(w);
    w.matrix(a.gust);
  }
  w.section("snags");
  for (const Snag& s : snags_) {
    w.boolean(s.holding);
    w.matrix(s.anchor);
  }
  w.section("end");
}

void MujocoWorld::Impl::restore(CheckpointReader& r) {
  // The caller checked the fingerprint (same model sizes, vehicles, wires, actors, faults).
  r.section("world");
  WorldCounters counters;
  r.pod(counters.physics_steps);
  r.pod(counters.control_steps);
  r.pod(counters.accepted_commands);
  r.pod(counters.clamped_commands);
  r.pod(counters.rejected_commands);
  r.pod(counters.failsafe_activations);
  r.pod(counters.mujoco_warnings);
  if (counters.physics_steps != counters.control_steps * kStepsPerControl) {
    r.fail("physics and control step counts disagree");
  }
  const auto warnings_seen = r.pod<std::uint64_t>();

  const mjModel* m = model_;
  r.section("mjData");
  const double time = r.finite();
  const auto n = [](int count, int per = 1) {
    return static_cast<std::size_t>(count) * static_cast<std::size_t>(per);
  };
  std::vector<double> qpos(n(m->nq)), qvel(n(m->nv)), act(n(m->na)), ctrl(n(m->nu)), qfrc(n(m->nv)),
      xfrc(n(m->nbody, 6)), mocap_pos(n(m->nmocap, 3)), mocap_quat(n(m->nmocap, 4)),
      userdata(n(m->nuserdata)), warmstart(n(m->nv)), qpos_after(n(m->nq)), qacc(n(m->nv));
  for (std::vector<double>* a : {&qpos, &qvel, &act, &ctrl, &qfrc, &xfrc, &mocap_pos, &mocap_quat,
                                 &userdata, &warmstart, &qpos_after, &qacc}) {
    r.doubles(a->data(), a->size());
    if (!std::all_of(a->begin(), a->end(), [](double x) { return std::isfinite(x); })) {
      r.fail("non-finite MuJoCo state");
    }
  }
  std::array<mjWarningStat, mjNWARNING> warnings{};
  for (mjWarningStat& s : warnings) {
    s.lastinfo = r.pod<std::int32_t>();
    s.number = r.pod<std::int32_t>();
    if (s.number < 0) r.fail("negative warning count");
  }
  for (const auto& [warning, what] :
       {std::pair{mjWARN_BADQPOS, "qpos"}, std::pair{mjWARN_BADQVEL, "qvel"},
        std::pair{mjWARN_BADQACC, "qacc"}}) {
    if (warnings[warning].number > 0)
      r.fail(std::string("the world had diverged (bad ") + what + ")");
  }

  r.section("wires");
  for (Wire& w : wires_) {
    w.stiffness = r.finite();
    w.damping = r.finite();
    w.tension = r.finite();
    w.broken = r.boolean();
    model_->tendon_limited[w.tendon] = r.boolean() ? 1 : 0;
    model_->tendon_range[2 * w.tendon + 1] = r.finite();
    if (w.stiffness < 0.0 || w.damping < 0.0) r.fail("negative wire stiffness or damping");
  }
  r.doubles(tension_sums_.data(), tension_sums_.size());
  for (Vehicle& v : vehicles_) restoreVehicle(r, v);
  r.section("actors");
  for (Actor& a : actors_) {
    a.gust_noise.restore(r);
    r.matrix(a.gust);
    if (!a.gust.allFinite()) r.fail("non-finite gust");
  }
  r.section("snags");
  for (Snag& s : snags_) {
    s.holding = r.boolean();
    r.matrix(s.anchor);
    if (!s.anchor.allFinite()) r.fail("non-finite snag anchor");
  }
  r.section("end");
  r.expectEnd();

  counters_ = counters;
  warnings_seen_ = warnings_seen;
  mjData* d = data_;
  d->time = time;
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  std::copy(qvel.begin(), qvel.end(), d->qvel);
  std::copy(act.begin(), act.end(), d->act);
  std::copy(ctrl.begin(), ctrl.end(), d->ctrl);
  std::copy(qfrc.begin(), qfrc.end(), d->qfrc_applied);
  std::copy(xfrc.begin(), xfrc.end(), d->xfrc_applied);
  std::copy(mocap_pos.begin(), mocap_pos.end(), d->mocap_pos);
  std::copy(mocap_quat.begin(), mocap_quat.end(), d->mocap_quat);
  std::copy(userdata.begin(), userdata.end(), d->userdata);
  // The last output forward pass again, from the qpos and warm start it had: the same
  // normalised quaternions, contacts, constraint forces and accelerations, and the same warm
  // start for the next step.
  std::copy(warmstart.begin(), warmstart.end(), d->qacc_warmstart);
  forward();
  std::copy(warnings.begin(), warnings.end(), d->warning);  // as before the pass, which repeats
  if (!std::equal(qpos_after.begin(), qpos_after.end(), d->qpos) ||
      !std::equal(qacc.begin(), qacc.end(), d->qacc)) {
    r.fail("the restored state does not reproduce the checkpoint's positions and accelerations");
  }
  refreshTruth(counters_.control_steps > 0 ? kStepsPerControl : 0);
}

// --- public interface ------------------------------------------------------------------------

MujocoWorld::MujocoWorld(const WorldConfig& config) : impl_(std::make_unique<Impl>(config)) {}
MujocoWorld::~MujocoWorld() = default;

const WorldConfig& MujocoWorld::config() const {
  return impl_->config_;
}
const std::vector<std::string>& MujocoWorld::vehicleNames() const {
  return impl_->names_;
}
int MujocoWorld::vehicleCount() const {
  return static_cast<int>(impl_->vehicles_.size());
}

int MujocoWorld::vehicleIndex(const std::string& name) const {
  std::string known;
  for (std::size_t i = 0; i < impl_->names_.size(); ++i) {
    if (impl_->names_[i] == name) return static_cast<int>(i);
    known += (i ? ", " : "") + impl_->names_[i];
  }
  throw std::invalid_argument("unknown vehicle '" + name + "' (this world has: " + known + ")");
}

double MujocoWorld::time() const {
  return impl_->data_->time;
}
std::uint64_t MujocoWorld::step() const {
  return impl_->counters_.control_steps;
}
const model::FireflyParameters& MujocoWorld::nominalParameters() const {
  return impl_->nominal_;
}
const model::FireflyParameters& MujocoWorld::trueParameters(int vehicle) const {
  return impl_->vehicle(vehicle).true_params;
}
CommandResult MujocoWorld::setCommand(int vehicle, const AttitudeThrustCommand& command,
                                      double stamp) {
  return impl_->setCommand(vehicle, command, stamp);
}
void MujocoWorld::stepControlPeriod() {
  impl_->stepControlPeriod();
}
const StateEstimate& MujocoWorld::stateEstimate(int vehicle) const {
  return impl_->vehicle(vehicle).estimator.estimate();
}
bool MujocoWorld::stateEstimateAvailable(int vehicle) const {
  return impl_->vehicle(vehicle).odometry_available;
}
const LinkFaults& MujocoWorld::linkFaults(int vehicle) const {
  return impl_->vehicle(vehicle).link;
}
int MujocoWorld::activeFaultCount() const {
  return impl_->faults_.activeCount(impl_->data_->time);
}
const RotorSpeedMeasurement& MujocoWorld::measuredRotorSpeeds(int vehicle) const {
  return impl_->vehicle(vehicle).rotor_measurement;
}
const GroundTruth& MujocoWorld::groundTruth() const {
  return impl_->truth_;
}
AutopilotMode MujocoWorld::autopilotMode(int vehicle) const {
  return impl_->vehicle(vehicle).autopilot.mode();
}
const WorldCounters& MujocoWorld::counters() const {
  return impl_->counters_;
}
const mjModel* MujocoWorld::mujocoModel() const {
  return impl_->model_;
}
const mjData* MujocoWorld::mujocoData() const {
  return impl_->data_;
}

std::vector<std::uint8_t> MujocoWorld::checkpoint() const {
  CheckpointWriter w;
  impl_->save(w);
  return frameCheckpoint(w.data());
}

void MujocoWorld::restore(const std::uint8_t* data, std::size_t size) {
  CheckpointReader r = openCheckpoint(data, size);
  const SceneFingerprint fingerprint = impl_->fingerprint();
  fingerprint.check(r);
  // A checkpoint that passes the checksum and fingerprint but is refused further on (a
  // crafted one) must not leave a half-restored world: restore this world's own state then.
  const std::vector<std::uint8_t> backup = checkpoint();
  try {
    impl_->restore(r);
  } catch (...) {
    CheckpointReader b = openCheckpoint(backup.data(), backup.size());
    fingerprint.check(b);
    impl_->restore(b);
    throw;
  }
}

void MujocoWorld::saveCheckpoint(const std::string& path) const {
  writeCheckpointFile(path, checkpoint());
}

void MujocoWorld::restoreCheckpoint(const std::string& path) {
  const std::vector<std::uint8_t> bytes = readCheckpointFile(path);
  try {
    restore(bytes.data(), bytes.size());
  } catch (const CheckpointError& e) {
    throw CheckpointError("checkpoint file '" + path + "': " + e.what());
  }
}

}  // namespace passive_force_control::sim
