<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10.2 kept on loopback: every test, demo and benchmark on a shared machine uses
     this file (CYCLONEDDS_URI=file://<repo>/config/cyclonedds-loopback.xml). A robot uses a file
     of its own naming its radio's interface (docs/dds.md). Each element below is needed:
     - NetworkInterface 127.0.0.1: otherwise Cyclone picks the first multicast-capable interface;
     - AllowMulticast false: loopback has no multicast, so discovery goes unicast to the Peer;
     - ParticipantIndex auto + MaxAutoParticipantIndex: unicast discovery probes one port per
       index, so every participant on the host needs its own; 0.10.2 fails to create the
       participant one short of the limit, so keep it well above the most participants that can
       run at once (N agents + simulator + tools, several test programs in parallel);
     - Peer 127.0.0.1: where unicast discovery is sent. -->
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
    </Discovery>
  </Domain>
</CycloneDDS>
