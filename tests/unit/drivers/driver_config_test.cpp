// tg-head's driver sections: valid configurations parse, paths resolve against the file, and every
// bad value is an error naming its key.
#include <gtest/gtest.h>

#include <fstream>

#include "common/config.hpp"
#include "firmware/head/head_config.hpp"
#include "tests/support/test_env.hpp"

namespace tg::head {
namespace {

HeadConfig parse(const std::string& yaml) {
  auto root = config::Node::parse(yaml);
  return parse_head_config(root);
}

std::string error_key(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const config::Error& e) {
    return e.key();
  }
  return "<accepted>";
}

const std::string kMount = "  mount: {xyz_m: [0, 0, 4.5], rpy_deg: [0, 0, 0]}\n";

TEST(DriverConfig, LivoxSectionWithEveryKey) {
  const auto c = parse("head_id: F1\nlidar:\n  driver: livox\n" + kMount +
                       "  livox:\n    broadcast_code: 3WEDH7600101621\n    host_ip: 192.168.1.50\n"
                       "    ports: {data: 57001, imu: 57002}\n    return_mode: dual\n    imu_rate_hz: 0\n"
                       "    timestamp: ptp\n    drop_noise: moderate\n"
                       "    extrinsic: {rpy_deg: [0, 0, 90], xyz_mm: [10, 0, -5]}\n");
  EXPECT_EQ(c.lidar.drivers.livox.data_port, 57001);
  EXPECT_EQ(c.lidar.drivers.livox.return_mode, "dual");
  EXPECT_TRUE(c.lidar.drivers.livox.check_extrinsic);
  EXPECT_DOUBLE_EQ(c.lidar.drivers.livox.extrinsic_rpy_deg[2], 90);
}

TEST(DriverConfig, BadValuesNameTheirKey) {
  const std::string head = "head_id: F1\nlidar:\n";
  EXPECT_EQ(error_key(head + "  driver: velodyne\n" + kMount), "lidar.driver");
  EXPECT_EQ(error_key(head + "  driver: livox\n" + kMount + "  livox: {imu_rate_hz: 100}\n"), "lidar.livox.imu_rate_hz");
  EXPECT_EQ(error_key(head + "  driver: livox\n" + kMount + "  livox: {broadcast_code: 0123456789ABCDEF0}\n"), "lidar.livox.broadcast_code");
  EXPECT_EQ(error_key(head + "  driver: livox\n" + kMount + "  livox: {timestamp: gps}\n"), "lidar.livox.timestamp");
  EXPECT_EQ(error_key(head + "  driver: livox\n" + kMount + "  livox: {ports: {dat: 1}}\n"), "lidar.livox.ports.dat");
  EXPECT_EQ(error_key(head + "  driver: ouster\n" + kMount + "  ouster: {}\n"), "lidar.ouster.metadata");
  EXPECT_EQ(error_key(head + "  driver: pcap\n" + kMount + "  pcap: {file: a.pcap}\n"), "lidar.pcap.metadata");
  EXPECT_EQ(error_key(head + "  driver: pcap\n" + kMount + "  pcap: {file: a.pcap, metadata: m.json, pace: slow}\n"), "lidar.pcap.pace");
  EXPECT_EQ(error_key(head + "  driver: pcap\n" + kMount + "  pcap: {file: a.pcap, decoder: livox}\n  ouster: {metadata: x}\n"),
            "lidar.ouster");  // another driver's section is an unknown key
  const std::string ok_lidar = head + "  driver: ouster\n" + kMount + "  ouster: {metadata: m.json}\n";
  EXPECT_EQ(error_key(ok_lidar + "camera: {driver: aravis}\n"), "camera.aravis");
  EXPECT_EQ(error_key(ok_lidar + "camera: {driver: aravis, aravis: {socket_buffer: big}}\n"), "camera.aravis.socket_buffer");
  EXPECT_EQ(error_key(ok_lidar + "camera: {driver: v4l2, v4l2: {format: h264}}\n"), "camera.v4l2.format");
  EXPECT_EQ(error_key(ok_lidar + "camera: {driver: v4l2, jpeg: {quality: 0}}\n"), "camera.jpeg.quality");
  EXPECT_EQ(error_key(ok_lidar + "ptp: {domain: 200}\n"), "ptp.domain");
  EXPECT_EQ(error_key(ok_lidar + "odometry: {driver: candump, candump: {file: x.log}}\n"), "odometry.layout");
  EXPECT_EQ(error_key(ok_lidar + "odometry: {driver: candump, candump: {file: x.log}, layout: {}}\n"), "odometry.layout.tachometer");
  EXPECT_EQ(error_key(ok_lidar + "odometry: {driver: socketcan, socketcan: {}, layout: {speed: {id: 0xZZ, start_bit: 0, length_bits: 8}}}\n"),
            "odometry.layout.speed.id");
}

TEST(DriverConfig, PathsAreRelativeToTheConfigFile) {
  const std::string dir = test::temp_dir("tg-driver-config");
  std::ofstream(dir + "/head.yaml") << "head_id: F1\nlidar:\n  driver: pcap\n" << kMount
                                    << "  pcap: {file: data/run.pcap, metadata: /abs/meta.json}\n"
                                       "odometry:\n  driver: candump\n  candump: {file: logs/drive.log}\n"
                                       "  layout: {tachometer: {id: 0x181, start_bit: 0, length_bits: 32}}\n"
                                       "camera: {driver: v4l2, v4l2: {device: /dev/video2}, rate_hz: 5}\n"
                                       "ptp: {uds_address: /var/run/ptp4l}\n";
  const auto c = load_head_config(dir + "/head.yaml");
  EXPECT_EQ(c.lidar.drivers.pcap.file, dir + "/data/run.pcap");
  EXPECT_EQ(c.lidar.drivers.pcap.metadata, "/abs/meta.json");
  EXPECT_EQ(c.odometry.can.candump.file, dir + "/logs/drive.log");
  ASSERT_EQ(c.odometry.can.socketcan.ids.size(), 1U);  // the filter follows the layout
  EXPECT_EQ(c.odometry.can.socketcan.ids[0].first, 0x181U);
  EXPECT_EQ(c.camera.v4l2.device, "/dev/video2");
  ASSERT_TRUE(c.ptp.has_value());
}

}  // namespace
}  // namespace tg::head
