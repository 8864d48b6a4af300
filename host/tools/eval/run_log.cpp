#include "host/tools/eval/run_log.hpp"

#include <lcm/eventlog.h>

#include <stdexcept>

#include "proto/channels.hpp"

namespace tg::eval {
namespace {

template <class Msg>
bool decode(const lcm_eventlog_event_t* e, Msg& m) {
  const int used = m.decode(e->data, 0, e->datalen);
  return used >= 0 && used == e->datalen;
}

}  // namespace

SystemRun read_lcm_log(const std::string& path, LogCounts* counts) {
  lcm_eventlog_t* log = lcm_eventlog_create(path.c_str(), "r");
  if (log == nullptr) throw std::runtime_error("cannot open the LCM log " + path);
  SystemRun run;
  LogCounts c;
  while (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(log)) {
    ++c.events;
    const std::string channel(e->channel, static_cast<size_t>(e->channellen));
    if (channel == channel::kObstacles) {
      tg::obstacle_list l;
      if (decode(e, l)) run.lists.push_back(std::move(l)), ++c.lists;
      else ++c.undecodable;
    } else if (channel == channel::kRisk) {
      tg::risk_decision r;
      if (decode(e, r)) run.risks.push_back(std::move(r)), ++c.risks;
      else ++c.undecodable;
    }
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(log);
  if (counts) *counts = c;
  return run;
}

}  // namespace tg::eval
