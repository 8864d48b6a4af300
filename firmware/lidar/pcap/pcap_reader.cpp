#include "firmware/lidar/pcap/pcap_reader.hpp"

#include <algorithm>
#include <fstream>

#include "firmware/lidar/le_bytes.hpp"

namespace tg::pcap {
namespace {

using namespace tg::wire;

constexpr uint32_t kMagicMicro = 0xa1b2c3d4;
constexpr uint32_t kMagicNano = 0xa1b23c4d;
// Records larger than this cannot be a real frame of any link type we read; the file is corrupt.
constexpr uint32_t kMaxRecordBytes = 262144;
constexpr size_t kMaxPendingDatagrams = 16;
constexpr int64_t kFragmentLifetimeRecords = 1000;

constexpr uint32_t kLinkNull = 0, kLinkEthernet = 1, kLinkRaw = 101, kLinkRawAlt = 12, kLinkSll = 113,
                   kLinkSll2 = 276, kLinkIpv4 = 228, kLinkIpv6 = 229;

uint32_t swap32(uint32_t v) { return __builtin_bswap32(v); }

}  // namespace

bool LinkDecoder::decode(std::span<const uint8_t> frame, int64_t capture_ns, UdpDatagram& out, ReaderCounters& counters) {
  ++record_;
  size_t at = 0;
  uint16_t ethertype = 0;
  switch (linktype_) {
    case kLinkEthernet:
      if (frame.size() < 14) { ++counters.malformed; return false; }
      ethertype = u16be(frame, 12);
      at = 14;
      // 802.1Q / 802.1ad tags (possibly stacked)
      while ((ethertype == 0x8100 || ethertype == 0x88a8) && frame.size() >= at + 4) {
        ethertype = u16be(frame, at + 2);
        at += 4;
      }
      break;
    case kLinkSll:
      if (frame.size() < 16) { ++counters.malformed; return false; }
      ethertype = u16be(frame, 14);
      at = 16;
      break;
    case kLinkSll2:
      if (frame.size() < 20) { ++counters.malformed; return false; }
      ethertype = u16be(frame, 0);
      at = 20;
      break;
    case kLinkNull: {
      if (frame.size() < 4) { ++counters.malformed; return false; }
      const uint32_t family = u32le(frame, 0);  // host order of the capturing machine; 2 = AF_INET everywhere
      ethertype = (family == 2 || swap32(family) == 2) ? 0x0800 : 0x86dd;
      at = 4;
      break;
    }
    case kLinkRaw: case kLinkRawAlt: case kLinkIpv4: case kLinkIpv6:
      if (frame.empty()) { ++counters.malformed; return false; }
      ethertype = (frame[0] >> 4) == 6 ? 0x86dd : 0x0800;
      break;
    default:
      ++counters.not_udp;
      return false;
  }
  const auto ip = frame.subspan(at);
  if (ethertype == 0x0800) return ipv4(ip, capture_ns, out, counters);
  if (ethertype == 0x86dd) {
    if (ip.size() < 40 || (ip[0] >> 4) != 6) { ++counters.malformed; return false; }
    if (ip[6] != 17) { ++counters.not_udp; return false; }  // extension headers (incl. fragments) not read
    const size_t payload = u16be(ip, 4);
    if (ip.size() < 40 + payload) { ++counters.cut; return false; }
    out.src_ipv4 = out.dst_ipv4 = 0;
    return udp(ip.subspan(40, payload), capture_ns, out, counters);
  }
  ++counters.not_udp;
  return false;
}

bool LinkDecoder::ipv4(std::span<const uint8_t> ip, int64_t capture_ns, UdpDatagram& out, ReaderCounters& counters) {
  if (ip.size() < 20 || (ip[0] >> 4) != 4) { ++counters.malformed; return false; }
  const size_t header = static_cast<size_t>(ip[0] & 0x0f) * 4;
  const size_t total = u16be(ip, 2);
  if (header < 20 || total < header) { ++counters.malformed; return false; }
  if (ip.size() < total) { ++counters.cut; return false; }
  if (ip[9] != 17) { ++counters.not_udp; return false; }
  const uint32_t src = u32be(ip, 12), dst = u32be(ip, 16);
  const uint16_t flags_offset = u16be(ip, 6);
  const bool more = (flags_offset & 0x2000) != 0;
  const size_t offset = static_cast<size_t>(flags_offset & 0x1fff) * 8;
  const auto body = ip.subspan(header, total - header);
  out.src_ipv4 = src;
  out.dst_ipv4 = dst;
  if (!more && offset == 0) return udp(body, capture_ns, out, counters);

  ++counters.fragments;
  if (offset + body.size() > 65535 || (more && body.size() % 8 != 0)) { ++counters.malformed; return false; }
  const uint16_t id = u16be(ip, 4);
  // Drop datagrams whose fragments stopped coming.
  while (!pending_.empty() && (pending_.size() >= kMaxPendingDatagrams ||
                               record_ - pending_.front().first_seen_record > kFragmentLifetimeRecords)) {
    ++counters.unreassembled;
    pending_.pop_front();
  }
  auto it = std::find_if(pending_.begin(), pending_.end(),
                         [&](const Fragments& f) { return f.src == src && f.dst == dst && f.id == id; });
  if (it == pending_.end()) {
    pending_.push_back({src, dst, id, record_, -1, {}, {}});
    it = std::prev(pending_.end());
  }
  Fragments& f = *it;
  const size_t end = offset + body.size();
  if (f.data.size() < end) {
    f.data.resize(end);
    f.have.resize((end + 7) / 8, 0);
  }
  std::copy(body.begin(), body.end(), f.data.begin() + static_cast<std::ptrdiff_t>(offset));
  for (size_t b = offset / 8; b < (end + 7) / 8; ++b) f.have[b] = 1;
  if (!more) f.total_bytes = static_cast<int>(end);
  if (f.total_bytes < 0) return false;
  const size_t blocks = (static_cast<size_t>(f.total_bytes) + 7) / 8;
  if (f.have.size() < blocks || !std::all_of(f.have.begin(), f.have.begin() + static_cast<std::ptrdiff_t>(blocks),
                                            [](uint8_t h) { return h != 0; })) {
    return false;
  }
  std::vector<uint8_t> whole(f.data.begin(), f.data.begin() + f.total_bytes);
  pending_.erase(it);
  return udp(whole, capture_ns, out, counters);
}

bool LinkDecoder::udp(std::span<const uint8_t> segment, int64_t capture_ns, UdpDatagram& out, ReaderCounters& counters) {
  if (segment.size() < 8) { ++counters.malformed; return false; }
  const size_t length = u16be(segment, 4);
  if (length < 8 || length > segment.size()) {
    // A UDP length of 0 is what some stacks write for jumbo datagrams; take the IP payload then.
    if (length != 0) { ++counters.malformed; return false; }
  }
  const size_t payload = length == 0 ? segment.size() - 8 : length - 8;
  out.capture_ns = capture_ns;
  out.src_port = u16be(segment, 0);
  out.dst_port = u16be(segment, 2);
  out.payload.assign(segment.begin() + 8, segment.begin() + 8 + static_cast<std::ptrdiff_t>(payload));
  ++counters.datagrams;
  return true;
}

PcapReader::PcapReader(std::unique_ptr<std::istream> in) : in_(std::move(in)) {
  uint8_t h[24];
  if (!in_ || !in_->read(reinterpret_cast<char*>(h), sizeof h)) throw PcapError("not a pcap file: shorter than its 24-byte header");
  const std::span<const uint8_t> hs(h, sizeof h);
  uint32_t magic = u32le(hs, 0);
  if (magic == kMagicMicro || magic == kMagicNano) {
    swapped_ = false;
  } else if (swap32(magic) == kMagicMicro || swap32(magic) == kMagicNano) {
    swapped_ = true;
    magic = swap32(magic);
  } else if (magic == 0x0a0d0d0a) {
    throw PcapError("pcapng captures are not read; convert with 'editcap -F pcap'");
  } else {
    throw PcapError("not a pcap file (magic number)");
  }
  nanosecond_ = magic == kMagicNano;
  auto field = [&](size_t at) { return swapped_ ? swap32(u32le(hs, at)) : u32le(hs, at); };
  snaplen_ = field(16);
  linktype_ = field(20) & 0x0fffffff;  // upper bits: FCS length flags
  link_ = std::make_unique<LinkDecoder>(linktype_);
}

PcapReader PcapReader::open(const std::string& path) {
  auto in = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*in) throw PcapError("cannot open capture " + path);
  try {
    return PcapReader(std::move(in));
  } catch (const PcapError& e) {
    throw PcapError(path + ": " + e.what());
  }
}

