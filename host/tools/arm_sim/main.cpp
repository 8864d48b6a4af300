// tg-arm-sim: a Modbus-TCP server that plays the arm controller per proto/modbus_register_map.md:
// moves each actuator toward its commanded retraction at a limited rate, reports its pose, retracts
// everything when the host heartbeat stops, answers out-of-map requests with the proper exception,
// and, for tests, drops or delays the link or freezes its own heartbeat on request (--control FILE).
#include <modbus.h>
#include <spdlog/spdlog.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "common/clock.hpp"
#include "common/process.hpp"
#include "host/tools/arm_sim/arm_model.hpp"
#include "host/tools/arm_sim/register_access.hpp"
#include "proto/modbus_map.hpp"

namespace {

using namespace tg;

struct Faults {
  int64_t drop_until_ns = 0;  // monotonic; connections refused until then
  int delay_ms = 0;           // every response delayed by this much
  bool frozen = false;        // controller heartbeat frozen
};

// Reads the control file when it changed: lines "drop <ms>", "delay <ms>", "freeze", "thaw".
void poll_control(const std::string& path, int64_t& last_mtime, Faults& f, bool& drop_now) {
  struct stat st {};
  if (path.empty() || stat(path.c_str(), &st) != 0) return;
  const int64_t mtime = static_cast<int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec;
  if (mtime == last_mtime) return;
  last_mtime = mtime;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string verb;
    int ms = 0;
    ls >> verb >> ms;
    if (verb == "drop") {
      f.drop_until_ns = clock::monotonic_ns() + static_cast<int64_t>(ms) * clock::kNsPerMs;
      drop_now = true;
      spdlog::warn("control: dropping the link for {} ms", ms);
    } else if (verb == "delay") {
      f.delay_ms = ms;
      spdlog::warn("control: delaying every response by {} ms", ms);
    } else if (verb == "freeze") {
      f.frozen = true;
      spdlog::warn("control: controller heartbeat frozen");
    } else if (verb == "thaw") {
      f.frozen = false;
      spdlog::info("control: controller heartbeat running");
    } else if (!verb.empty()) {
      spdlog::error("control: unknown command '{}' (expected drop <ms>, delay <ms>, freeze, thaw)", verb);
    }
  }
}

