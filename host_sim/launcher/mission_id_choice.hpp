#pragma once
// How dflaunch numbers a mission (docs/launcher.md, idl/dfcov.idl above `struct Mission`).
// A robot takes only a higher id than the one it runs and none more than kMissionIdLeadS ahead
// of its clock, whose time base is CLOCK_REALTIME from kEpochUnixS. So the launcher numbers a
// mission by its issue second, but never at or below an id already seen (its own, or one a
// robot reports running in AgentStatus): ids then grow across launcher restarts and clock steps.
// A pure function, so the rule is tested without DDS or a clock.
#include <cstdint>
#include <optional>
#include <string>

namespace dfcov::launcher {

// The launcher refuses an id this far or farther ahead of its clock: robots refuse one more than
// kMissionIdLeadS ahead, and 5 s are left for the clocks' disagreement and the way over DDS.
double refuse_lead_s();

struct MissionIdChoice {
  bool ok = false;
  std::uint32_t id = 0;  // the id to publish (ok), or the one that would be too far ahead
  std::string refusal;   // why not (when !ok), one line
};

// now_s: the launcher's clock on the robots' time base (seconds since kEpochUnixS).
// highest_seen: the highest id seen so far, issued or reported (none yet: nullopt).
// id = max(floor(now_s), highest_seen + 1); refused when more than refuse_lead_s() ahead of
// now_s, when now_s is before the epoch or beyond what an id can hold, or when no id is left.
MissionIdChoice choose_mission_id(double now_s, std::optional<std::uint32_t> highest_seen);

// Whether an id a robot reports can be a robot's: one it took was at most kMissionIdLeadS ahead
// of its clock then, so, with the clocks agreeing, it is at most that far ahead of now_s. An id
// beyond (forged, or a robot whose clock is far ahead) is not counted in highest_seen: otherwise
// one such status would stop the launcher from ever publishing again.
bool plausible_reported_id(std::uint32_t id, double now_s);

}  // namespace dfcov::launcher
