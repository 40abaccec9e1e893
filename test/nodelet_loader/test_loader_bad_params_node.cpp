// rostest node of nodelet_loader_bad_params.test: runs pfc_nodelet_loader against a real manager
// with a bad ~watch_period each time; it must exit with status 2 and a message naming the
// parameter and its range, and load nothing. The boundary 5 s is taken (the nodelet is loaded).
#include <gtest/gtest.h>
#include <nodelet/NodeletList.h>
#include <ros/ros.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

namespace {

const char* const kManager = "/loader_params_manager";
const char* const kType = "passive_force_control/VehicleMarkers";
constexpr double kExitTimeout = 20.0;  // s wall; only bounds how long a failure takes

/// A running pfc_nodelet_loader, node /`name`, with its stdout and stderr in one pipe.
class Loader {
 public:
  explicit Loader(const std::string& name) {
    int fds[2];
    if (::pipe(fds) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], STDOUT_FILENO);
      ::dup2(fds[1], STDERR_FILENO);
      ::close(fds[0]);
      ::close(fds[1]);
      const std::string remap = "__name:=" + name;
      ::execl(PFC_NODELET_LOADER, PFC_NODELET_LOADER, kType, kManager, remap.c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    out_ = fds[0];
  }
  ~Loader() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
    if (out_ >= 0) ::close(out_);
  }
  bool started() const { return pid_ > 0 && out_ >= 0; }
  bool running() const { return pid_ > 0 && !exited_; }
  void interrupt() const { ::kill(pid_, SIGINT); }

  /// Waits for the exit; false if it is still running after kExitTimeout.
  bool waitForExit() {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(kExitTimeout);
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exited_ = true;
        exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        readOutput();
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  int exitStatus() const { return exit_status_; }
  const std::string& output() const { return output_; }

 private:
  void readOutput() {
    char buffer[4096];
    ssize_t n;
    while ((n = ::read(out_, buffer, sizeof(buffer))) > 0) output_.append(buffer, n);
  }

  pid_t pid_ = -1;
  int out_ = -1;
  bool exited_ = false;
  int exit_status_ = -1;
  std::string output_;
};

std::vector<std::string> loadedNodelets() {
  nodelet::NodeletList list;
  EXPECT_TRUE(ros::service::call(std::string(kManager) + "/list", list));
  return list.response.nodelets;
}

bool waitFor(const std::function<bool()>& done) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(kExitTimeout);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return done();
}

/// Runs the loader as /`name` with ~watch_period `value` and checks the refusal.
template <class T>
void expectRefused(const std::string& name, const T& value, const std::string& what) {
  ros::param::set("/" + name + "/watch_period", value);
  Loader loader(name);
  ASSERT_TRUE(loader.started()) << what;
  ASSERT_TRUE(loader.waitForExit()) << what << ": accepted, still running";
  EXPECT_EQ(loader.exitStatus(), 2) << what << ": " << loader.output();
  EXPECT_NE(loader.output().find("/" + name + ": ~watch_period must be"), std::string::npos)
      << what << ": " << loader.output();
  EXPECT_NE(loader.output().find("(0, 5]"), std::string::npos) << what << ": " << loader.output();
  EXPECT_EQ(loader.output().find("Loading nodelet"), std::string::npos)
      << what << ": " << loader.output();
  EXPECT_TRUE(loadedNodelets().empty()) << what << ": something was loaded";
}

}  // namespace

TEST(NodeletLoaderParams, WatchPeriodOutsideZeroToFiveSecondsIsRefused) {
  ASSERT_TRUE(ros::service::waitForService(std::string(kManager) + "/list", 20000));
  ASSERT_TRUE(loadedNodelets().empty());
  expectRefused("bad_watch_zero", 0.0, "0.0");
  expectRefused("bad_watch_negative", -1, "-1");  // an int: read as a number
  expectRefused("bad_watch_six", 6, "6");
  expectRefused("bad_watch_over", 5.001, "5.001");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ros::param::set("/nan_check", nan);
  double stored = 0.0;
  ASSERT_TRUE(ros::param::get("/nan_check", stored));
  EXPECT_TRUE(std::isnan(stored)) << "NaN did not survive the parameter server: " << stored;
  expectRefused("bad_watch_nan", nan, "NaN");
  // Not numbers: refused, not replaced by the default.
  expectRefused("bad_watch_string", std::string("fast"), "a string");
  expectRefused("bad_watch_bool", true, "a bool");
}

TEST(NodeletLoaderParams, WatchPeriodAtTheBoundaryLoadsTheNodelet) {
  ASSERT_TRUE(ros::service::waitForService(std::string(kManager) + "/list", 20000));
  ros::param::set("/good_watch/watch_period", 5.0);
  ros::param::set("/good_watch/mav_name", std::string("firefly_good"));
  Loader loader("good_watch");
  ASSERT_TRUE(loader.started());
  const auto loaded = [] {
    const std::vector<std::string> l = loadedNodelets();
    return std::find(l.begin(), l.end(), "/good_watch") != l.end();
  };
  EXPECT_TRUE(waitFor(loaded)) << "the loader with ~watch_period 5 s did not load its nodelet";
  loader.interrupt();  // SIGINT: it unloads and exits 0
  ASSERT_TRUE(loader.waitForExit()) << loader.output();
  EXPECT_EQ(loader.exitStatus(), 0) << loader.output();
  EXPECT_TRUE(waitFor([&] { return !loaded(); })) << "not unloaded at SIGINT";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_loader_bad_params");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
