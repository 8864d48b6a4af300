#include "host/app/host_config.hpp"

#include <set>

#include "common/bus.hpp"
#include "common/config.hpp"

namespace tg::host {

HostConfig parse_host_config(config::Node& root) {
  HostConfig c;
  c.lcm_url = root.text("lcm_url", std::string(kDefaultLcmUrl));
  c.log_level = root.choice("log_level", {"trace", "debug", "info", "warn", "error"}, std::string("info"));
  std::set<std::string> seen;
  for (auto& h : root.list("heads")) {
    HeadEntry e;
    e.id = h.text("id");
    e.end = h.choice("end", {"A", "B"}) == "A" ? 1 : -1;
    h.finish();
    if (!seen.insert(e.id).second) throw config::Error(h.key_path("id"), e.id, "a head id listed once");
    c.heads.push_back(e);
    c.pipeline.head_end[e.id] = e.end;
  }
  if (c.heads.empty()) throw config::Error(root.key_path("heads"), "[]", "at least one head");
  if (auto a = root.optional_map("assembler")) {
    c.assembler.timeout_ns = a->integer("timeout_ms", {10, 2000, "ms"}, 150) * 1'000'000;
    c.assembler.max_pending_per_head = static_cast<int>(a->integer("max_pending_frames", {1, 16}, 3));
    c.instants.wait_ns = a->integer("instant_wait_ms", {0, 100, "ms"}, c.instants.wait_ns / 1'000'000) * 1'000'000;
    a->finish();
  }
  c.frame_pairing_ms = static_cast<int>(root.integer("frame_pairing_ms", {0, 1000, "ms"}, c.frame_pairing_ms));
  c.pipeline.detection.threads = static_cast<int>(root.integer("threads", {1, 64, "threads"}, 2));
  if (auto r = root.optional_map("roi")) c.pipeline.roi = roi::parse_roi_config(*r);
  if (auto e = root.optional_map("ego_motion")) c.pipeline.ego_motion = ego::parse_ego_motion_config(*e);
  if (auto d = root.optional_map("densify")) c.pipeline.window = densify::parse_window_config(*d);
  auto env = root.map("envelope");
  c.pipeline.envelope = envelope::parse_envelope_config(env);
  if (auto d = root.optional_map("decision")) c.pipeline.decision = decision::parse_decision_config(*d);
  if (auto f = root.optional_map("spatial_filter")) c.pipeline.detection.filter = cluster::parse_filter_config(*f);
  if (auto k = root.optional_map("cluster")) c.pipeline.detection.cluster = cluster::parse_cluster_config(*k);
  if (auto f = root.optional_map("features")) c.pipeline.detection.features = features::parse_feature_config(*f);
  if (auto t = root.optional_map("tracking")) c.pipeline.tracking = tracking::parse_tracker_config(*t);
  if (auto t = root.optional_map("track")) {
    c.pipeline.track_curvature_per_m = t->number("curvature_per_m", {-0.1, 0.1, "1/m"}, 0.0);
    t->finish();
  }
  if (auto s = root.optional_map("safety")) {
    // The view ahead is judged where the sweep counts it (pipeline::DetectionConfig); parse_safety_config
    // finishes the node, so it is read first.
    c.pipeline.detection.min_view_points =
        static_cast<int>(s->integer("min_view_points", {0, 1'000'000, "points (0: not checked)"}, c.pipeline.detection.min_view_points));
    c.safety = safety::parse_safety_config(*s);
  }
  if (auto m = root.optional_map("modbus")) {
    c.modbus_enabled = m->boolean("enabled", true);
    // parse_modbus_config finishes the node, so the flag is read first.
    c.modbus = output::parse_modbus_config(*m);
  }
  if (!c.modbus_enabled) c.safety.arm_required = false;
  root.finish();
  return c;
}

HostConfig load_host_config(const std::string& path) {
  auto root = config::Node::load_file(path);
  return parse_host_config(root);
}

}  // namespace tg::host
