// PTP through ptp4l's management socket: a ptp4l master and slave with software time stamps in two
// network namespaces of our own over a veth pair, free_running 1 so that no clock is ever adjusted
// (the slave therefore stays UNCALIBRATED: its servo never locks). tg-head, watching the slave's
// socket, reports the slave's port state and measured offset in its heartbeat; checked against
// linuxptp's own pmc. The namespaces are removed whatever happens.
#include <gtest/gtest.h>
#include <tg/device_status.hpp>
#include <tg/heartbeat.hpp>

#include <unistd.h>

#include <fstream>
#include <mutex>
#include <regex>

#include "common/bus.hpp"
#include "firmware/time/ptp_monitor.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_env.hpp"

namespace tg::timing {
namespace {

using namespace std::chrono_literals;

int run(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

std::string capture(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    ::pclose(p);
  }
  return out;
}

// Two namespaces joined by a veth pair, created inside the first so that nothing touches the root
// namespace, and deleted on destruction.
struct Namespaces {
  std::string master, slave, dir;
  bool ok = false;
  Namespaces() {
    const std::string id = std::to_string(::getpid());
    master = "tgptp-" + id + "-m";
    slave = "tgptp-" + id + "-s";
    dir = test::temp_dir("tg-ptp");
    ok = run("ip netns add " + master) == 0 && run("ip netns add " + slave) == 0 &&
         run("ip -n " + master + " link add tgpm" + id + " type veth peer name tgps" + id + " netns " + slave) == 0 &&
         run("ip -n " + master + " addr add 10.77.0.1/24 dev tgpm" + id) == 0 &&
         run("ip -n " + slave + " addr add 10.77.0.2/24 dev tgps" + id) == 0 &&
         run("ip -n " + master + " link set tgpm" + id + " up") == 0 && run("ip -n " + slave + " link set tgps" + id + " up") == 0;
  }
  ~Namespaces() {
    run("ip netns del " + master);
    run("ip netns del " + slave);
  }
  std::string ifname(bool is_master) const { return std::string(is_master ? "tgpm" : "tgps") + std::to_string(::getpid()); }
};

std::string ptp4l_config(const std::string& dir, bool master) {
  const std::string path = dir + (master ? "/master.cfg" : "/slave.cfg");
  std::ofstream(path) << "[global]\n"
                         "free_running 1\n"  // measure, never adjust: no clock on this machine is touched
                      << (master ? "priority1 1\n" : "slaveOnly 1\n")
                      << "logSyncInterval -3\nlogAnnounceInterval -2\nannounceReceiptTimeout 3\n"
                         "time_stamping software\nnetwork_transport UDPv4\n"
                         "uds_address " << dir << (master ? "/ptp4l-master" : "/ptp4l-slave") << "\n";
  return path;
}

TEST(PtpNamespaces, HeadReportsTheSlavePortStateAndMeasuredOffset) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to create network namespaces";
  if (!test::exists("/usr/sbin/ptp4l") || !test::exists("/usr/sbin/pmc")) GTEST_SKIP() << "linuxptp (ptp4l, pmc) not installed";
  Namespaces ns;
  ASSERT_TRUE(ns.ok) << "could not create the namespaces and veth pair";
  test::ChildProcess master({"/usr/sbin/ip", "netns", "exec", ns.master, "/usr/sbin/ptp4l", "-f", ptp4l_config(ns.dir, true),
                             "-i", ns.ifname(true), "-m"}, ns.dir + "/master");
  test::ChildProcess slave({"/usr/sbin/ip", "netns", "exec", ns.slave, "/usr/sbin/ptp4l", "-f", ptp4l_config(ns.dir, false),
                            "-i", ns.ifname(false), "-m"}, ns.dir + "/slave");

  // Our management client alone first: the master is MASTER, the slave follows it.
  PtpMonitorConfig mc;
  mc.uds_path = ns.dir + "/ptp4l-master";
  mc.poll_ms = 100;
  PtpMonitor master_monitor(mc);
  PtpMonitorConfig sc = mc;
  sc.uds_path = ns.dir + "/ptp4l-slave";
  PtpMonitor slave_monitor(sc);
  const bool settled = test::wait_until([&] {
    master_monitor.poll();
    slave_monitor.poll();
    return master_monitor.status().port_state == PortState::kMaster &&
           slave_monitor.status().port_state == PortState::kUncalibrated && slave_monitor.status().offset_valid;
  }, 20s);
  ASSERT_TRUE(settled) << "master " << port_state_name(master_monitor.status().port_state) << ", slave "
                       << port_state_name(slave_monitor.status().port_state) << "\n" << slave.out();
  EXPECT_EQ(slave_monitor.status().malformed, 0);

