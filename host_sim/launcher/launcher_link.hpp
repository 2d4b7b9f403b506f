#pragma once
// dflaunch's side of DDS: a DdsLink that writes Mission, DensityTile and the operator's EStop
// (reliable, transient-local: a robot that joins while this link lives still gets them) and
// reads AgentStatus. Nothing agent-keyed is written, so the launcher takes agent id 0 like dfsim's
// world (WorldLink); the link reads AgentStatus in every robot's partition (docs/dds.md).
// Under DDS Security the "launcher" identity may write exactly these topics (docs/security.md).
#include <cstdint>
#include <memory>
#include <string>

#include "dfcov/dds/dds_link.hpp"
#include "processes/mission_message.hpp"

namespace dfcov::launcher {

class LauncherLink {
 public:
  LauncherLink();
  ~LauncherLink();

  // Empty on success, else what failed (with Cyclone's return code).
  std::string start(std::uint32_t domain_id);
  void stop();

  // The tiles, then the Mission, each waited for until written (wall clock, bounded). Empty on
  // success, else what was not written.
  std::string publish(const sim::MissionMessages& messages);

  // One EStop (as dfestop sends it), waited for until written. Empty on success, else why not.
  std::string publish(const dfcov_msg_EStop& stop);

  // The oldest AgentStatus heard; false when none is waiting.
  bool take_status(dfcov_msg_AgentStatus& status) { return link_->take(status); }
  // Sleeps until an AgentStatus has been delivered or timeout_s passed.
  void wait_for_status(double timeout_s);

 private:
  std::unique_ptr<dds::DdsLink> link_;  // ~0.5 MB of mailboxes: on the heap
};

}  // namespace dfcov::launcher
