<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS 2.9 without multicast: discovery by unicast to initial peers, UDPv4 only. Replace
     PEER_A and PEER_B with the hosts' addresses (one locator per host, this one included), e.g.
       sed -e s/PEER_A/10.0.0.1/ -e s/PEER_B/10.0.0.2/ config/qos/fastdds_peers.xml > peers.xml
     and give every process --vendor-config peers.xml (profile "adaptarm_participant"). Fast DDS
     sends to the unicast discovery ports of participant ids 0..maxInitialPeersRange-1 on each peer.
     Tested in two network namespaces with multicast off (tests/netns/two_hosts_test.sh). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>adaptarm_udpv4</transport_id>
      <type>UDPv4</type>
      <maxInitialPeersRange>20</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="adaptarm_participant" is_default_profile="true">
    <rtps>
      <builtin>
        <initialPeersList>
          <locator><udpv4><address>PEER_A</address></udpv4></locator>
          <locator><udpv4><address>PEER_B</address></udpv4></locator>
        </initialPeersList>
      </builtin>
      <userTransports>
        <transport_id>adaptarm_udpv4</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
