// Reads the UDP datagrams of a classic libpcap capture (.pcap: either byte order, micro- or
// nanosecond stamps) with Ethernet (incl. VLAN tags), raw IP, Linux cooked (SLL, SLL2) or BSD loopback
// link layers; IPv4 fragments are reassembled, IPv6 datagrams without extension headers are read.
// Everything that is not a whole UDP datagram is counted and skipped; a record that cannot be framed
// (length beyond the snap length, truncated file) ends the reading. No libpcap: the format is small,
// and a decoder of our own can be fuzzed.
#pragma once

#include <cstdint>
#include <deque>
#include <istream>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace tg::pcap {

class PcapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct UdpDatagram {
  int64_t capture_ns = 0;  // record time stamp, ns since the epoch of the capturing machine's clock
  uint32_t src_ipv4 = 0;   // host byte order; 0 for IPv6
  uint32_t dst_ipv4 = 0;
  uint16_t src_port = 0;
  uint16_t dst_port = 0;
  std::vector<uint8_t> payload;
};

struct ReaderCounters {
  int64_t records = 0;
  int64_t datagrams = 0;      // UDP datagrams returned
  int64_t not_udp = 0;        // other protocols (ARP, TCP, ICMP ...)
  int64_t malformed = 0;      // bad headers, lengths, checksum-free but inconsistent
  int64_t cut = 0;            // records cut by the snap length (payload incomplete)
  int64_t fragments = 0;      // IPv4 fragments received
  int64_t unreassembled = 0;  // fragmented datagrams given up (missing fragments)
  bool truncated_file = false;
};

// Decodes link-layer frames into UDP datagrams, reassembling IPv4 fragments. Pure.
class LinkDecoder {
 public:
  explicit LinkDecoder(uint32_t linktype) : linktype_(linktype) {}
  // True when frame completed a datagram (written to out).
  bool decode(std::span<const uint8_t> frame, int64_t capture_ns, UdpDatagram& out, ReaderCounters& counters);

 private:
  bool ipv4(std::span<const uint8_t> ip, int64_t capture_ns, UdpDatagram& out, ReaderCounters& counters);
  bool udp(std::span<const uint8_t> segment, int64_t capture_ns, UdpDatagram& out, ReaderCounters& counters);
  struct Fragments {
    uint32_t src = 0, dst = 0;
    uint16_t id = 0;
    int64_t first_seen_record = 0;
    int total_bytes = -1;  // known once the last fragment arrived
    std::vector<uint8_t> data;
    std::vector<uint8_t> have;  // per 8-byte block
  };
  uint32_t linktype_;
  std::deque<Fragments> pending_;
  int64_t record_ = 0;
};

class PcapReader {
 public:
  // Throws PcapError when the stream does not start with a pcap file header.
  explicit PcapReader(std::unique_ptr<std::istream> in);
  static PcapReader open(const std::string& path);

  // The next UDP datagram; nullopt at the end of the capture (or at a record that cannot be framed).
  std::optional<UdpDatagram> next();
  const ReaderCounters& counters() const { return counters_; }
  uint32_t linktype() const { return linktype_; }
  uint32_t snaplen() const { return snaplen_; }

 private:
  std::unique_ptr<std::istream> in_;
  bool swapped_ = false;
  bool nanosecond_ = false;
  uint32_t linktype_ = 0;
  uint32_t snaplen_ = 0;
  bool done_ = false;
  ReaderCounters counters_;
  std::unique_ptr<LinkDecoder> link_;
  std::vector<uint8_t> record_;
};

}  // namespace tg::pcap
