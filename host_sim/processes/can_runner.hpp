#pragma once
// Where dfsim finds its vcan interfaces. Process mode needs one per robot; where this kernel
// has no CAN (or nobody made the interfaces), dfsim runs itself again under
// scripts/run-with-vcan.sh, which provides them natively or inside user-mode Linux.
#include <string>
#include <vector>

namespace dfcov::sim {

// The interface prefix (DFCOV_VCAN_PREFIX) when we already run under the vcan runner; empty
// otherwise.
std::string vcan_prefix_from_environment();
// True when a CAN socket can be made here (false: EAFNOSUPPORT, no CAN in this kernel).
bool kernel_has_can();

// Replaces this process by `runner_script /proc/self/exe args...` with DFCOV_VCAN_COUNT =
// interfaces. Returns only on failure, with what failed.
std::string reexec_under_vcan_runner(const std::string& runner_script, int interfaces,
                                     const std::vector<std::string>& args);

}  // namespace dfcov::sim