int run_arm_sim(int argc, char** argv) {
  CLI::App app{"tg-arm-sim: simulated arm controller (Modbus-TCP server)"};
  std::string bind = "127.0.0.1", journal_path, control_path, summary_path;
  int port = 1502;
  armsim::ArmModelConfig model_cfg;
  int watchdog_ms = 500;
  app.add_option("--bind", bind, "address to listen on (loopback by default)");
  app.add_option("--port", port, "TCP port")->check(CLI::Range(1, 65535));
  app.add_option("--rate-mm-s", model_cfg.rate_mm_s, "actuator speed, mm/s")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--watchdog-ms", watchdog_ms, "retract everything when the host heartbeat is unchanged this long")
      ->check(CLI::Range(50, 60000));
  app.add_option("--journal", journal_path, "append every changed host command as a JSON line to this file");
  app.add_option("--control", control_path, "file of fault commands: drop <ms>, delay <ms>, freeze, thaw");
  app.add_option("--summary-json", summary_path, "write a summary as JSON at exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? process::kExitOk : process::kExitConfig;
  }
  model_cfg.watchdog_ns = static_cast<int64_t>(watchdog_ms) * clock::kNsPerMs;
  armsim::ArmModel model(model_cfg);

  modbus_t* ctx = modbus_new_tcp(bind.c_str(), port);
  if (ctx == nullptr) throw std::runtime_error("cannot create a Modbus context on " + bind);
  modbus_mapping_t* map = modbus_mapping_new_start_address(0, 0, 0, 0, 0, modbus_map::kInfoBlock + modbus_map::kInfoBlockWords, 0, 0);
  if (map == nullptr) throw std::runtime_error("cannot allocate the register mapping");
  map->tab_registers[modbus_map::kInfoMapVersion] = modbus_map::kMapVersion;
  map->tab_registers[modbus_map::kInfoActuators] = modbus_map::kActuators;
  {  // The host block starts as the fail-safe command, as if the host had asked for it.
    const auto w = modbus_map::encode(modbus_map::failsafe_command(modbus_map::kReasonStartup));
    std::copy(w.begin(), w.end(), map->tab_registers + modbus_map::kHostBlock);
  }

  auto listen_socket = [&]() {
    const int s = modbus_tcp_listen(ctx, 8);
    if (s < 0) throw std::runtime_error("cannot listen on " + bind + ":" + std::to_string(port) + ": " + modbus_strerror(errno));
    return s;
  };
  int server = listen_socket();
  spdlog::info("arm controller simulator listening on {}:{} (rate {} mm/s, watchdog {} ms)", bind, port,
               model_cfg.rate_mm_s, watchdog_ms);
  std::ofstream journal;
  if (!journal_path.empty()) journal.open(journal_path, std::ios::app);

  std::set<int> clients;
  Faults faults;
  int64_t control_mtime = 0;
  int64_t requests = 0, exceptions = 0, commands_changed = 0, failsafe_commands = 0, connections = 0;
  modbus_map::HostCommand last_journaled;
  bool journaled_any = false;
  std::vector<uint8_t> query(MODBUS_TCP_MAX_ADU_LENGTH);
  const int header = modbus_get_header_length(ctx);

  while (!process::stop_requested()) {
    bool drop_now = false;
    poll_control(control_path, control_mtime, faults, drop_now);
    model.freeze(faults.frozen);
    const int64_t now = clock::monotonic_ns();
    if (drop_now) {
      for (int fd : clients) close(fd);
      clients.clear();
      if (server >= 0) close(server);
      server = -1;
    }
    if (server < 0 && now >= faults.drop_until_ns) {
      server = listen_socket();
      spdlog::info("link restored");
    }
    model.step(now);
    const auto arm_words = modbus_map::encode(model.report());
    std::copy(arm_words.begin(), arm_words.end(), map->tab_registers + modbus_map::kArmBlock);

    fd_set rd;
    FD_ZERO(&rd);
    int maxfd = -1;
    if (server >= 0) {
      FD_SET(server, &rd);
      maxfd = server;
    }
    for (int fd : clients) {
      FD_SET(fd, &rd);
      maxfd = std::max(maxfd, fd);
    }
    timeval tv{0, 10'000};
    if (select(maxfd + 1, &rd, nullptr, nullptr, &tv) <= 0) continue;
    if (server >= 0 && FD_ISSET(server, &rd)) {
      const int fd = accept(server, nullptr, nullptr);
      if (fd >= 0) {
        clients.insert(fd);
        ++connections;
        spdlog::info("client connected ({} open)", clients.size());
      }
    }
    for (auto it = clients.begin(); it != clients.end();) {
      const int fd = *it;
      if (!FD_ISSET(fd, &rd)) {
        ++it;
        continue;
      }
      modbus_set_socket(ctx, fd);
      const int rc = modbus_receive(ctx, query.data());
      if (rc <= 0) {
        if (rc < 0) {
          close(fd);
          it = clients.erase(it);
          spdlog::info("client disconnected ({} open)", clients.size());
          continue;
        }
        ++it;
        continue;
      }
      ++requests;
      const int function = query[static_cast<size_t>(header)];
      const auto address = static_cast<uint16_t>((query[static_cast<size_t>(header) + 1] << 8) | query[static_cast<size_t>(header) + 2]);
      uint16_t count = 1;
      std::vector<uint16_t> values;
      if (function == armsim::kFnReadHolding || function == armsim::kFnWriteMultiple) {
        count = static_cast<uint16_t>((query[static_cast<size_t>(header) + 3] << 8) | query[static_cast<size_t>(header) + 4]);
      }
      if (function == armsim::kFnWriteSingle) {
        values.push_back(static_cast<uint16_t>((query[static_cast<size_t>(header) + 3] << 8) | query[static_cast<size_t>(header) + 4]));
      } else if (function == armsim::kFnWriteMultiple) {
        const size_t byte_count = query[static_cast<size_t>(header) + 5];
        for (size_t i = 0; i + 1 < byte_count + 1 && i / 2 < count && static_cast<int>(header + 6 + i + 1) < rc; i += 2) {
          values.push_back(static_cast<uint16_t>((query[static_cast<size_t>(header) + 6 + i] << 8) | query[static_cast<size_t>(header) + 7 + i]));
        }
      }
      if (faults.delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(faults.delay_ms));
      const int exception = armsim::check_request(function, address, count, values);
      if (exception != 0) {
        ++exceptions;
        modbus_reply_exception(ctx, query.data(), static_cast<unsigned>(exception));
        ++it;
        continue;
      }
      modbus_reply(ctx, query.data(), rc, map);
      if (function != armsim::kFnReadHolding) {
        modbus_map::HostCommand cmd;
        std::span<const uint16_t, modbus_map::kHostBlockWords> block(map->tab_registers + modbus_map::kHostBlock,
                                                                      modbus_map::kHostBlockWords);
        if (auto err = modbus_map::decode(block, cmd)) {
          spdlog::error("host block does not decode: {}", err->message);
        } else {
          model.command(cmd, clock::monotonic_ns());
          modbus_map::HostCommand a = cmd, b = last_journaled;
          a.heartbeat = b.heartbeat = 0;
          a.sequence = b.sequence = 0;
          if (!journaled_any || !(a == b)) {
            ++commands_changed;
            if (cmd.failsafe) ++failsafe_commands;
            if (journal.is_open()) {
              nlohmann::json j;
              j["time_ns"] = clock::now_ns();
              j["monotonic_ns"] = clock::monotonic_ns();
              j["sequence"] = cmd.sequence;
              j["state"] = static_cast<int>(cmd.state);
              j["failsafe"] = cmd.failsafe;
              j["failsafe_reasons"] = cmd.failsafe_reasons;
              j["retraction_mm"] = cmd.retraction_mm;
              j["overall_risk"] = cmd.overall_risk;
              j["direction"] = cmd.leading_direction;
              j["urgent_valid"] = {cmd.urgent[0].valid, cmd.urgent[1].valid};
              j["urgent_clearance_mm"] = {cmd.urgent[0].clearance_mm, cmd.urgent[1].clearance_mm};
              j["urgent_actuator"] = {cmd.urgent[0].actuator, cmd.urgent[1].actuator};
              journal << j.dump() << "\n";
              journal.flush();
            }
          }
          last_journaled = cmd;
          journaled_any = true;
        }
      }
      ++it;
    }
  }
  for (int fd : clients) close(fd);
  if (server >= 0) close(server);
  modbus_mapping_free(map);
  modbus_free(ctx);
  const auto r = model.report();
  spdlog::info("summary: {} requests ({} answered with an exception), {} connections, {} changed commands ({} fail-safe), "
               "{} watchdog trips; final retraction {} {} {} {} mm",
               requests, exceptions, connections, commands_changed, failsafe_commands, model.watchdog_trips(),
               r.retraction_mm[0], r.retraction_mm[1], r.retraction_mm[2], r.retraction_mm[3]);
  if (!summary_path.empty()) {
    nlohmann::json j{{"requests", requests}, {"exceptions", exceptions}, {"connections", connections},
                     {"commands_changed", commands_changed}, {"failsafe_commands", failsafe_commands},
                     {"watchdog_trips", model.watchdog_trips()}, {"final_retraction_mm", r.retraction_mm}};
    std::ofstream(summary_path) << j.dump(2) << "\n";
  }
  return process::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return tg::process::run("tg-arm-sim", argc, argv, run_arm_sim); }