  // tg-head watching the slave.
  const std::string cfg = ns.dir + "/head.yaml";
  std::ofstream(cfg) << "head_id: F1\n"
                        "scenario: " << test::source("deploy/config/demo/scenario.yaml") << "\n"
                        "lidar: {driver: sim, mount: {xyz_m: [1.0, 0.6, 4.5], rpy_deg: [0, -20, 0]}}\n"
                        "ptp: {uds_address: " << sc.uds_path << "}\n";
  Bus bus{std::string(kDefaultLcmUrl)};
  std::mutex m;
  std::optional<tg::heartbeat> beat;
  std::optional<tg::device_status> ptp_device;
  bus.subscribe<tg::heartbeat>("TG_HEARTBEAT_HEAD_F1", [&](const std::string&, const tg::heartbeat& h, int64_t) {
    const std::lock_guard lock(m);
    if (h.ptp_offset_ns != 0) beat = h;
  });
  // Only a status sent after a heartbeat with a measured offset: one sent before the head's first
  // answer from ptp4l says LOST (a fresh CI machine once took the last of those).
  bus.subscribe<tg::device_status>("TG_DEVICE_F1", [&](const std::string&, const tg::device_status& s, int64_t) {
    const std::lock_guard lock(m);
    if (s.kind == tg::device_status::KIND_PTP && beat) ptp_device = s;
  });
  test::ChildProcess head({test::bin("tg-head"), "--config", cfg}, ns.dir + "/head");
  ASSERT_TRUE(test::wait_until([&] {
    bus.handle(20);
    const std::lock_guard lock(m);
    return beat.has_value() && ptp_device.has_value();
  }, 15s)) << head.err();

  const std::string pmc = capture("/usr/sbin/pmc -u -b 0 -s " + sc.uds_path + " 'GET TIME_STATUS_NP' 'GET PORT_DATA_SET' 2>&1");
  std::smatch offset, state;
  ASSERT_TRUE(std::regex_search(pmc, offset, std::regex("master_offset\\s+(-?\\d+)"))) << pmc;
  ASSERT_TRUE(std::regex_search(pmc, state, std::regex("portState\\s+(\\w+)"))) << pmc;
  const std::lock_guard lock(m);
  EXPECT_EQ(state[1].str(), "UNCALIBRATED");
  EXPECT_EQ(static_cast<int>(beat->ptp_port_state), static_cast<int>(tg::heartbeat::PTP_UNCALIBRATED));
  // Both read the offset ptp4l measured last (8 syncs a second, software time stamps on a veth):
  // the same clock against itself, so tens of microseconds at most, and the two readings agree.
  const int64_t pmc_offset = std::stoll(offset[1].str());
  EXPECT_LT(std::llabs(beat->ptp_offset_ns), 1'000'000) << beat->ptp_offset_ns;
  EXPECT_LT(std::llabs(pmc_offset), 1'000'000) << pmc_offset;
  EXPECT_LT(std::llabs(beat->ptp_offset_ns - pmc_offset), 200'000) << beat->ptp_offset_ns << " vs pmc " << pmc_offset;
  EXPECT_EQ(ptp_device->driver, "ptp4l");
  EXPECT_EQ(static_cast<int>(ptp_device->state), static_cast<int>(tg::device_status::STATE_DEGRADED));  // not SLAVE
  EXPECT_NE(ptp_device->detail.find("UNCALIBRATED"), std::string::npos) << ptp_device->detail;
  EXPECT_EQ(ptp_device->restarts, 0);  // no step of this machine's clock
}

TEST(PtpNamespaces, AbsentPtp4lIsReportedUnknownNotFatal) {
  PtpMonitorConfig c;
  c.uds_path = test::temp_dir("tg-ptp-none") + "/no-such-socket";
  c.poll_ms = 10;
  PtpMonitor monitor(c);
  for (int i = 0; i < 5; ++i) {
    monitor.poll();
    std::this_thread::sleep_for(15ms);
  }
  EXPECT_FALSE(monitor.status().reachable);
  EXPECT_EQ(static_cast<int>(heartbeat_ptp_state(monitor.status())), static_cast<int>(tg::heartbeat::PTP_UNKNOWN));
  EXPECT_NE(monitor.status().detail.find("no-such-socket"), std::string::npos) << monitor.status().detail;
}

}  // namespace
}  // namespace tg::timing
