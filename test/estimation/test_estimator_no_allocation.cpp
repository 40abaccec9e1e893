// Proves that one estimator step (rotor speeds + predict + update) allocates nothing: the
// global operator new of this test binary counts every allocation while a flag is set.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "../support/allocation_counter.h"
#include "passive_force_control/estimation/usque_force_estimator.h"
#include "synthetic_flight.h"

using passive_force_control::allocation_test::g_allocations;
using passive_force_control::allocation_test::g_counting;

using namespace passive_force_control;

TEST(NoAllocation, CounterSeesAllocations) {
  // The instrument works: a vector allocation is counted.
  g_allocations = 0;
  g_counting = true;
  std::vector<double>* v = new std::vector<double>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 2);
}

TEST(NoAllocation, EstimatorStepsAllocateNothing) {
  const model::FireflyParameters v =
      model::FireflyParameters::fromYamlFile(std::string(PFC_SOURCE_DIR) + "/config/firefly.yaml");
  estimation::UsqueForceEstimator e(
      v, estimation::ForceEstimatorParameters::fromYamlFile(std::string(PFC_SOURCE_DIR) +
                                                            "/config/force_estimator.yaml"));
  test::SyntheticFlight flight(v, test::Trajectory::kFigureEight,
                               test::stepProfile({{2.0, 5.0, {Eigen::Vector3d(3, 0, 0), 0.1}}}),
                               41);
  std::vector<test::FlightFrame> frames;
  for (int k = 0; k < 2000; ++k) frames.push_back(flight.next());
  // Bad inputs, a gap and stale rotor speeds are part of the steps too.
  frames[700].odometry.position.x() = std::numeric_limits<double>::quiet_NaN();
  frames[900].odometry.orientation.coeffs() *= 1.01;

  g_allocations = 0;
  g_counting = true;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const test::FlightFrame& f = frames[k];
    if (k < 1200 || k > 1220) e.addRotorSpeeds(f.time, f.rotor_speeds);  // stale window
    if (k < 1500 || k > 1530) e.addOdometry(f.odometry);                 // gap
    (void)e.validity();
    (void)e.wrenchCovariance();
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(e.counters().odometry_non_finite, 1u);
  EXPECT_EQ(e.counters().odometry_quaternion_rejected, 1u);
  EXPECT_EQ(e.counters().gap_resets, 1u);
  EXPECT_GT(e.counters().stale_rotor_steps, 0u);
  EXPECT_GT(e.counters().odometry_accepted, 1900u);
}
