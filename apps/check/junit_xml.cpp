// JUnit XML of a check (apps/check/junit_xml.hpp).
#include "check/junit_xml.hpp"

#include <algorithm>

namespace sfrida::app {

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') out += "\xEF\xBF\xBD";
        else out += c;
    }
  }
  return out;
}

std::string junit_xml(const std::string& report_file, std::span<const BoundOutcome> outcomes) {
  const auto failures = std::count_if(outcomes.begin(), outcomes.end(), [](const auto& o) { return !o.passed; });
  const std::string counts = " tests=\"" + std::to_string(outcomes.size()) + "\" failures=\"" +
                             std::to_string(failures) + "\" errors=\"0\"";
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites name=\"sfrida check\"" + counts + ">\n";
  x += "  <testsuite name=\"" + xml_escape(report_file) + "\"" + counts + " skipped=\"0\">\n";
  for (const auto& o : outcomes) {
    x += "    <testcase classname=\"sfrida.check\" name=\"" + xml_escape(requirement_text(o.bound)) + "\"";
    if (o.passed) {
      x += "/>\n";
      continue;
    }
    x += ">\n      <failure type=\"bound\" message=\"" + xml_escape(outcome_text(o)) + "\"/>\n    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

}  // namespace sfrida::app
