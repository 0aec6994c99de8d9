<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The graph over several hosts: UDPv4 only, unicast only (no multicast socket, no multicast announcement), on the
  interfaces named by their addresses, discovering the other hosts through the listed peers. One file serves every
  host: each host uses the addresses of the white list it has (Fast DDS skips the others), and the metatraffic
  locator 0.0.0.0 stands for exactly those, so no host announces an address it lacks.
    STAP_DDS_PROFILES_FILE=config/dds/lan.xml STAP_DDS_PROFILE=stap_lan     (and one STAP_DOMAIN_ID on all hosts)
  Step by step for your hosts:
    1. List each host's address on the network the graph uses (`ip -br addr`), e.g. 192.168.10.11 and .12.
    2. Put every one of them in <interfaceWhiteList> and in <initialPeersList> below (replace the 10.77.* ones).
       Another interface of a host (Wi-Fi, docker0, a VPN) is not listed, so nothing is sent or announced there.
    3. Open UDP ports 7400 + 250 * domain and up (discovery and data; default firewall rules often block them).
    4. Run each component with the two variables above; `stapctl list` on any host shows the whole graph.
  No shared memory: components on one host talk over UDP too. Why not a Discovery Server: it needs one more
  process that every host must reach and that is a single point of failure; the peers list needs nothing but this
  file. The addresses below are those of the three-namespace test (test/system/test_lan_hosts.sh).
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- As in loopback.xml: no intraprocess shortcut (Fast DDS 2.9.1 can leave a reader of the writer's own process
       without data). -->
  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>stap_udp_lan</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>10.77.12.1</address>
        <address>10.77.12.2</address>
        <address>10.77.13.1</address>
        <address>10.77.13.3</address>
        <address>10.77.23.2</address>
        <address>10.77.23.3</address>
      </interfaceWhiteList>
      <!-- An initial peer without a port stands for this many participant ids on that host (default 4). -->
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="stap_lan">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
        <!-- A non-empty metatraffic unicast list removes the default multicast locator; 0.0.0.0 expands to the
             white-listed addresses this host has. -->
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>0.0.0.0</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>10.77.12.1</address></udpv4></locator>
          <locator><udpv4><address>10.77.12.2</address></udpv4></locator>
          <locator><udpv4><address>10.77.13.1</address></udpv4></locator>
          <locator><udpv4><address>10.77.13.3</address></udpv4></locator>
          <locator><udpv4><address>10.77.23.2</address></udpv4></locator>
          <locator><udpv4><address>10.77.23.3</address></udpv4></locator>
        </initialPeersList>
      </builtin>
      <userTransports>
        <transport_id>stap_udp_lan</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
