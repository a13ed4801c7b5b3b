<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10: the defaults adaptarm relies on, made explicit, plus a 1 s SPDP interval so a
     participant that missed the first announcements (late Fast DDS peer, container restart) is
     discovered within about a second. Used through TransportConfig::vendor_config_file or
     CYCLONEDDS_URI=file://.../cyclonedds.xml. See docs/dds-interop.md. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <!-- a multicast-capable interface; loopback has no MULTICAST flag here, and pinning
             Cyclone to lo breaks Fast <-> Cyclone -->
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <SPDPInterval>1s</SPDPInterval>
    </Discovery>
  </Domain>
</CycloneDDS>
