<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS 2.9: UDPv4 only (no shared memory), for containers and hosts that must not share
     /dev/shm. Used through TransportConfig::vendor_config_file (profile "adaptarm_participant") or
     FASTRTPS_DEFAULT_PROFILES_FILE (is_default_profile). See docs/dds-interop.md. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>adaptarm_udpv4</transport_id>
      <type>UDPv4</type>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="adaptarm_participant" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>adaptarm_udpv4</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
