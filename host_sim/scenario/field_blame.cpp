#include "scenario/field_blame.hpp"

namespace dfcov::sim::scenario_read {

void report_field(const Origin& origin, std::string_view rule, Status status, Diagnostics& diag) {
  std::string message = origin.path + ": ";
  if (status == Status::not_finite) {
    message += "must be a finite number";
  } else {
    message += std::string(rule);
  }
  message += ", got " + origin.value_text;
  if (origin.omitted) message += " (the default)";
  diag.error(origin.place, message);
}

}  // namespace dfcov::sim::scenario_read