std::optional<UdpDatagram> PcapReader::next() {
  UdpDatagram d;
  while (!done_) {
    uint8_t h[16];
    if (!in_->read(reinterpret_cast<char*>(h), sizeof h)) {
      if (in_->gcount() != 0) counters_.truncated_file = true;
      done_ = true;
      break;
    }
    const std::span<const uint8_t> hs(h, sizeof h);
    auto field = [&](size_t at) { return swapped_ ? swap32(u32le(hs, at)) : u32le(hs, at); };
    const uint32_t sec = field(0), frac = field(4), incl = field(8), orig = field(12);
    if (incl > kMaxRecordBytes || (snaplen_ != 0 && incl > std::max(snaplen_, 65535U) )) {
      ++counters_.malformed;
      done_ = true;  // the record boundaries are lost
      break;
    }
    record_.resize(incl);
    if (!in_->read(reinterpret_cast<char*>(record_.data()), incl)) {
      counters_.truncated_file = true;
      done_ = true;
      break;
    }
    ++counters_.records;
    if (orig > incl) {
      ++counters_.cut;
      continue;
    }
    const int64_t ns = static_cast<int64_t>(sec) * 1'000'000'000 +
                       (nanosecond_ ? static_cast<int64_t>(frac) : static_cast<int64_t>(frac) * 1000);
    if (link_->decode(record_, ns, d, counters_)) return d;
  }
  return std::nullopt;
}

}  // namespace tg::pcap
