<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Shared memory only, for batch jobs (launch_scripts/slurm/): no UDP socket at all, so a job's participants can
  reach nothing beyond its node, and with a domain id of its own (launch_scripts/slurm/common.sh takes a free one
  per node under a lock) they never see another job's participants on the node either. Discovery runs over shared
  memory too. Clients of other DDS vendors cannot join such a graph (they have no Fast DDS shared memory).
    STAP_DDS_PROFILES_FILE=config/dds/shm_only.xml STAP_DDS_PROFILE=stap_shm_only
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- As in loopback.xml: no intraprocess shortcut (Fast DDS 2.9.1 can leave a reader of the writer's own process
       without data). -->
  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>stap_shm_only</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="stap_shm_only">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
      <userTransports>
        <transport_id>stap_shm_only</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
