#include "firmware/lidar/udp_receiver.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "common/clock.hpp"

namespace tg::lidar {

UdpReceiver::UdpReceiver(const UdpReceiverConfig& config, const std::vector<uint16_t>& ports) : buffer_(65536) {
  in_addr addr{};
  if (inet_pton(AF_INET, config.bind_address.c_str(), &addr) != 1) {
    throw std::runtime_error("bind address '" + config.bind_address + "' is not an IPv4 address");
  }
  const bool multicast = (ntohl(addr.s_addr) >> 28) == 0xe;
  for (uint16_t port : ports) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
    fds_.push_back(fd);
    const int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
    // SO_RCVBUFFORCE (root) passes net.core.rmem_max; otherwise the kernel caps SO_RCVBUF there.
    if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &config.receive_buffer_bytes, sizeof(int)) != 0) {
      setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &config.receive_buffer_bytes, sizeof(int));
    }
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(port);
    sa.sin_addr = multicast ? in_addr{htonl(INADDR_ANY)} : addr;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) {
      const std::string why = std::strerror(errno);
      for (int f : fds_) ::close(f);
      fds_.clear();
      throw std::runtime_error("cannot bind UDP " + config.bind_address + ":" + std::to_string(port) + ": " + why);
    }
    if (multicast) {
      ip_mreq mreq{};
      mreq.imr_multiaddr = addr;
      mreq.imr_interface.s_addr = htonl(INADDR_ANY);
      if (setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) {
        throw std::runtime_error("cannot join multicast " + config.bind_address + ": " + std::strerror(errno));
      }
    }
    sockaddr_in bound{};
    socklen_t len = sizeof bound;
    getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &len);
    ports_.push_back(ntohs(bound.sin_port));
  }
}

UdpReceiver::~UdpReceiver() {
  for (int fd : fds_) ::close(fd);
}

int UdpReceiver::fd(uint16_t port) const {
  for (size_t i = 0; i < ports_.size(); ++i)
    if (ports_[i] == port) return fds_[i];
  return -1;
}

int UdpReceiver::poll(int timeout_ms, const Handler& handler) {
  std::vector<pollfd> pfds;
  for (int fd : fds_) pfds.push_back({fd, POLLIN, 0});
  const int ready = ::poll(pfds.data(), pfds.size(), timeout_ms);
  if (ready <= 0) return 0;
  int handled = 0;
  for (size_t i = 0; i < pfds.size(); ++i) {
    if ((pfds[i].revents & POLLIN) == 0) continue;
    // Drain what is queued, bounded so that one busy port cannot starve the others.
    for (int n = 0; n < 256; ++n) {
      sockaddr_in from{};
      iovec iov{buffer_.data(), buffer_.size()};
      alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
      msghdr msg{};
      msg.msg_name = &from;
      msg.msg_namelen = sizeof from;
      msg.msg_iov = &iov;
      msg.msg_iovlen = 1;
      msg.msg_control = control;
      msg.msg_controllen = sizeof control;
      const ssize_t got = ::recvmsg(fds_[i], &msg, 0);
      if (got < 0) break;
      int64_t arrival = clock::now_ns();
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
          timespec ts;
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          arrival = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
        }
      }
      handler(ports_[i], std::span<const uint8_t>(buffer_.data(), static_cast<size_t>(got)), ntohl(from.sin_addr.s_addr),
              ntohs(from.sin_port), arrival);
      ++handled;
    }
  }
  return handled;
}

}  // namespace tg::lidar
