<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10.2 for a team of robots on separate hosts on one Wi-Fi or Ethernet subnet
     (docs/deployment.md, "DDS between robots"). Install it as /etc/dfcov/cyclonedds.xml on every
     robot and on the operator's machine (launcher, dfmonitor, dfestop); dfagent@.service points
     CYCLONEDDS_URI at it. Edit two things per host:
     - the interface name (wlan0 here): the one on the team's subnet (`ip -brief address`);
     - on a network without multicast, the <Peers> list below instead of multicast discovery.
     Compare config/cyclonedds-loopback.xml (one host, loopback only) and
     config/cyclonedds-secure.xml (the <Security> block to add on a shared network:
     docs/security.md). -->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <!-- The team's domain: every agent file's [dds] domain_id (deploy/robots/*.toml) and the domain
       option of dfmonitor, dfestop and the launcher. A participant on another domain does not
       use this section at all. -->
  <Domain Id="10">
    <General>
      <Interfaces>
        <!-- EDIT: the robot's interface on the team's subnet (wlan0, eth0, enp1s0, ...). Named, so
             Cyclone does not pick the first multicast-capable interface (a docker bridge, say). -->
        <NetworkInterface name="wlan0"/>
      </Interfaces>
      <!-- Multicast only for participant discovery (SPDP); all data goes unicast. Wi-Fi sends
           multicast at the lowest rate and never repeats it, so data over multicast would be slow
           and lossy; one announcement a second is cheap. -->
      <AllowMulticast>spdp</AllowMulticast>
      <!-- No datagram larger than one Ethernet/Wi-Fi frame (1500 B MTU less IP and UDP headers):
           the default, 14720 B, is IP-fragmented, and on Wi-Fi losing one fragment loses the
           whole datagram (and its fragments fill the receiver's reassembly buffer). Samples
           larger than FragmentSize (tiles, missions) are split by DDS and repaired per fragment. -->
      <MaxMessageSize>1456 B</MaxMessageSize>
      <FragmentSize>1344 B</FragmentSize>
    </General>
    <Discovery>
      <!-- Every second, not every 8 s: a participant whose first announcement is lost is found
           only at its next one, and every agent waits until it has heard its whole team before it
           moves (docs/agent.md, "Waiting for the team"; tests/campaign/cyclonedds-lossy.xml). -->
      <SPDPInterval>1 s</SPDPInterval>
      <!-- Without multicast (a network that blocks it, or robots on routed subnets): set
           <AllowMulticast>false</AllowMulticast> above and list every host of the team, robots
           and operator's machine alike (the same list on every host). ParticipantIndex auto gives
           each participant on a host its own port, which unicast discovery probes; keep the limit
           above the participants a host runs at once (one per dfagent or tool).
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="192.168.10.11"/>
        <Peer address="192.168.10.12"/>
        <Peer address="192.168.10.2"/>
      </Peers>
      -->
    </Discovery>
    <!-- To see what Cyclone chose (interface, addresses, every discovered participant):
    <Tracing>
      <Verbosity>config</Verbosity>
      <OutputFile>/tmp/cyclonedds-${CYCLONEDDS_PID}.log</OutputFile>
    </Tracing>
    -->
  </Domain>
</CycloneDDS>
