<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Opt-in profile for a graph spread over several hosts of one LAN: UDPv4 on the interfaces of your choice with
  unicast discovery through the listed peers. Edit the addresses, then run with
    STAP_DDS_PROFILES_FILE=config/dds/lan.xml STAP_DDS_PROFILE=stap_lan
  Nothing in the project's tests or CI uses this profile.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>stap_shm</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>stap_udp_lan</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>192.0.2.10</address>  <!-- this host's LAN address -->
        <address>127.0.0.1</address>
      </interfaceWhiteList>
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
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>192.0.2.10</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>192.0.2.10</address></udpv4></locator>  <!-- this host -->
          <locator><udpv4><address>192.0.2.11</address></udpv4></locator>  <!-- the other hosts -->
        </initialPeersList>
      </builtin>
      <userTransports>
        <transport_id>stap_shm</transport_id>
        <transport_id>stap_udp_lan</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
