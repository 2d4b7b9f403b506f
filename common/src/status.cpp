#include "dfcov/common/status.hpp"

namespace dfcov {

const char* status_name(Status status) {
  switch (status) {
    case Status::ok: return "ok";
    case Status::invalid_argument: return "invalid argument";
    case Status::not_finite: return "not finite";
    case Status::capacity_exceeded: return "capacity exceeded";
    case Status::out_of_range: return "out of range";
    case Status::not_configured: return "not configured";
    case Status::unknown_id: return "unknown id";
  }
  return "unknown status";
}

}  // namespace dfcov
