#pragma once
// The [connectivity] table of the agent file (docs/processes.md): ctrl::ConnectivityParams.
// Its real keys, their bounds and their meaning are the rows of ctrl::kConnectivityRealFields;
// this reader names none of them itself.
#include <cstdint>

#include "agent_file_reader.hpp"
#include "dfcov/controller/connect/connectivity_params.hpp"

namespace dfcov::agent::detail {

void read_connectivity(Reader& r, const toml::table* table, ctrl::ConnectivityParams& out);

// The rules across keys, each reported at the key that breaks it: team_size when enabled, an
// agent id the estimator can use, and what ctrl::validate() refuses beyond the rows' bounds.
void check_connectivity(Reader& r, const toml::table* table, std::uint16_t agent_id,
                        const ctrl::ConnectivityParams& params);

}  // namespace dfcov::agent::detail
