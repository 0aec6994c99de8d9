<?xml version="1.0" encoding="UTF-8" ?>
<!--
  STAP's default DDS transport: shared memory plus UDP on 127.0.0.1 only, unicast discovery, no multicast.
  Every participant the STAP runtime creates uses the profile "stap_loopback" unless the user names another
  (STAP_DDS_PROFILES_FILE + STAP_DDS_PROFILE). UDP stays beside shared memory so that clients written with other
  DDS vendors (which cannot use Fast DDS's shared memory) can still talk to the graph on this host.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- Participants of one process (the container's components, a test's clients) talk through shared memory too.
       Fast DDS 2.9.1's intraprocess shortcut can leave a reader that matched a writer of its own process while the
       process was busy without any data from it, resends included (a reply reader of a new client got nothing for
       10 s in about 4 runs of 10 under load; none of 8 with the shortcut off, test_service). -->
  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>stap_shm</transport_id>
      <type>SHM</type>
      <!-- Room for large service payloads: a 1 MiB request crosses in one message (median round trip 0.35 ms
           against 3 ms with a 4 MiB segment, bench_service_round_trip). Memory is only committed when used. -->
      <segment_size>16777216</segment_size>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>stap_udp_loopback</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
      <!-- An initial peer without a port stands for this many participant ids on the host (default 4). -->
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="stap_loopback">
    <rtps>
      <builtin>
        <discovery_config>
          <!-- A crashed (even SIGKILLed) component leaves the graph within 3 s: three announcements missed. Its
               service clients then end their calls UNAVAILABLE instead of waiting for the call timeout. -->
          <leaseDuration><sec>3</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
        <!-- A non-empty metatraffic unicast list is what removes the default multicast locator. -->
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
      <userTransports>
        <transport_id>stap_shm</transport_id>
        <transport_id>stap_udp_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
  <!-- The same without shared memory, for processes a supervisor restarts after a crash (launch_scripts/supervise.sh
       chooses it when no profile is named). Fast DDS 2.9.1's shared-memory port outlives a SIGKILLed owner, and a
       restart that gets the same participant id reopens it; the fixes that detect a dead owner left mid-message
       came in later 2.9.x releases, so with 2.9.1 the new process can stay deaf to writers that still use the old
       port, and a call then waits for its whole timeout. UDP on 127.0.0.1 has no state that outlives a process. -->
  <participant profile_name="stap_loopback_restartable">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>3</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
      <userTransports>
        <transport_id>stap_udp_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
