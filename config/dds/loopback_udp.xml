<?xml version="1.0" encoding="UTF-8" ?>
<!--
  UDP on 127.0.0.1 only (no shared memory), unicast discovery, no multicast: every byte between participants of
  one host crosses the loopback interface, where a capture can see it (the test that secured payloads never
  appear in plain text uses it). STAP_DDS_PROFILES_FILE=config/dds/loopback_udp.xml STAP_DDS_PROFILE=stap_loopback_udp
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- Participants of one process talk over the wire too (no intraprocess shortcut). -->
  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>stap_udp_only</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="stap_loopback_udp">
    <rtps>
      <builtin>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
      <userTransports>
        <transport_id>stap_udp_only</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
