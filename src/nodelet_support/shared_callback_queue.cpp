#include "passive_force_control/nodelet_support/shared_callback_queue.h"

#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace passive_force_control::nodelet_support {

std::shared_ptr<SharedCallbackQueue> SharedCallbackQueue::get(const std::string& name) {
  if (name.empty()) throw std::invalid_argument("SharedCallbackQueue: empty name");
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<SharedCallbackQueue>> queues;
  std::lock_guard<std::mutex> lock(mutex);
  std::weak_ptr<SharedCallbackQueue>& slot = queues[name];
  std::shared_ptr<SharedCallbackQueue> q = slot.lock();
  if (!q) {
    q.reset(new SharedCallbackQueue(name));
    slot = q;
  }
  return q;
}

SharedCallbackQueue::SharedCallbackQueue(std::string name)
    : name_(std::move(name)), thread_([this] { run(); }) {}

SharedCallbackQueue::~SharedCallbackQueue() {
  running_ = false;
  queue_.disable();  // wakes the thread if it waits
  if (thread_.get_id() == std::this_thread::get_id()) {
    thread_.detach();  // released from one of its own callbacks: it ends after this one
  } else if (thread_.joinable()) {
    thread_.join();
  }
}

void SharedCallbackQueue::run() {
  // The wait ends with a callback (at once) or after 0.1 s (to see running_): idle cost only.
  while (running_.load() && ros::ok()) queue_.callAvailable(ros::WallDuration(0.1));
}

ros::NodeHandle chainNodeHandle(const ros::NodeHandle& nh,
                                std::shared_ptr<SharedCallbackQueue>* holder) {
  std::string name;
  nh.param<std::string>("chain_callback_queue", name, "");
  ros::NodeHandle out(nh);
  if (name.empty()) return out;
  *holder = SharedCallbackQueue::get(name);
  out.setCallbackQueue((*holder)->queue());
  return out;
}

}  // namespace passive_force_control::nodelet_support
