#pragma once
// Counts every global operator new of a test binary while counting is on (allocation_counter.cpp
// replaces the operators; link it into the test). allocation_counter_malloc.cpp also counts
// malloc, for code that allocates without operator new (a QP library).

#include <atomic>
#include <memory>
#include <utility>

#include "passive_force_control/mpc/linear_mpc_qp_solver.h"

namespace passive_force_control::allocation_test {

extern std::atomic<bool> g_counting;
extern std::atomic<long> g_allocations;

/// Passes the QP to a library solver with counting paused: qpOASES allocates small work arrays
/// in every hot start (about 16 per solve, test_linear_mpc_allocation records it), which is the
/// library's business, not the caller's.
class UncountedSolver final : public mpc::LinearMpcQpSolver {
 public:
  explicit UncountedSolver(std::unique_ptr<mpc::LinearMpcQpSolver> inner)
      : inner_(std::move(inner)) {}
  const char* name() const override { return inner_->name(); }
  void setup(const Eigen::MatrixXd& h, const Eigen::VectorXd& l,
             const Eigen::VectorXd& u) override {
    inner_->setup(h, l, u);
  }
  mpc::QpSolveResult solve(const Eigen::VectorXd& g, Eigen::VectorXd& x) override {
    const bool counting = g_counting.exchange(false);
    const mpc::QpSolveResult r = inner_->solve(g, x);
    g_counting = counting;
    return r;
  }
  void resetWarmStart() override { inner_->resetWarmStart(); }

 private:
  std::unique_ptr<mpc::LinearMpcQpSolver> inner_;
};

}  // namespace passive_force_control::allocation_test
