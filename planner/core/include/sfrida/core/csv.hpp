#pragma once
/// The one CSV dialect of sfrida's files (`kin`, `otg`, `sweep`).
///
/// Reading, strictly:
/// - lines end at '\n'; each line is split at every ',' (no quoting) and each
///   cell is trimmed of spaces, tabs and '\r';
/// - the first line is the header and its cells must equal the expected names;
/// - every data line has exactly as many cells as the header; blank lines are
///   allowed only at the end of the file;
/// - a number is a whole cell (or, in a vector cell, a whole space-separated
///   token) that std::from_chars reads completely (no '+', no hex prefix, no
///   spaces inside) and that is finite.
/// Every error is an InputError naming the file, the line and, for a cell,
/// its column: `in.csv: line 3: q2 (column 2): 'x' is not a number`.
///
/// Writing: a header line, then rows of already formatted cells joined by ','
/// and ended by '\n'.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sfrida {

/// Text without leading and trailing spaces, tabs and '\r'.
std::string_view trim_csv_cell(std::string_view text);

/// The cells of one line: split at every ',', each trimmed.
std::vector<std::string> split_csv_line(std::string_view line);

/// The finite number that std::from_chars reads from the whole of `text`
/// (after trimming); nullopt otherwise.
std::optional<double> parse_finite_number(std::string_view text);

/// One data line.
struct CsvRow {
  int line{};                      ///< 1-based line number in the file
  std::vector<std::string> cells;  ///< trimmed, as many as the header
};

/// A CSV file read against an expected header.
struct CsvTable {
  std::string file;                 ///< names the source in errors
  std::vector<std::string> header;
  std::vector<CsvRow> rows;

  /// The number in `column` of `row`.
  double number(const CsvRow& row, std::size_t column) const;
  /// The integer in `column` of `row`, in [lo, hi].
  long long integer(const CsvRow& row, std::size_t column, long long lo, long long hi) const;
  /// The space-separated numbers in `column` of `row`; exactly `count` of them.
  std::vector<double> numbers(const CsvRow& row, std::size_t column, std::size_t count) const;
  /// Throws InputError(file, "line L: NAME (column C)", reason).
  [[noreturn]] void fail(const CsvRow& row, std::size_t column, const std::string& reason) const;
  /// Throws InputError(file, "line L", reason).
  [[noreturn]] void fail(const CsvRow& row, const std::string& reason) const;
};

/// Parses `text` (named `file` in errors) against `header`. A table may have
/// no rows; callers that need one check.
CsvTable parse_csv(std::string_view text, const std::string& file, const std::vector<std::string>& header);

/// Reads and parses the file `file` (InputError when it cannot be read).
CsvTable read_csv(const std::string& file, const std::vector<std::string>& header);

/// Builds CSV text: the header line, then one line per row.
class CsvWriter {
 public:
  explicit CsvWriter(const std::vector<std::string>& header);
  /// Appends one row of formatted cells (as many as the header).
  void row(const std::vector<std::string>& cells);
  const std::string& text() const { return text_; }

  /// `text` in double quotes, with '"', ',' and newlines replaced by spaces.
  static std::string quoted(std::string_view text);

 private:
  std::size_t columns_;
  std::string text_;
};

}  // namespace sfrida
