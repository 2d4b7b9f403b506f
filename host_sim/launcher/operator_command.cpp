#include "launcher/operator_command.hpp"

#include <cctype>
#include <vector>

namespace dfcov::launcher {

namespace {

constexpr std::uint32_t kLowestRobotId = 1;
constexpr std::uint32_t kHighestRobotId = 65534;  // 65535 is EStop's every-robot target

std::vector<std::string> words_of(std::string_view line) {
  std::vector<std::string> words;
  std::string word;
  for (const char c : line) {
    if (std::isspace(static_cast<unsigned char>(c)) != 0) {
      if (!word.empty()) words.push_back(word);
      word.clear();
    } else {
      word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  if (!word.empty()) words.push_back(word);
  return words;
}

// A robot id in decimal, without sign or leading zeros; false otherwise.
bool robot_id_of(const std::string& word, std::uint16_t& id) {
  if (word.empty() || word.size() > 5 || word[0] == '0') return false;
  std::uint32_t value = 0;
  for (const char c : word) {
    if (c < '0' || c > '9') return false;
    value = value * 10 + static_cast<std::uint32_t>(c - '0');
  }
  if (value < kLowestRobotId || value > kHighestRobotId) return false;
  id = static_cast<std::uint16_t>(value);
  return true;
}

ParsedCommand refused(const std::string& why) { return {{}, why}; }

}  // namespace

ParsedCommand parse_operator_command(std::string_view line) {
  const std::vector<std::string> words = words_of(line);
  ParsedCommand parsed;
  if (words.empty()) return parsed;
  OperatorCommand& c = parsed.command;
  const std::string& verb = words[0];
  if (verb == "status" || verb == "help") {
    if (words.size() != 1) return refused("'" + verb + "' takes nothing after it");
    c.kind = verb == "status" ? OperatorCommand::Kind::status : OperatorCommand::Kind::help;
    return parsed;
  }
  if (verb != "estop" && verb != "release") return refused("'" + verb + "' is not a command");
  if (words.size() != 2) return refused("say '" + verb + " all' or '" + verb + " ID'");
  c.kind = verb == "estop" ? OperatorCommand::Kind::estop : OperatorCommand::Kind::release;
  if (words[1] == "all") {
    c.every_robot = true;
  } else if (!robot_id_of(words[1], c.robot_id)) {
    return refused("'" + words[1] + "' is not a robot id (1-65534) or 'all'");
  }
  return parsed;
}

std::string command_text(const OperatorCommand& command) {
  std::string verb;
  switch (command.kind) {
    case OperatorCommand::Kind::none:
      return "";
    case OperatorCommand::Kind::estop:
      verb = "estop";
      break;
    case OperatorCommand::Kind::release:
      verb = "release";
      break;
    case OperatorCommand::Kind::status:
      return "status";
    case OperatorCommand::Kind::help:
      return "help";
  }
  return verb + " " + (command.every_robot ? std::string("all") : std::to_string(command.robot_id));
}

}  // namespace dfcov::launcher
