// Links every adaptarm library and lists the DDS backends the installed transport_all registers.
#include <adaptarm/transport/builtin_backends.hpp>
#include <adaptarm/transport/participant.hpp>
#include <adaptarm/version.hpp>
#include <iostream>

int main() {
  adaptarm::transport::register_builtin_backends();
  std::cout << "adaptarm " << adaptarm::version_string() << " backends:";
  for (auto vendor : adaptarm::transport::available_vendors()) std::cout << ' ' << adaptarm::transport::to_string(vendor);
  std::cout << '\n';
}
