// Writes the seeds of tests/fuzz/corpus/fuzz_cdr/ (committed; rerun after a message change): per
// topic type a fully populated sample, and the same sample behind today's IDL text and behind
// that text without Parameter.units (a recording of an older build), in fuzz_cdr's layout.
//   make_cdr_seeds IDL_FILE OUTDIR
#include <cstdint>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <tuple>
#include <vector>

#include "../transport/test_samples.hpp"
#include "adaptarm/transport/cdr.hpp"

int main(int argc, char** argv) {
  using namespace adaptarm;
  if (argc != 3) {
    std::cerr << "usage: make_cdr_seeds IDL_FILE OUTDIR\n";
    return 2;
  }
  std::ifstream idl_file(argv[1]);
  const std::string idl((std::istreambuf_iterator<char>(idl_file)), std::istreambuf_iterator<char>());
  std::string old_idl = idl;
  if (const auto at = old_idl.find(" units;"); at != std::string::npos) {  // the member's whole line
    const auto line = old_idl.rfind('\n', at) + 1;
    old_idl.erase(line, old_idl.find('\n', at) - line);
  }
  const std::string dir = argv[2];
  const auto write = [&](const std::string& name, std::uint8_t selector, const std::string& prefix,
                         const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(dir + "/" + name, std::ios::binary);
    out.put(static_cast<char>(selector));
    out << prefix;
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  };
  std::uint8_t index = 0;
  int failed = 0;
  transport::testing::for_each_topic_type([&](const auto* type) {
    using T = std::decay_t<decltype(*type)>;
    const std::string name(transport::TopicTraits<T>::kTypeName.substr(15));  // after "adaptarm::msg::"
    std::vector<std::uint8_t> bytes, old_bytes;
    const T sample = transport::testing::make_sample<T>(3);
    if (!transport::cdr_encode(sample, bytes) ||
        !transport::cdr_encode_without(sample, transport::cdr_fields_absent_from(old_idl), old_bytes)) {
      std::cerr << name << ": the sample does not encode\n";
      ++failed;
      return;
    }
    write(name, index, "", bytes);
    write(name + "_schema", index | 8, idl + '\0', bytes);
    write(name + "_older_schema", index | 8, old_idl + '\0', old_bytes);
    ++index;
  });
  return failed;
}
