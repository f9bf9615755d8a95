<?xml version="1.0" encoding="UTF-8"?>
<!-- DELTA default Cyclone DDS configuration: loopback only.
     Every binary, test and tool of the project uses this unless a configuration is passed
     explicitly (delta ... dds-config FILE, or DELTA_DDS_CONFIG=FILE).
     - interface lo, multicast off, unicast peer 127.0.0.1: nothing leaves the machine;
     - ParticipantIndex auto: with the 0.10 default (none) unicast-only discovery silently fails;
     - MaxAutoParticipantIndex 60: the default (9) makes the 11th process on a host fail. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
