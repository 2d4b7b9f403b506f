#pragma once
// An agent's `sensor` table (merged key by key over [defaults].sensor): its proximity sensor.
#include "scenario/diagnostics.hpp"
#include "scenario/origin.hpp"
#include "scenario/table_view.hpp"
#include "world/proximity_sensor.hpp"

namespace dfcov::sim::scenario_read {

struct SensorRead {
  SensorSpec spec{};    // the defaults where a key is absent or wrong
  FieldOrigins origins; // keyed by the table's key names ("range_m")
  bool ok = true;
};

// Each value on its own range; the rules that tie the sensor to the obstacle radii, the
// agent's speed and the period are obstacle_checks.hpp's.
SensorRead read_sensor(const TableView& sensor, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
