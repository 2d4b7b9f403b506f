#pragma once
// The robots dflaunch has heard (AgentStatus): per robot the mission it runs and when it was
// last heard, the highest mission id any robot reported that could be a robot's
// (mission_id_choice.hpp), and the one-line report. Pure C++: the caller hands in the samples
// and the time (steady seconds), so it is tested without DDS.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dfcov::launcher {

class RobotRoster {
 public:
  // A robot not heard for longer is left out of the report (AgentStatus's deadline is 1 s).
  static constexpr double kSilentAfter_s = 3.0;

  // One AgentStatus: robot `agent_id` runs `mission_id` (0: none yet), `estopped` its e-stop
  // fault bit. now_s: steady seconds; wall_now_s: the robots' time base, to judge whether the
  // id can be a robot's. Returns a warning line when the id is not counted (too far ahead),
  // else empty.
  std::string heard(std::uint16_t agent_id, std::uint32_t mission_id, double now_s, double wall_now_s,
                    bool estopped = false);

  // The highest plausible mission id any robot has reported, ever (robots that fell silent
  // included: their id may still be in some robot's memory).
  std::optional<std::uint32_t> highest_reported() const { return highest_; }

  // "3 robots heard: 1 runs 1234, 2 runs 1234 (e-stopped), 5 runs none" over those heard
  // within kSilentAfter_s of now_s; "no robot heard" when there is none.
  std::string report(double now_s) const;

  // The robots heard within kSilentAfter_s of now_s, by id: the team an e-stop of every robot
  // waits for.
  std::vector<std::uint16_t> live(double now_s) const;

 private:
  struct Robot {
    std::uint32_t mission_id = 0;
    double last_heard_s = 0.0;
    bool estopped = false;
  };
  std::map<std::uint16_t, Robot> robots_;
  std::optional<std::uint32_t> highest_;
};

}  // namespace dfcov::launcher
