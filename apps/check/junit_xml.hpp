#pragma once
/// The JUnit XML of a `sfrida check`: one testsuite named after the report,
/// one testcase per bound, a <failure> with the measured value when a bound
/// fails. The shape CI systems read (testsuites > testsuite > testcase >
/// failure); tests/apps/junit.xsd describes it. No times: same check, same bytes.
#include <span>
#include <string>

#include "check/report_bounds.hpp"

namespace sfrida::app {

/// The XML document (UTF-8, with the declaration).
std::string junit_xml(const std::string& report_file, std::span<const BoundOutcome> outcomes);

/// `text` with &, <, >, " and ' escaped, and control characters other than
/// tab, newline and carriage return (not allowed in XML 1.0) as U+FFFD.
std::string xml_escape(const std::string& text);

}  // namespace sfrida::app
