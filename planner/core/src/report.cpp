#include "sfrida/core/report.hpp"

#include <string>

namespace sfrida {

nlohmann::json report_header(std::string_view command, std::string_view command_key) {
  nlohmann::json report = nlohmann::json::object();
  report["format"] = "sfrida.report";
  report["version"] = 1;
  report[std::string(command_key)] = std::string(command);
  report["sfrida_version"] = SFRIDA_VERSION;
  return report;
}

}  // namespace sfrida
