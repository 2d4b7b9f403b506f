#pragma once
// Why a message from the team was or was not used, and a count per reason.
#include <array>
#include <cstddef>
#include <cstdint>

namespace dfcov::agent {

enum class Verdict : std::uint8_t {
  accepted = 0,
  not_finite,     // NaN or infinity in any number
  own_id,         // claims to come from this agent
  unknown_id,     // a pose/sample/tile/claim from an agent whose descriptor has not arrived
  stale,          // not newer than the last one from that id (duplicate or out of order)
  future,         // stamped more than one period after now
  too_old,        // stamped more than neighbour_timeout_s before now
  bad_params,     // ADF or limits the controller rejects, or a malformed field
  table_full,     // a new neighbour beyond the table's capacity
  out_of_range,   // sender farther than R_com: dropped, not an error
  not_ours,       // sensor data about another agent (the link filters it: a second line of defence)
};
inline constexpr std::size_t kVerdictCount = 11;

const char* verdict_name(Verdict verdict);

// out_of_range is a normal drop (the radio would not have carried it); every other verdict but
// accepted is a rejection, summed into AgentStatus.rejected_samples.
class VerdictCounters {
 public:
  void count(Verdict verdict) { ++counts_[static_cast<std::size_t>(verdict)]; }
  std::uint32_t of(Verdict verdict) const { return counts_[static_cast<std::size_t>(verdict)]; }
  std::uint32_t rejected() const;
  void clear() { counts_ = {}; }

 private:
  std::array<std::uint32_t, kVerdictCount> counts_{};
};

}  // namespace dfcov::agent
