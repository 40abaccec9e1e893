#pragma once

// One callback queue and the one thread that serves it, shared by the nodelets of a process
// that name the same queue (docs/performance.md "Wake-ups"). The chain estimator -> admittance
// -> MPC on one such queue runs back to back on one thread: a message handed from one nodelet
// to the next is queued on the thread that is already running, not handed through the nodelet
// manager's CallbackQueueManager to a (possibly sleeping) worker thread.
#include <ros/callback_queue.h>
#include <ros/node_handle.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>

namespace passive_force_control::nodelet_support {

class SharedCallbackQueue {
 public:
  /// The queue called `name` of this process, created (with its thread) by the first caller;
  /// it lives while a caller holds it. `name` must not be empty.
  static std::shared_ptr<SharedCallbackQueue> get(const std::string& name);

  ~SharedCallbackQueue();
  SharedCallbackQueue(const SharedCallbackQueue&) = delete;
  SharedCallbackQueue& operator=(const SharedCallbackQueue&) = delete;

  ros::CallbackQueue* queue() { return &queue_; }
  const std::string& name() const { return name_; }

 private:
  explicit SharedCallbackQueue(std::string name);
  void run();

  std::string name_;
  ros::CallbackQueue queue_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

/// `nh` with its callbacks on the shared queue named by the namespace parameter
/// `chain_callback_queue` (vehicle.launch `chain_queue`), or `nh` unchanged when that is unset
/// or empty (the nodelet manager's queues). `*holder` keeps the queue alive: declare it before
/// the subscribers and timers so that they are shut down first.
ros::NodeHandle chainNodeHandle(const ros::NodeHandle& nh,
                                std::shared_ptr<SharedCallbackQueue>* holder);

}  // namespace passive_force_control::nodelet_support
