#pragma once
// The [obstacles] table of the agent file (docs/processes.md): ctrl::ObstacleParams. Its keys,
// bounds and meaning are the rows of kObstacleFields (dfcov/agent/obstacle_fields.hpp); this
// reader names none of them itself.
#include "agent_file_reader.hpp"
#include "dfcov/agent/obstacle_fields.hpp"

namespace dfcov::agent::detail {

void read_obstacles(Reader& r, const toml::table* table, ctrl::ObstacleParams& out);

// The rules across keys, each reported at the key that breaks it: detection_m > safety_m,
// erase_width_m ≤ resolution_m/2, and what ctrl::validate() refuses beyond them.
void check_obstacles(Reader& r, const toml::table* table, const ctrl::ObstacleParams& params);

}  // namespace dfcov::agent::detail
