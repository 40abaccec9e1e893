#include <mujoco/mujoco.h>

#include <atomic>
#include <cstdio>
#include <mutex>

#include "passive_force_control/sim/mujoco_world.h"

namespace passive_force_control::sim {
namespace {

std::atomic<std::uint64_t> g_warnings{0};

// MuJoCo's default error handler prints "Press Enter to exit" and waits on stdin; its errors
// become exceptions instead (MuJoCo's C code is built with unwind tables on this platform).
void throwMujocoError(const char* message) {
  throw MujocoError(std::string("MuJoCo error: ") + (message ? message : "(no message)"));
}

// Warnings (bad qacc -> MuJoCo resets the data, too many contacts, ...) are rate-limited to
// stderr; each world also counts those of its own mjData.
void printMujocoWarning(const char* message) {
  const std::uint64_t n = ++g_warnings;
  if (n <= 20 || (n & (n - 1)) == 0) {
    std::fprintf(stderr, "[pfc_sim] MuJoCo warning #%llu: %s\n", static_cast<unsigned long long>(n),
                 message ? message : "");
  }
}

}  // namespace

void installMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = &throwMujocoError;
    mju_user_warning = &printMujocoWarning;
  });
}

}  // namespace passive_force_control::sim
