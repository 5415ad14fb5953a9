#include "sfrida/core/csv.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"

namespace sfrida {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string joined(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) out += ',';
    out += cells[i];
  }
  return out;
}

std::string quote(std::string_view text) {
  std::string out(1, '\'');
  out += text;
  out += '\'';
  return out;
}

std::string where(int line) { return "line " + std::to_string(line); }

}  // namespace

std::string_view trim_csv_cell(std::string_view text) {
  while (!text.empty() && is_blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_blank(text.back())) text.remove_suffix(1);
  return text;
}

std::vector<std::string> split_csv_line(std::string_view line) {
  std::vector<std::string> out;
  for (;;) {
    const std::size_t comma = line.find(',');
    out.emplace_back(trim_csv_cell(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return out;
}

std::optional<double> parse_finite_number(std::string_view text) {
  text = trim_csv_cell(text);
  double v = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

void CsvTable::fail(const CsvRow& row, std::size_t column, const std::string& reason) const {
  const std::string name = column < header.size() ? header[column] : "?";
  throw InputError(file, where(row.line) + ": " + name + " (column " + std::to_string(column + 1) + ")", reason);
}

void CsvTable::fail(const CsvRow& row, const std::string& reason) const {
  throw InputError(file, where(row.line), reason);
}

double CsvTable::number(const CsvRow& row, std::size_t column) const {
  const std::string& s = row.cells.at(column);
  const auto v = parse_finite_number(s);
  if (!v) fail(row, column, quote(s) + " is not a finite number");
  return *v;
}

long long CsvTable::integer(const CsvRow& row, std::size_t column, long long lo, long long hi) const {
  const std::string& s = row.cells.at(column);
  long long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v < lo || v > hi)
    fail(row, column, quote(s) + " is not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

std::vector<double> CsvTable::numbers(const CsvRow& row, std::size_t column, std::size_t count) const {
  std::vector<double> out;
  std::string_view rest = row.cells.at(column);
  while (!rest.empty()) {
    const std::size_t start = rest.find_first_not_of(" \t");
    if (start == std::string_view::npos) break;
    rest.remove_prefix(start);
    const std::size_t end = rest.find_first_of(" \t");
    const std::string_view token = rest.substr(0, end);
    const auto v = parse_finite_number(token);
    if (!v) fail(row, column, quote(token) + " is not a finite number");
    out.push_back(*v);
    rest.remove_prefix(token.size());
  }
  if (out.size() != count)
    fail(row, column, "has " + std::to_string(out.size()) + " numbers, expected " + std::to_string(count));
  return out;
}

CsvTable parse_csv(std::string_view text, const std::string& file, const std::vector<std::string>& header) {
  CsvTable t;
  t.file = file;
  t.header = header;
  const std::string expected = joined(header);
  std::vector<std::string_view> lines;
  for (;;) {
    const std::size_t nl = text.find('\n');
    lines.push_back(text.substr(0, nl));
    if (nl == std::string_view::npos) break;
    text.remove_prefix(nl + 1);
  }
  // A final '\n' leaves one empty piece: not a line.
  if (lines.size() > 1 && lines.back().empty()) lines.pop_back();
  if (lines.size() == 1 && trim_csv_cell(lines[0]).empty())
    throw InputError(file, where(1), "empty file; expected the header " + expected);
  const auto head = split_csv_line(lines[0]);
  if (head != header)
    throw InputError(file, where(1),
                     "header is '" + std::string(trim_csv_cell(lines[0])) + "'; expected " +
                         std::to_string(header.size()) + " columns: " + expected);
  std::size_t last = lines.size();
  while (last > 1 && trim_csv_cell(lines[last - 1]).empty()) --last;  // trailing blank lines
  for (std::size_t i = 1; i < last; ++i) {
    const int number = static_cast<int>(i) + 1;
    if (trim_csv_cell(lines[i]).empty()) throw InputError(file, where(number), "empty row");
    CsvRow row{number, split_csv_line(lines[i])};
    if (row.cells.size() != header.size())
      throw InputError(file, where(number),
                       "has " + std::to_string(row.cells.size()) + " cells, expected " +
                           std::to_string(header.size()) + " (" + expected + ")");
    t.rows.push_back(std::move(row));
  }
  return t;
}

CsvTable read_csv(const std::string& file, const std::vector<std::string>& header) {
  return parse_csv(read_file(file), file, header);
}

CsvWriter::CsvWriter(const std::vector<std::string>& header) : columns_(header.size()), text_(joined(header) + "\n") {}

void CsvWriter::row(const std::vector<std::string>& cells) {
  if (cells.size() != columns_)
    throw std::logic_error("CsvWriter: row of " + std::to_string(cells.size()) + " cells, header has " +
                           std::to_string(columns_));
  text_ += joined(cells) + "\n";
}

std::string CsvWriter::quoted(std::string_view text) {
  std::string s(1, '"');
  s += text;
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s[i] == '"' || s[i] == '\n' || s[i] == ',') s[i] = ' ';
  s += '"';
  return s;
}

}  // namespace sfrida
