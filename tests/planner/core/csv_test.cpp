// The one CSV reader/writer: trimming, strict numbers, errors naming file,
// line and column.
#include <gtest/gtest.h>

#include <string>

#include "sfrida/core/csv.hpp"
#include "sfrida/core/error.hpp"

namespace sfrida {
namespace {

const std::vector<std::string> kHeader{"a", "b"};

std::string message_of(const std::string& text) {
  try {
    const CsvTable t = parse_csv(text, "in.csv", kHeader);
    for (const auto& row : t.rows)
      for (std::size_t c = 0; c < kHeader.size(); ++c) (void)t.number(row, c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Csv, SplitsAndTrimsEveryCell) {
  EXPECT_EQ(split_csv_line(" 1 ,\t2\r"), (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(split_csv_line("x,"), (std::vector<std::string>{"x", ""}));
  EXPECT_EQ(split_csv_line(""), (std::vector<std::string>{""}));
}

TEST(Csv, NumbersAreWholeFiniteFromCharsReads) {
  EXPECT_EQ(parse_finite_number(" -1.5e3 "), -1500.0);
  EXPECT_EQ(parse_finite_number("0.1"), 0.1);
  for (const char* bad : {"", "+1", "1x", "1 2", "nan", "inf", "0x10", "zero", "1e999"})
    EXPECT_FALSE(parse_finite_number(bad).has_value()) << bad;
}

TEST(Csv, ReadsRowsWithTheirLineNumbers) {
  const CsvTable t = parse_csv("a, b\r\n1,2\r\n 3 , 4.5\n\n", "in.csv", kHeader);
  ASSERT_EQ(t.rows.size(), 2U);
  EXPECT_EQ(t.rows[1].line, 3);
  EXPECT_EQ(t.number(t.rows[1], 1), 4.5);
  EXPECT_TRUE(parse_csv("a,b\n", "in.csv", kHeader).rows.empty());
}

TEST(Csv, ErrorsNameTheFileTheLineAndTheColumn) {
  EXPECT_EQ(message_of(""), "in.csv: line 1: empty file; expected the header a,b");
  EXPECT_EQ(message_of("a,c\n1,2\n"), "in.csv: line 1: header is 'a,c'; expected 2 columns: a,b");
  EXPECT_EQ(message_of("a,b\n1,2\n1\n"), "in.csv: line 3: has 1 cells, expected 2 (a,b)");
  EXPECT_EQ(message_of("a,b\n1,2\n\n3,4\n"), "in.csv: line 3: empty row");
  EXPECT_EQ(message_of("a,b\n1,2\n3,x\n"), "in.csv: line 3: b (column 2): 'x' is not a finite number");
}

TEST(Csv, VectorCellsAndIntegers) {
  const CsvTable t = parse_csv("a,b\n3,1 -2  0.5\n", "in.csv", kHeader);
  EXPECT_EQ(t.integer(t.rows[0], 0, 1, 64), 3);
  EXPECT_EQ(t.numbers(t.rows[0], 1, 3), (std::vector<double>{1.0, -2.0, 0.5}));
  EXPECT_THROW((void)t.numbers(t.rows[0], 1, 2), InputError);
  EXPECT_THROW((void)t.integer(t.rows[0], 0, 4, 64), InputError);
}

TEST(Csv, WriterJoinsFormattedCells) {
  CsvWriter w({"id", "note"});
  w.row({"1", CsvWriter::quoted("a,b\n\"c\"")});
  EXPECT_EQ(w.text(), "id,note\n1,\"a b  c \"\n");
  EXPECT_THROW(w.row({"1"}), std::logic_error);
}

}  // namespace
}  // namespace sfrida
