#include "dfcov/dds/topics.hpp"

namespace dfcov::dds {

const char* topic_name(Topic topic) {
  switch (topic) {
    case Topic::agent_pose: return "dfcov/AgentPose";
    case Topic::agent_descriptor: return "dfcov/AgentDescriptor";
    case Topic::agent_status: return "dfcov/AgentStatus";
    case Topic::coverage_sample: return "dfcov/CoverageSample";
    case Topic::coverage_tile: return "dfcov/CoverageTile";
    case Topic::waypoint_claim: return "dfcov/WaypointClaim";
    case Topic::step_done: return "dfcov/StepDone";
    case Topic::mission: return "dfcov/Mission";
    case Topic::density_tile: return "dfcov/DensityTile";
    case Topic::sim_clock: return "dfcov/SimClock";
    case Topic::mocap_pose: return "dfcov/MocapPose";
    case Topic::proximity_scan: return "dfcov/ProximityScan";
    case Topic::connectivity_state: return "dfcov/ConnectivityState";
    case Topic::estop: return "dfcov/EStop";
  }
  return "dfcov/unknown";
}

}  // namespace dfcov::dds
