// `candump -L` log lines ("(1436509052.249713) can0 123#DEADBEEF"): classic, extended (8 hex digit
// id), remote (#R), error (id with CAN_ERR_FLAG 0x20000000) and CAN FD (##<flags>) frames. Pure.
#pragma once

#include <istream>
#include <optional>
#include <string>
#include <string_view>

#include "firmware/can/can_frame.hpp"

namespace tg::can {

// nullopt for a line that is not a candump -L frame (why set).
std::optional<CanFrame> parse_candump_line(std::string_view line, std::string* interface = nullptr, std::string* why = nullptr);
std::string format_candump_line(const CanFrame& f, const std::string& interface);

}  // namespace tg::can
