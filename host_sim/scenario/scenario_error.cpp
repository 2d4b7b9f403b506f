#include "scenario/scenario.hpp"

namespace dfcov::sim {

std::string ScenarioError::to_string() const {
  // The compiler's "file:line:column: message" form, so editors and terminals can jump to it.
  std::string out = file;
  if (line > 0) {
    out += ':' + std::to_string(line);
    if (column > 0) out += ':' + std::to_string(column);
  }
  out += ": ";
  out += message;
  return out;
}

}  // namespace dfcov::sim
