#pragma once

// Parameter-server writes off the control path: setParam/deleteParam are blocking XML-RPC calls
// to the master (milliseconds, seconds if the master is busy or gone). A nodelet that records
// state there (the admittance's ~calibration) hands them to this writer's thread, which
// performs them in order; destruction waits for what is queued.

#include <xmlrpcpp/XmlRpcValue.h>

#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

namespace passive_force_control::nodelet_support {

class ParameterWriter {
 public:
  ParameterWriter();
  ~ParameterWriter();
  ParameterWriter(const ParameterWriter&) = delete;
  ParameterWriter& operator=(const ParameterWriter&) = delete;

  /// Queues ros::param::set(key, value) (key resolved by the caller: absolute).
  void set(const std::string& key, const XmlRpc::XmlRpcValue& value);
  /// Queues ros::param::del(key).
  void erase(const std::string& key);
  /// Blocks until every queued write is done (tests, shutdown).
  void flush();

 private:
  struct Write {
    std::string key;
    XmlRpc::XmlRpcValue value;
    bool erase = false;
  };
  void run();

  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<Write> queue_;
  bool busy_ = false;
  bool stop_ = false;
  std::thread thread_;  // last: started once the rest is constructed
};

}  // namespace passive_force_control::nodelet_support
