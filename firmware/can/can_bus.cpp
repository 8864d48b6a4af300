#include "firmware/can/can_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "common/clock.hpp"
#include "firmware/can/candump.hpp"

namespace tg::can {

SocketCanBus::SocketCanBus(SocketCanConfig config) : config_(std::move(config)) { open(); }

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) ::close(fd_);
}

bool SocketCanBus::open() {
  if (fd_ >= 0) return true;
  next_attempt_ns_ = clock::monotonic_ns() + static_cast<int64_t>(config_.reopen_ms) * clock::kNsPerMs;
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC | SOCK_NONBLOCK, CAN_RAW);
  if (fd < 0) {
    counters_.last_problem = std::string("socket(PF_CAN): ") + std::strerror(errno) +
                             (errno == EAFNOSUPPORT ? " (this kernel has no CAN support)" : "");
    return false;
  }
  // Only the layout's ids, and every error class: bus-off and restarts must be seen.
  std::vector<can_filter> filters;
  for (const auto& [id, ext] : config_.ids) {
    can_filter f{};
    f.can_id = ext ? (id | CAN_EFF_FLAG) : id;
    f.can_mask = ext ? (CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG) : (CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG);
    filters.push_back(f);
  }
  if (!filters.empty()) setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(), static_cast<socklen_t>(filters.size() * sizeof(can_filter)));
  const can_err_mask_t errors = CAN_ERR_MASK;
  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors);
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, config_.interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) != 0) {
    counters_.last_problem = "CAN interface " + config_.interface + ": " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    counters_.last_problem = "bind " + config_.interface + ": " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  fd_ = fd;
  if (was_open_) ++counters_.restarts;
  was_open_ = true;
  return true;
}

std::optional<CanFrame> SocketCanBus::read(int timeout_ms) {
  if (fd_ < 0) {
    if (clock::monotonic_ns() < next_attempt_ns_ || !open()) {
      ::usleep(static_cast<useconds_t>(std::min(timeout_ms, 50)) * 1000);
      return std::nullopt;
    }
  }
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return std::nullopt;
  can_frame raw{};
  iovec iov{&raw, sizeof raw};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, 0);
  if (n < 0) {
    // ENETDOWN: the interface went down (bus-off without auto-restart, or unplugged): reopen later.
    counters_.last_problem = "read " + config_.interface + ": " + std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    return std::nullopt;
  }
  CanFrame f;
  f.timestamp_ns = clock::now_ns();
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts;
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      f.timestamp_ns = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    }
  }
  f.error = (raw.can_id & CAN_ERR_FLAG) != 0;
  f.extended = (raw.can_id & CAN_EFF_FLAG) != 0;
  f.rtr = (raw.can_id & CAN_RTR_FLAG) != 0;
  f.id = raw.can_id & (f.error ? CAN_ERR_MASK : (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK));
  f.len = std::min<uint8_t>(raw.can_dlc, 8);
  std::memcpy(f.data.data(), raw.data, f.len);
  ++counters_.frames;
  if (f.error) {
    ++counters_.error_frames;
    const auto e = classify_error(f);
    if (e.bus_off && !in_bus_off_) {
      ++counters_.bus_off;
      in_bus_off_ = true;
      counters_.last_problem = config_.interface + ": bus-off";
    }
    if (e.restarted && in_bus_off_) {
      // The controller came back (restart-ms on the interface): frames flow again.
      in_bus_off_ = false;
      ++counters_.restarts;
    }
  }
  return f;
}

CandumpReplay::CandumpReplay(CandumpConfig config) : config_(std::move(config)) {
  std::ifstream in(config_.file);
  if (!in) throw std::runtime_error("cannot read candump log " + config_.file);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines_.push_back(line);
}

std::optional<CanFrame> CandumpReplay::read(int timeout_ms) {
  const int64_t end = clock::monotonic_ns() + static_cast<int64_t>(timeout_ms) * clock::kNsPerMs;
  while (!finished_) {
    if (next_ >= lines_.size()) {
      if (!config_.loop || lines_.empty()) {
        finished_ = true;
        break;
      }
      // The next pass continues the log's time line, so time stamps keep increasing.
      loop_offset_ns_ += last_log_ns_ - first_log_ns_ + 10'000'000;
      next_ = 0;
      ++counters_.restarts;
    }
    std::string why;
    auto f = parse_candump_line(lines_[next_], nullptr, &why);
    if (!f) {
      ++next_;
      ++counters_.malformed;
      counters_.last_problem = "candump line " + std::to_string(next_) + ": " + why;
      continue;
    }
    const int64_t log_ns = f->timestamp_ns + loop_offset_ns_;
    if (first_log_ns_ < 0) {
      first_log_ns_ = f->timestamp_ns;
      start_monotonic_ns_ = clock::monotonic_ns();
    }
    if (config_.recorded_pace) {
      const int64_t due = start_monotonic_ns_ + (log_ns - first_log_ns_);
      const int64_t now = clock::monotonic_ns();
      if (due > now) {
        if (due > end) {
          ::usleep(static_cast<useconds_t>(std::max<int64_t>(0, end - now) / 1000));
          return std::nullopt;
        }
        ::usleep(static_cast<useconds_t>((due - now) / 1000));
      }
    }
    ++next_;
    last_log_ns_ = f->timestamp_ns;
    f->timestamp_ns = config_.recorded_stamps ? log_ns : clock::now_ns();
    ++counters_.frames;
    if (f->error) ++counters_.error_frames;
    return f;
  }
  return std::nullopt;
}

CanOdometrySource::CanOdometrySource(std::string driver, std::unique_ptr<CanBus> bus, OdometryLayout layout, ArmLayout arm)
    : driver_(std::move(driver)), device_(bus->describe()), bus_(std::move(bus)), decoder_(layout, driver_), arm_(arm) {
  thread_ = std::thread([this] {
    while (!stop_) {
      auto f = bus_->read(50);
      const std::lock_guard lock(mutex_);
      bus_counters_ = bus_->counters();
      if (f) {
        decoder_.add(*f);
        arm_.add(*f);
      }
      if (!f && bus_->finished()) break;
    }
  });
}

CanOdometrySource::~CanOdometrySource() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::optional<tg::odometry> CanOdometrySource::sample(int64_t now_ns) {
  const std::lock_guard lock(mutex_);
  auto m = decoder_.latest();
  if (!m) return std::nullopt;
  // Publish each CAN sample once; a bus that went quiet sends nothing rather than an old value.
  if (last_sent_ && last_sent_->timestamp_ns == m->timestamp_ns) return std::nullopt;
  (void)now_ns;
  last_sent_ = m;
  return m;
}

std::optional<tg::arm_state> CanOdometrySource::arm_sample() {
  const std::lock_guard lock(mutex_);
  auto a = arm_.latest();
  if (!a || (last_arm_sent_ns_ && *last_arm_sent_ns_ == a->timestamp_ns)) return std::nullopt;
  last_arm_sent_ns_ = a->timestamp_ns;
  return a;
}

int64_t CanOdometrySource::arm_implausible() const {
  const std::lock_guard lock(mutex_);
  return arm_.implausible();
}

BusCounters CanOdometrySource::bus_counters() const {
  const std::lock_guard lock(mutex_);
  return bus_counters_;
}

OdometryCounters CanOdometrySource::decoder_counters() const {
  const std::lock_guard lock(mutex_);
  return decoder_.counters();
}

}  // namespace tg::can
