// ChainProbe: a measuring stand-in for the autopilot driver, loaded into a vehicle's nodelet
// manager (benchmarks only; see docs/performance.md). It subscribes to the command (as the
// driver would, in process, zero-copy) and to odometry, and measures
//  - the chain latency: receipt of an odometry message by the manager's process -> publication of
//    the command with the same stamp (LinearMpc publishes one per odometry message). Both ends
//    are roscpp receipt times (MessageEvent::getReceiptTime(): set when the transport hands the
//    message to the process's subscription, i.e. after the TCP read for odometry, inside
//    Publisher::publish for the in-process command). They are ros::Time, so wall time only; under
//    /clock the probe uses its own steady-clock stamps taken in its callbacks instead (on its own
//    callback queue and thread, so they are not delayed by the stack's worker threads);
//  - the CPU share of one core of the whole process (/proc/self/stat utime + stime) over a
//    window of ~duration s that starts ~warmup s after the first odometry message;
//  - its own thread's CPU (CLOCK_THREAD_CPUTIME_ID), so that the probe's share can be told apart.
// At the end of the window it writes one JSON object to ~output and stops measuring.
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <unistd.h>

#include <nav_msgs/Odometry.h>
#include <algorithm>
#include <array>
#include <boost/make_shared.hpp>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "passive_force_control/AttitudeThrust.h"

namespace passive_force_control {

namespace {

struct ProcessTimes {
  double user_s = 0.0;
  double system_s = 0.0;
};

// Fields 14 and 15 of /proc/self/stat (utime, stime) in clock ticks; the command name (field 2)
// may contain spaces, so parse after its closing parenthesis.
bool readProcessTimes(ProcessTimes* out) {
  std::ifstream f("/proc/self/stat");
  std::string line;
  if (!std::getline(f, line)) return false;
  const auto close = line.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  // After ")": field 3 (state) is index 0; utime (14) is index 11, stime (15) index 12.
  unsigned long long utime = 0, stime = 0;
  for (int i = 0; i <= 12 && rest >> field; ++i) {
    if (i == 11) utime = std::stoull(field);
    if (i == 12) stime = std::stoull(field);
  }
  const double hz = static_cast<double>(sysconf(_SC_CLK_TCK));
  out->user_s = static_cast<double>(utime) / hz;
  out->system_s = static_cast<double>(stime) / hz;
  return true;
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::int64_t steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const auto index = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(index, v.size() - 1)];
}

}  // namespace

class ChainProbeNodelet : public nodelet::Nodelet {
 public:
  ~ChainProbeNodelet() override {
    if (spinner_) spinner_->stop();
  }

