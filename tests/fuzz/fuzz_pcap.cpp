// Fuzz target: a whole pcap file (header, records, every link layer, IPv4 fragments).
#include <cstddef>
#include <cstdint>
#include <sstream>

#include "firmware/lidar/pcap/pcap_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    tg::pcap::PcapReader reader(std::make_unique<std::istringstream>(std::string(reinterpret_cast<const char*>(data), size)));
    for (int i = 0; i < 100000; ++i)
      if (!reader.next()) break;
  } catch (const tg::pcap::PcapError&) {
  }
  return 0;
}
