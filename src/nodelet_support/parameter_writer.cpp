#include "passive_force_control/nodelet_support/parameter_writer.h"

#include <ros/param.h>

namespace passive_force_control::nodelet_support {

ParameterWriter::ParameterWriter() : thread_([this] { run(); }) {}

ParameterWriter::~ParameterWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();  // run() drains the queue before it returns
}

void ParameterWriter::set(const std::string& key, const XmlRpc::XmlRpcValue& value) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(Write{key, value, false});
  }
  wake_.notify_one();
}

void ParameterWriter::erase(const std::string& key) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(Write{key, XmlRpc::XmlRpcValue(), true});
  }
  wake_.notify_one();
}

void ParameterWriter::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return queue_.empty() && !busy_; });
}

void ParameterWriter::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stop_ and nothing left
    Write w = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    if (w.erase) {
      ros::param::del(w.key);
    } else {
      ros::param::set(w.key, w.value);
    }
    lock.lock();
    busy_ = false;
    if (queue_.empty()) idle_.notify_all();
  }
}

}  // namespace passive_force_control::nodelet_support
