<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Eclipse Cyclone DDS (0.10) as a client of a STAP graph on this host: loopback only, no multicast, unicast
  discovery to 127.0.0.1. Use it through CYCLONEDDS_URI=file://<this file>. Cyclone's own defaults pick a real
  interface and multicast out of it; never run it with them outside a private network namespace.

  Participant indices share the port space of Fast DDS's participant ids (7400 + 250 d + 10 + 2 i), so Cyclone
  finds the graph's participants and they find it within the 32 ids the STAP loopback profile probes.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <!-- A client that exits leaves the graph within 2 s even when its goodbye is not processed. -->
      <LeaseDuration>2s</LeaseDuration>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
