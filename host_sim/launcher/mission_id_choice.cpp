#include "launcher/mission_id_choice.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "dfcov/common/time_base.hpp"

namespace dfcov::launcher {

namespace {

constexpr double kClockAndTransitMargin_s = 5.0;
constexpr double kLargestId = static_cast<double>(std::numeric_limits<std::uint32_t>::max());

std::string seconds_text(double s) {
  char text[48];
  (void)std::snprintf(text, sizeof text, "%.1f", s);
  return text;
}

}  // namespace

double refuse_lead_s() { return kMissionIdLeadS - kClockAndTransitMargin_s; }

MissionIdChoice choose_mission_id(double now_s, std::optional<std::uint32_t> highest_seen) {
  MissionIdChoice choice;
  if (!std::isfinite(now_s) || now_s < 1.0 || now_s >= kLargestId) {
    choice.refusal =
        "the clock (" + seconds_text(now_s) + " s since 2026-01-01) cannot number a mission: set the system clock";
    return choice;
  }
  const auto now_id = static_cast<std::uint32_t>(std::floor(now_s));
  if (highest_seen && *highest_seen == std::numeric_limits<std::uint32_t>::max()) {
    choice.id = *highest_seen;
    choice.refusal = "mission id " + std::to_string(*highest_seen) + " has been seen: no higher id is left";
    return choice;
  }
  choice.id = highest_seen && *highest_seen >= now_id ? *highest_seen + 1U : now_id;
  const double lead_s = static_cast<double>(choice.id) - now_s;
  if (lead_s > refuse_lead_s()) {
    choice.refusal = "mission id " + std::to_string(choice.id) + " would be " + seconds_text(lead_s) +
                     " s ahead of this clock (more than " + seconds_text(refuse_lead_s()) +
                     " s): robots would refuse it. A robot or an earlier launcher runs id " +
                     std::to_string(highest_seen.value_or(0)) +
                     "; check this host's clock, or wait until it has caught up";
    return choice;
  }
  choice.ok = true;
  return choice;
}

bool plausible_reported_id(std::uint32_t id, double now_s) {
  // The robots' own test (common/time_base.hpp), at this clock: a robot's clock only grows.
  return mission_id_within_lead(id, now_s);
}

}  // namespace dfcov::launcher
