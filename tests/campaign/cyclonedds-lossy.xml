<?xml version="1.0" encoding="UTF-8"?>
<!-- config/cyclonedds-loopback.xml with Cyclone's own transmit loss switched on: every process
     that reads this file (dfsim and every dfagent, since dfsim hands its CYCLONEDDS_URI to the
     agents) drops XmitLossiness packets per thousand before they reach the socket, discovery,
     data, heartbeats and acknowledgements alike. 200 = 20 %. Reliable topics (SimClock,
     StepDone, descriptors, missions, samples, tiles) are repaired by retransmission; best-effort
     ones (AgentPose, MocapPose) are simply lost. Used by test_dds_loss (docs/faults.md). -->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <!-- A participant whose first announcement was lost is otherwise found only at the next
           one, 8 s later (the lease, 10 s, less 2 s): agents wait for the whole team before
           they move (docs/agent.md), so a lossy team announces itself every second. -->
      <SPDPInterval>1 s</SPDPInterval>
    </Discovery>
    <Internal>
      <Test>
        <XmitLossiness>200</XmitLossiness>
      </Test>
    </Internal>
  </Domain>
</CycloneDDS>
