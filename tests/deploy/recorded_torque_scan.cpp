// Reads a recording and says what torque the plant applied: every JointState.tau on the
// `*/joint_state` channel is compared with a suspect value (the rogue's). Prints
//   scan: states=N suspect_hits=N max_abs_tau=X last_seq=N undecodable=N distinct_seqs=N
// (states counts every copy: a lockstep plant re-sends an unanswered state; distinct_seqs the
// steps recorded)
// and exits 0 if states > 0 and no state carried the suspect torque, 1 otherwise, 2 on bad input.
//   recorded_torque_scan FILE.mcap SUSPECT_TORQUE
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <set>
#include <string>

#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/transport/cdr.hpp"
#include "adaptarm/transport/messages.hpp"

int main(int argc, char** argv) {
  using namespace adaptarm;
  if (argc != 3) {
    std::cerr << "usage: recorded_torque_scan FILE.mcap SUSPECT_TORQUE\n";
    return 2;
  }
  const double suspect = std::stod(argv[2]);
  std::uint64_t states = 0, hits = 0, undecodable = 0, last_seq = 0;
  double max_abs_tau = 0.0;
  std::set<std::uint64_t> seqs;
  try {
    const auto reader = recorder::McapReader::open(argv[1]);
    reader.read_messages({}, [&](const recorder::MessageView& m) {
      const std::string& topic = m.channel.topic;
      if (topic.size() < 11 || topic.compare(topic.size() - 11, 11, "joint_state") != 0) return;
      msg::JointState state;
      if (!transport::cdr_decode(m.data, m.size, state)) {
        ++undecodable;
        return;
      }
      ++states;
      // Log time is reception time: a repaired sample can be logged after a newer one.
      last_seq = std::max(last_seq, state.seq);
      seqs.insert(state.seq);
      bool suspect_seen = false;
      for (double tau : state.tau) {
        max_abs_tau = std::max(max_abs_tau, std::abs(tau));
        // Exact: the plant applies the commanded double as is unless it clamps.
        suspect_seen |= tau == suspect;
      }
      hits += suspect_seen ? 1 : 0;
    });
  } catch (const std::exception& e) {
    std::cerr << "scan: " << e.what() << '\n';
    return 2;
  }
  std::cout << "scan: states=" << states << " suspect_hits=" << hits << " max_abs_tau=" << max_abs_tau
            << " last_seq=" << last_seq << " undecodable=" << undecodable << " distinct_seqs=" << seqs.size()
            << std::endl;
  return states > 0 && hits == 0 && undecodable == 0 ? 0 : 1;
}
