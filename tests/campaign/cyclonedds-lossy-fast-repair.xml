<?xml version="1.0" encoding="UTF-8"?>
<!-- cyclonedds-lossy.xml (20 % transmit loss) with fast repair of reliable samples: every process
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
      <!-- Repair in milliseconds, not a tenth of a second: a lost reliable sample is only noticed
           at the writer's next heartbeat (default 100 ms, scheduled no sooner than 20 ms) and
           asked for after NackDelay (default 100 ms). Lockstep waits for the repair of every lost
           SimClock and StepDone, so with the defaults a step takes about 0.24 s instead of 11 ms.
           A team on a lossy radio would shorten these the same way. -->
      <HeartbeatInterval min="5 ms" minsched="5 ms">10 ms</HeartbeatInterval>
      <NackDelay>5 ms</NackDelay>
      <Test>
        <XmitLossiness>200</XmitLossiness>
      </Test>
    </Internal>
  </Domain>
</CycloneDDS>