 private:
  struct Sent {
    std::uint64_t stamp_ns = 0;
    std::int64_t receipt_ns = 0;
    std::int64_t steady_ns = 0;
  };

  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param("warmup", warmup_s_, warmup_s_);
    pnh.param("duration", duration_s_, duration_s_);
    pnh.param("rate", rate_hz_, rate_hz_);
    if (!pnh.getParam("output", output_) || output_.empty()) {
      NODELET_ERROR("ChainProbe: ~output (path of the JSON result) missing: not measuring");
      return;
    }
    if (!(duration_s_ > 0.0) || !(warmup_s_ >= 0.0) || !(rate_hz_ > 0.0)) {
      NODELET_ERROR("ChainProbe: ~duration and ~rate must be > 0, ~warmup >= 0: not measuring");
      return;
    }
    use_receipt_ = !ros::Time::isSimTime();
    // Room for every sample of the window (2x margin): no allocation while measuring.
    latencies_us_.reserve(static_cast<std::size_t>(2.0 * duration_s_ * rate_hz_) + 16);
    steady_latencies_us_.reserve(latencies_us_.capacity());
    // Own queue and thread: the probe's callbacks never wait for the stack's worker threads.
    ros::NodeHandle nh(getNodeHandle());
    nh.setCallbackQueue(&queue_);
    const auto hints = ros::TransportHints().tcpNoDelay();
    odometry_sub_ = nh.subscribe("odometry", 100, &ChainProbeNodelet::onOdometry, this, hints);
    command_sub_ =
        nh.subscribe("command/attitude_thrust", 100, &ChainProbeNodelet::onCommand, this, hints);
    spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
    spinner_->start();
    NODELET_DEBUG("ChainProbe: %s -> %s, warm-up %.1f s, window %.1f s, %s latency, -> %s",
                  odometry_sub_.getTopic().c_str(), command_sub_.getTopic().c_str(), warmup_s_,
                  duration_s_, use_receipt_ ? "receipt-time" : "steady-clock", output_.c_str());
  }

  void onOdometry(const ros::MessageEvent<const nav_msgs::Odometry>& event) {
    const std::int64_t now = steadyNs();
    std::lock_guard<std::mutex> lock(mutex_);
    if (done_) return;
    Sent& s = sent_[next_ % sent_.size()];
    ++next_;
    s.stamp_ns = event.getMessage()->header.stamp.toNSec();
    s.receipt_ns = static_cast<std::int64_t>(event.getReceiptTime().toNSec());
    s.steady_ns = now;
    if (first_steady_ns_ == 0) first_steady_ns_ = now;
    if (!measuring_ && now - first_steady_ns_ >= static_cast<std::int64_t>(warmup_s_ * 1e9)) {
      measuring_ = true;
      window_start_ns_ = now;
      readProcessTimes(&start_times_);
      start_thread_cpu_s_ = threadCpuSeconds();
    }
    if (measuring_) {
      ++odometry_in_window_;
      if (now - window_start_ns_ >= static_cast<std::int64_t>(duration_s_ * 1e9)) finish(now);
    }
  }

  void onCommand(const ros::MessageEvent<const AttitudeThrust>& event) {
    const std::int64_t now = steadyNs();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!measuring_ || done_) return;
    ++commands_in_window_;
    const std::uint64_t stamp = event.getMessage()->header.stamp.toNSec();
    const std::int64_t receipt = static_cast<std::int64_t>(event.getReceiptTime().toNSec());
    for (std::size_t k = 1; k <= std::min<std::size_t>(next_, sent_.size()); ++k) {
      const Sent& s = sent_[(next_ - k) % sent_.size()];
      if (s.stamp_ns != stamp) continue;
      if (latencies_us_.size() < latencies_us_.capacity()) {
        latencies_us_.push_back(1e-3 * static_cast<double>(receipt - s.receipt_ns));
        steady_latencies_us_.push_back(1e-3 * static_cast<double>(now - s.steady_ns));
      }
      return;
    }
    ++unmatched_commands_;  // a failsafe command (own stamp) or an odometry older than the ring
  }

  void finish(std::int64_t now) {
    done_ = true;
    ProcessTimes end_times;
    readProcessTimes(&end_times);
    const double thread_cpu = threadCpuSeconds() - start_thread_cpu_s_;
    const double window = 1e-9 * static_cast<double>(now - window_start_ns_);
    const double user = end_times.user_s - start_times_.user_s;
    const double system = end_times.system_s - start_times_.system_s;
    const std::vector<double>& chain = use_receipt_ ? latencies_us_ : steady_latencies_us_;
    std::ofstream out(output_);
    char buffer[2048];
    std::snprintf(
        buffer, sizeof(buffer),
        "{\n  \"cpu_percent_one_core\": %.3f,\n  \"cpu_user_percent_one_core\": %.3f,\n"
        "  \"cpu_system_percent_one_core\": %.3f,\n  \"probe_thread_cpu_percent_one_core\": "
        "%.3f,\n  \"chain_latency_p50_us\": %.1f,\n  \"chain_latency_p99_us\": %.1f,\n"
        "  \"chain_latency_max_us\": %.1f,\n  \"chain_latency_clock\": \"%s\",\n"
        "  \"steady_latency_p50_us\": %.1f,\n  \"steady_latency_p99_us\": %.1f,\n"
        "  \"steady_latency_max_us\": %.1f,\n  \"window_s\": %.3f,\n  \"samples\": %zu,\n"
        "  \"odometry_messages\": %llu,\n  \"commands\": %llu,\n  \"unmatched_commands\": "
        "%llu\n}\n",
        100.0 * (user + system) / window, 100.0 * user / window, 100.0 * system / window,
        100.0 * thread_cpu / window, percentile(chain, 0.5), percentile(chain, 0.99),
        chain.empty() ? -1.0 : *std::max_element(chain.begin(), chain.end()),
        use_receipt_ ? "receipt" : "steady", percentile(steady_latencies_us_, 0.5),
        percentile(steady_latencies_us_, 0.99),
        steady_latencies_us_.empty()
            ? -1.0
            : *std::max_element(steady_latencies_us_.begin(), steady_latencies_us_.end()),
        window, chain.size(), static_cast<unsigned long long>(odometry_in_window_),
        static_cast<unsigned long long>(commands_in_window_),
        static_cast<unsigned long long>(unmatched_commands_));
    out << buffer;
    out.close();
    NODELET_INFO("ChainProbe: wrote %s (%zu samples over %.1f s)", output_.c_str(), chain.size(),
                 window);
  }

  double warmup_s_ = 5.0;
  double duration_s_ = 25.0;
  double rate_hz_ = 100.0;
  std::string output_;
  bool use_receipt_ = true;

  ros::CallbackQueue queue_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  ros::Subscriber odometry_sub_;
  ros::Subscriber command_sub_;

  std::mutex mutex_;
  std::array<Sent, 256> sent_{};
  std::size_t next_ = 0;
  std::int64_t first_steady_ns_ = 0;
  std::int64_t window_start_ns_ = 0;
  bool measuring_ = false;
  bool done_ = false;
  ProcessTimes start_times_;
  double start_thread_cpu_s_ = 0.0;
  std::vector<double> latencies_us_;
  std::vector<double> steady_latencies_us_;
  std::uint64_t odometry_in_window_ = 0;
  std::uint64_t commands_in_window_ = 0;
  std::uint64_t unmatched_commands_ = 0;
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::ChainProbeNodelet, nodelet::Nodelet)
