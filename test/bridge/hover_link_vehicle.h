#pragma once
// The vehicle side of the lockstep bridge tests: a real LcmVehicleLink in its own thread that
// answers every state with the hover test controller's command and records the steps it got.

#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hover_test_controller.h"
#include "passive_force_control/bridge/lcm_vehicle_link.h"
#include "passive_force_control/model/firefly_parameters.h"

namespace passive_force_control::bridge::test {

class HoverLinkVehicle : public VehicleLinkListener {
 public:
  HoverLinkVehicle(const std::string& url, const std::string& name)
      : controller_(model::FireflyParameters().totalMass(), model::FireflyParameters().gravity) {
    VehicleLinkConfig c;
    c.url = url;
    c.vehicle = name;
    c.limits = CommandLimits::forVehicle(model::FireflyParameters(), 0.6, 3.0);
    link_ = std::make_unique<LcmVehicleLink>(c, this);
    controller_.setTarget(Eigen::Vector3d(0.2, -0.1, 1.8));  // a small move: the loop matters
    thread_ = std::thread([this] {
      while (running_) link_->handle(0.01);
    });
  }
  ~HoverLinkVehicle() override {
    running_ = false;
    thread_.join();
  }
  HoverLinkVehicle(const HoverLinkVehicle&) = delete;
  HoverLinkVehicle& operator=(const HoverLinkVehicle&) = delete;

  void onState(const pfc_lcm::vehicle_state_t& s) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      steps_.push_back(s.step);
    }
    const Eigen::Quaterniond q(s.orientation[0], s.orientation[1], s.orientation[2],
                               s.orientation[3]);
    const auto cmd =
        controller_.compute(Eigen::Vector3d(s.position[0], s.position[1], s.position[2]),
                            Eigen::Vector3d(s.velocity[0], s.velocity[1], s.velocity[2]), q);
    link_->sendCommand({cmd.roll, cmd.pitch, cmd.yaw_rate, cmd.thrust}, s.stamp);
  }
  void onRotorSpeeds(const pfc_lcm::rotor_speeds_t&) override {}
  void onLinkProblem(LinkProblem, const std::string&) override {}

  /// Every state's step as received, re-sends included.
  std::vector<int64_t> steps() {
    std::lock_guard<std::mutex> lock(mutex_);
    return steps_;
  }
  /// The received steps without consecutive repeats (a re-sent state counted once).
  std::vector<int64_t> distinctSteps() {
    std::vector<int64_t> distinct;
    for (const int64_t k : steps()) {
      if (distinct.empty() || distinct.back() != k) distinct.push_back(k);
    }
    return distinct;
  }
  VehicleLinkCounters counters() const { return link_->counters(); }

 private:
  HoverTestController controller_;
  std::unique_ptr<LcmVehicleLink> link_;
  std::atomic<bool> running_{true};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<int64_t> steps_;
};

}  // namespace passive_force_control::bridge::test
