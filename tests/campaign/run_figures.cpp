#include "run_figures.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

namespace dfcov::campaign {

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

// The member `key` of an object, or an empty object when there is none (null, missing).
const nlohmann::json& member(const nlohmann::json& j, const char* key) {
  static const nlohmann::json kNone = nlohmann::json::object();
  if (!j.is_object() || !j.contains(key)) return kNone;
  const nlohmann::json& v = j.at(key);
  return v.is_null() ? kNone : v;
}

long number_or_zero(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = member(j, key);
  return v.is_number() ? v.get<long>() : 0;
}

double number_or(const nlohmann::json& j, const char* key, double otherwise) {
  const nlohmann::json& v = member(j, key);
  return v.is_number() ? v.get<double>() : otherwise;
}

// min_pair_distance of every row of metrics.csv; "inf" (a lone agent) parses as infinity.
std::string read_metrics(const std::string& path, RunFigures& f) {
  std::ifstream in(path);
  if (!in) return "cannot read " + path;
  std::string line;
  if (!std::getline(in, line)) return path + ": empty";
  const std::vector<std::string> header = split_csv(line);
  std::size_t t_col = header.size();
  std::size_t pair_col = header.size();
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "t") t_col = i;
    if (header[i] == "min_pair_distance") pair_col = i;
  }
  if (t_col == header.size() || pair_col == header.size()) return path + ": no t or min_pair_distance column";
  f.min_pair_m = INFINITY;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split_csv(line);
    if (cells.size() <= pair_col || cells.size() <= t_col) return path + ": short row " + std::to_string(f.rows + 2);
    const double d = std::strtod(cells[pair_col].c_str(), nullptr);
    if (d < f.min_pair_m) {
      f.min_pair_m = d;
      f.min_pair_t_s = std::strtod(cells[t_col].c_str(), nullptr);
    }
    ++f.rows;
  }
  return {};
}

struct Position {
  long id;
  double x_m;
  double y_m;
};

// Closest approach over s in [0, 1] of two bodies moving from a0 to a1 and from b0 to b1.
double closest_on_chords(const Position& a0, const Position& a1, const Position& b0, const Position& b1) {
  const double dx = b0.x_m - a0.x_m;
  const double dy = b0.y_m - a0.y_m;
  const double vx = (b1.x_m - a1.x_m) - dx;
  const double vy = (b1.y_m - a1.y_m) - dy;
  const double vv = vx * vx + vy * vy;
  const double s = vv > 0.0 ? std::fmin(1.0, std::fmax(0.0, -(dx * vx + dy * vy) / vv)) : 0.0;
  return std::hypot(dx + s * vx, dy + s * vy);
}

std::string read_chords(const std::string& path, RunFigures& f) {
  std::ifstream in(path);
  if (!in) return "cannot read " + path;
  std::string line;
  if (!std::getline(in, line)) return path + ": empty";
  const std::vector<std::string> header = split_csv(line);
  if (header.size() < 4 || header[0] != "t" || header[1] != "id" || header[2] != "x" || header[3] != "y") {
    return path + ": expected t,id,x,y,...";
  }
  f.chord_min_pair_m = INFINITY;
  std::vector<Position> previous;
  std::vector<Position> current;
  std::string frame_t;
  auto close_frame = [&]() {
    if (previous.size() == current.size()) {
      for (std::size_t i = 0; i < current.size(); ++i) {
        for (std::size_t j = i + 1; j < current.size(); ++j) {
          if (previous[i].id != current[i].id || previous[j].id != current[j].id) continue;
          f.chord_min_pair_m = std::fmin(f.chord_min_pair_m, closest_on_chords(previous[i], current[i], previous[j], current[j]));
        }
      }
    }
    previous.swap(current);
    current.clear();
  };
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split_csv(line);
    if (cells.size() < 4) return path + ": short row";
    if (cells[0] != frame_t && !current.empty()) close_frame();
    frame_t = cells[0];
    current.push_back({std::atol(cells[1].c_str()), std::strtod(cells[2].c_str(), nullptr), std::strtod(cells[3].c_str(), nullptr)});
  }
  if (!current.empty()) close_frame();
  return {};
}

}  // namespace

RunFigures read_run_figures(const std::string& out_dir) {
  RunFigures f;
  std::ifstream in(out_dir + "/summary.json");
  if (!in) {
    f.error = "cannot read " + out_dir + "/summary.json";
    return f;
  }
  const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
  if (s.is_discarded() || !s.is_object()) {
    f.error = out_dir + "/summary.json: not JSON";
    return f;
  }
  f.agents = static_cast<int>(number_or_zero(s, "agents"));
  f.steps = number_or_zero(s, "steps");
  const nlohmann::json& run = member(s, "run");
  f.summary_min_pair_m = number_or(run, "min_pair_distance", INFINITY);  // null: fewer than two agents
  f.max_collisions = number_or_zero(run, "max_collisions");
  for (const auto& item : member(s, "controller_errors").items()) {
    if (item.value().is_number()) f.controller_errors += item.value().get<long>();
  }
  const nlohmann::json& ticks = member(s, "ticks");
  f.ticks = number_or_zero(ticks, "total");
  f.ticks_guarded = number_or_zero(ticks, "guarded");
  const nlohmann::json& messages = member(s, "messages");
  f.messages_sent = number_or_zero(messages, "sent");
  f.messages_lost = number_or_zero(messages, "lost");
  for (const auto& item : member(member(s, "processes"), "agents").items()) {
    const nlohmann::json& dead = member(item.value(), "dead");
    if (dead.is_boolean() && dead.get<bool>()) ++f.dead_agents;
  }
  const nlohmann::json& last = member(s, "final");
  f.final_xi_norm = number_or(last, "xi_norm", std::nan(""));
  f.final_covered_fraction = number_or(last, "covered_fraction", std::nan(""));
  f.completion_s = number_or(member(member(s, "energy"), "at_xi_norm_0_01"), "t_s", -1.0);
  f.error = read_metrics(out_dir + "/metrics.csv", f);
  if (f.error.empty()) f.error = read_chords(out_dir + "/agents.csv", f);
  return f;
}

}  // namespace dfcov::campaign
