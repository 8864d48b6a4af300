#include "firmware/time/ptp_monitor.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <tg/heartbeat.hpp>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "common/clock.hpp"

namespace tg::timing {

PtpMonitor::PtpMonitor(PtpMonitorConfig config) : config_(std::move(config)) {
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  // ptp4l answers to the sender's address, so we need a bound path of our own (as pmc does).
  own_path_ = "/tmp/tg-ptp-" + std::to_string(::getpid()) + "-" + std::to_string(reinterpret_cast<uintptr_t>(this) & 0xffff);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, own_path_.c_str(), sizeof a.sun_path - 1);
  ::unlink(own_path_.c_str());
  if (fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    status_.detail = "cannot bind " + own_path_ + ": " + std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
  }
}

PtpMonitor::~PtpMonitor() {
  if (fd_ >= 0) ::close(fd_);
  ::unlink(own_path_.c_str());
}

void PtpMonitor::poll() {
  const int64_t now = clock::monotonic_ns();
  // Own clock: realtime - monotonic is constant unless the realtime clock is stepped (slewing moves
  // it by microseconds per second, far below the threshold).
  const int64_t pair = clock::now_ns() - clock::monotonic_ns();
  if (have_clock_pair_ && std::llabs(pair - realtime_minus_monotonic_ns_) > config_.clock_step_threshold_ns) {
    ++status_.clock_steps;
    status_.last_step_ns = pair - realtime_minus_monotonic_ns_;
  }
  realtime_minus_monotonic_ns_ = pair;
  have_clock_pair_ = true;
  if (fd_ < 0) return;

  uint8_t buf[1024];
  for (;;) {
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) break;
    const auto r = parse_response(std::span<const uint8_t>(buf, static_cast<size_t>(n)));
    if (!r || r->error) {
      ++status_.malformed;
      continue;
    }
    ++status_.responses;
    last_answer_ns_ = now;
    status_.reachable = true;
    if (r->port_state) status_.port_state = *r->port_state;
    if (r->time_status) {
      status_.offset_ns = r->time_status->master_offset_ns;
      // ptp4l reports the last offset it measured; it means something only with a master.
      status_.offset_valid = r->time_status->gm_present;
    }
  }
  if (status_.reachable && now - last_answer_ns_ > static_cast<int64_t>(config_.stale_after_ms) * clock::kNsPerMs) {
    status_.reachable = false;
    status_.port_state = PortState::kUnknown;
    status_.offset_valid = false;
  }
  if (now >= next_poll_ns_) {
    next_poll_ns_ = now + static_cast<int64_t>(config_.poll_ms) * clock::kNsPerMs;
    sockaddr_un to{};
    to.sun_family = AF_UNIX;
    std::strncpy(to.sun_path, config_.uds_path.c_str(), sizeof to.sun_path - 1);
    for (uint16_t id : {kMgmtPortDataSet, kMgmtTimeStatusNp}) {
      const auto m = encode_get(id, sequence_++, static_cast<uint8_t>(config_.domain));
      if (::sendto(fd_, m.data(), m.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to) == static_cast<ssize_t>(m.size())) {
        ++status_.requests;
      } else if (!status_.reachable) {
        status_.detail = "ptp4l management socket " + config_.uds_path + ": " + std::strerror(errno);
      }
    }
  }
  if (status_.reachable) {
    status_.detail = std::string("port ") + port_state_name(status_.port_state);
    if (status_.offset_valid && std::llabs(status_.offset_ns) > config_.offset_warn_ns) {
      status_.detail += ", offset " + std::to_string(status_.offset_ns / 1000) + " us";
    }
  }
}

int8_t heartbeat_ptp_state(const PtpStatus& s) {
  if (!s.reachable) return tg::heartbeat::PTP_UNKNOWN;
  switch (s.port_state) {
    case PortState::kListening: case PortState::kInitializing: return tg::heartbeat::PTP_LISTENING;
    case PortState::kUncalibrated: return tg::heartbeat::PTP_UNCALIBRATED;
    case PortState::kSlave: return tg::heartbeat::PTP_SLAVE;
    case PortState::kMaster: case PortState::kPreMaster: case PortState::kPassive: return tg::heartbeat::PTP_MASTER;
    case PortState::kFaulty: case PortState::kDisabled: return tg::heartbeat::PTP_FAULTY;
    default: return tg::heartbeat::PTP_UNKNOWN;
  }
}

}  // namespace tg::timing
