#include "drives/drive_fault.hpp"

namespace dfcov::sim {

const char* fault_name(DriveFault fault) {
  switch (fault) {
    case DriveFault::none: return "none";
    case DriveFault::silent: return "silent";
    case DriveFault::error: return "error";
    case DriveFault::corrupt_frames: return "corrupt_frames";
    case DriveFault::flood: return "flood";
  }
  return "unknown fault";
}

}  // namespace dfcov::sim
