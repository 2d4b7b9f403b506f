#include "dfcov/monitor/frame_format.hpp"

#include <cmath>
#include <limits>

#include "dfcov/monitor/fields.hpp"
#include "dfcov/monitor/names.hpp"
#include "dfcov/monitor/silence.hpp"

namespace dfcov::monitor {

namespace {

constexpr double kNotKnown = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

// Column widths; the names in column_line() use the same.
constexpr int kId = 5;
constexpr int kState = 6;
constexpr int kMode = 8;
constexpr int kPosition = 9;
constexpr int kTheta = 9;
constexpr int kSpeed = 9;
constexpr int kXi = 12;  // %.5g at its widest: -1.2346e+308
constexpr int kAge = 7;
constexpr int kCount = 10;  // every 32-bit count
constexpr int kBad = 4;
constexpr int kClock = 9;  // ms, 3 decimals

// The clock's error bound in ms; "unsync" for a clock the kernel does not call synchronised.
std::string clock_field(std::uint32_t error_us) {
  if (error_us == kClockErrorUnknown) return right_field("unsync", kClock);
  return number_field(1e-3 * static_cast<double>(error_us), kClock, 3);
}

}  // namespace

std::string header_line(const RobotTable& table, const FrameContext& context) {
  std::size_t silent = 0;
  for (const RobotRow& row : table.rows()) silent += is_silent(row, context.now_s, context.silent_after_s) ? 1 : 0;
  std::string text = "dfmonitor domain " + std::to_string(context.domain_id) + ": " +
                     std::to_string(table.rows().size()) + " robots, " + std::to_string(silent) + " silent";
  if (table.overflow_samples() > 0) {
    text += ", table full (" + std::to_string(table.capacity()) + " robots): " +
            std::to_string(table.overflow_samples()) + " samples of other robots not shown";
  }
  if (context.samples_dropped > 0) text += ", " + std::to_string(context.samples_dropped) + " samples dropped";
  return text;
}

std::string column_line() {
  return right_field("id", kId) + text_field("state", kState) + text_field("mode", kMode) +
         right_field("x_m", kPosition) + right_field("y_m", kPosition) + right_field("theta_deg", kTheta) +
         right_field("speed_mps", kSpeed) + right_field("xi", kXi) + right_field("age_s", kAge) +
         right_field("overruns", kCount) + right_field("worst_us", kCount) + right_field("rejected", kCount) +
         right_field("bad", kBad) + right_field("mission", kCount) + right_field("clock_ms", kClock) +
         " faults drives";
}

std::string robot_line(const RobotRow& row, const FrameContext& context) {
  const bool silent = is_silent(row, context.now_s, context.silent_after_s);
  const PoseSample* pose = row.has_pose ? &row.pose : nullptr;
  const StatusSample* status = row.has_status ? &row.status : nullptr;
  std::string mode = "-";
  if (pose != nullptr) {
    mode = mode_name(pose->mode);
  } else if (status != nullptr) {
    mode = mode_name(status->mode);
  }
  std::string text = count_field(row.agent_id, kId) + text_field(silent ? "SILENT" : "live", kState) +
                     text_field(mode, kMode);
  text += number_field(pose != nullptr ? pose->x_m : kNotKnown, kPosition, 2);
  text += number_field(pose != nullptr ? pose->y_m : kNotKnown, kPosition, 2);
  text += number_field(pose != nullptr ? pose->theta_rad * kDegPerRad : kNotKnown, kTheta, 1);
  text += number_field(row.speed_mps, kSpeed, 2);
  text += general_field(status != nullptr ? status->local_error : kNotKnown, kXi, 5);
  text += number_field(age_s(row, context.now_s), kAge, 2);
  if (status != nullptr) {
    text += count_field(status->loop_overruns, kCount) + count_field(status->worst_cycle_us, kCount) +
            count_field(status->rejected_samples, kCount);
  } else {
    text += right_field("-", kCount) + right_field("-", kCount) + right_field("-", kCount);
  }
  text += count_field(row.bad_samples, kBad);
  if (status != nullptr) {
    text += count_field(status->mission_id, kCount) + clock_field(status->clock_error_us);
  } else {
    text += right_field("-", kCount) + right_field("-", kClock);
  }
  text += " " + (status != nullptr ? fault_names(status->faults) : std::string("-"));
  text += " " + (status != nullptr ? drives_text(*status) : std::string("-"));
  return text;
}

std::vector<std::string> frame_lines(const RobotTable& table, const FrameContext& context) {
  std::vector<std::string> lines;
  lines.reserve(table.rows().size() + 2);
  lines.push_back(header_line(table, context));
  lines.push_back(column_line());
  for (const RobotRow& row : table.rows()) lines.push_back(robot_line(row, context));
  return lines;
}

}  // namespace dfcov::monitor
