<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 without multicast: discovery by unicast to a list of peers (hosts where
     multicast is not available: some clouds, VPNs, container networks). Replace PEER_A and
     PEER_B with the hosts' addresses (one <Peer> per host, this one included), e.g.
       sed -e s/PEER_A/10.0.0.1/ -e s/PEER_B/10.0.0.2/ config/qos/cyclonedds_peers.xml > peers.xml
     and give every process --vendor-config peers.xml. Cyclone probes participant indices
     0..MaxAutoParticipantIndex on each peer: raise it for more processes per host.
     Tested in two network namespaces with multicast off (tests/netns/two_hosts_test.sh). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>19</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="PEER_A"/>
        <Peer address="PEER_B"/>
      </Peers>
      <SPDPInterval>1s</SPDPInterval>
    </Discovery>
  </Domain>
</CycloneDDS>
