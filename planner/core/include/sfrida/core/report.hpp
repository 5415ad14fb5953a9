#pragma once
/// The header every report.json starts from (plan, execute, paint, calibrate).
#include <string_view>

#include <nlohmann/json.hpp>

namespace sfrida {

/// {"format": "sfrida.report", "version": 1, <command_key>: command,
///  "sfrida_version": SFRIDA_VERSION}. The command's own fields are added to it.
/// `command_key` is "command" except in calibrate's report, whose files have
/// always named it "kind".
nlohmann::json report_header(std::string_view command, std::string_view command_key = "command");

}  // namespace sfrida
