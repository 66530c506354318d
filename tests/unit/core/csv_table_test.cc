#include <kolsky/core/csv_table.h>
#include <kolsky/core/input_error.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace kolsky::core;

namespace
{
  template <typename F>
  std::string error_of(F &&f)
  {
    try
      {
        f();
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }

  std::string parse_error(const std::string &text, const CsvLayout &layout = {})
  {
    return error_of([&] { CsvFile::parse(text, "t.csv", layout); });
  }

  bool one_line(const std::string &m) { return !m.empty() && m.find('\n') == std::string::npos; }
  bool has(const std::string &m, const std::string &part) { return m.find(part) != std::string::npos; }
} // namespace

TEST(CsvFile, SeparatorsCommentsAndQuotes)
{
  const CsvFile a = CsvFile::parse("# comment\ntime, a ;b\n\n0,1,2 # trailing\n1\t2\t3\n", "a.csv");
  EXPECT_EQ(a.header(), (std::vector<std::string>{"time", "a", "b"}));
  EXPECT_EQ(a.header_line(), 2u);
  ASSERT_EQ(a.rows(), 2u);
  EXPECT_EQ(a.columns(), 3u);
  EXPECT_EQ(a.line(0), 4u);
  EXPECT_EQ(a.number(1, 2), 3.0);
  EXPECT_EQ(a.column_index("b"), 2u);
  EXPECT_EQ(a.column_index("2"), 1u);

  // Blanks separate where no comma, semicolon or tab does; quotes keep blanks.
  const CsvFile b = CsvFile::parse("\"time [s]\"   \"say \"\"hi\"\"\"\n  1   2\n", "b.csv");
  EXPECT_EQ(b.header(), (std::vector<std::string>{"time [s]", "say \"hi\""}));
  EXPECT_EQ(b.number(0, 1), 2.0);
  const CsvFile c = CsvFile::parse("mineral, name\nq, \"a, b\"\nk, K feldspar\n", "c.csv");
  EXPECT_EQ(c.text(0, 1), "a, b");
  EXPECT_EQ(c.text(1, 1), "K feldspar");
}

TEST(CsvFile, HeaderNamingMoreColumnsThanTheRowsHave)
{
  std::string m = parse_error("time,a,b,c\n0,1,2\n1,2,3\n");
  EXPECT_TRUE(one_line(m) && has(m, "t.csv:2:") && has(m, "the header (line 1) names 4 columns (time, a, b, c)")) << m;
  // Blank-separated names: the words of one name count as columns.
  m = parse_error("time [s] stress [Pa]\n0 1\n");
  EXPECT_TRUE(one_line(m) && has(m, "t.csv:2:") && has(m, "names 4 columns") && has(m, "a name is one token")) << m;
}

TEST(CsvFile, NamesWithBlanks)
{
  const std::string m = parse_error("time [s],stress\n0,1\n");
  EXPECT_TRUE(one_line(m) && has(m, "t.csv:1: column 1 is named 'time [s]'") && has(m, "a name is one token") &&
              has(m, "quote it") && has(m, "'_'"))
    << m;
  // A caption header is not names: any text.
  CsvLayout caption;
  caption.header_is_caption = true;
  const CsvFile f = CsvFile::parse("time [s], stress [Pa]\n0,1\n", "t.csv", caption);
  EXPECT_TRUE(f.header().empty());
  EXPECT_EQ(f.rows(), 1u);
}

TEST(CsvFile, EmptyFields)
{
  std::string m = parse_error("time,a,b\n0,,2\n");
  EXPECT_TRUE(one_line(m) && has(m, "t.csv:2: column 2 (a) is empty: expected a value")) << m;
  m = parse_error("0,1,\n");
  EXPECT_TRUE(one_line(m) && has(m, "t.csv:1: column 3 is empty")) << m;
  m = parse_error("time,,b\n0,1,2\n");
  EXPECT_TRUE(one_line(m) && has(m, "t.csv:1: column 2 of the header has no name")) << m;
}

TEST(CsvFile, NonNumericCells)
{
  const CsvFile f = CsvFile::parse("time,a\n0,1\n1,x\n", "t.csv");
  const std::string m = error_of([&] { f.number(1, 1); });
  EXPECT_TRUE(one_line(m) && has(m, "t.csv:3: column 2 (a): 'x' is not a number")) << m;
  EXPECT_TRUE(has(error_of([&] { read_csv_table("/nonexistent/t.csv", 1); }), "/nonexistent/t.csv: cannot open"));
  const auto path = (std::filesystem::temp_directory_path() / "kolsky_csv_nan.csv").string();
  std::ofstream(path) << "t,v\n0,1\n1,nan\n";
  const std::string n = error_of([&] { read_csv_table(path, 2); });
  EXPECT_TRUE(one_line(n) && has(n, path + ":3: column 2 (v): 'nan' is not a number")) << n;
}

TEST(CsvFile, RowsWithExtraOrMissingFields)
{
  std::string m = parse_error("time,a\n0,1\n1,2,3\n");
  EXPECT_TRUE(one_line(m) && has(m, "t.csv:3: 3 fields: expected 2 (time, a)")) << m;
  m = parse_error("time,a,b\n0,1,2\n1,2\n");
  EXPECT_TRUE(one_line(m) && has(m, "t.csv:3: 2 fields: expected 3 (time, a, b)")) << m;
  m = parse_error("0,1\n1,2,3\n");
  EXPECT_TRUE(one_line(m) && has(m, "t.csv:2: 3 fields: expected 2 like the first row")) << m;
  CsvLayout two;
  two.minimum_columns = 2;
  two.columns_meaning = "a pulse table has two columns";
  m = parse_error("0\n", two);
  EXPECT_TRUE(one_line(m) && has(m, "t.csv:1: 1 column: expected at least 2; a pulse table has two columns")) << m;
  m = parse_error("0,1\n\"a");
  EXPECT_TRUE(one_line(m) && has(m, "t.csv:2: column 1: the quote is not closed")) << m;
}

TEST(CsvTable, NumericColumnsAndLookup)
{
  const auto path = (std::filesystem::temp_directory_path() / "kolsky_csv_good.csv").string();
  std::ofstream(path) << "time_us,A\n0,1.5\n0.2,-2\n";
  const CsvTable t = read_csv_table(path, 2);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.columns[1][1], -2.0);
  EXPECT_EQ(t.line_of_row[1], 3u);
  EXPECT_EQ(t.column_index("A", "f"), 1u);
  const std::string m = error_of([&] { t.column_index("B", "f.csv"); });
  EXPECT_TRUE(has(m, "f.csv: no column 'B': expected a column number from 1 to 2 or one of: time_us, A")) << m;
}

TEST(CsvTable, UniformTimeColumn)
{
  CsvTable t;
  t.header = {"time"};
  t.columns = {{0.0, 0.2, 0.4, 0.6000001, 0.8, 1.0}};
  t.line_of_row = {2, 3, 4, 5, 6, 7};
  // Printed round-off stays inside the tolerance: the median step.
  EXPECT_DOUBLE_EQ(t.uniform_interval(0, "r.csv"), 0.2);
  // A dropped row (1.0 missing): the step doubles at line 7.
  t.columns = {{0.0, 0.2, 0.4, 0.6, 0.8, 1.2}};
  std::string m = error_of([&] { t.uniform_interval(0, "r.csv"); });
  EXPECT_TRUE(one_line(m) && has(m, "r.csv:7: column 1 (time): the time step changes from 0.2 to 0.4 (line 6 to 7)"))
    << m;
  // A gap at the start is found as well: the median is the record's step.
  t.columns = {{0.0, 0.6, 0.8, 1.0, 1.2, 1.4}};
  m = error_of([&] { t.uniform_interval(0, "r.csv"); });
  EXPECT_TRUE(has(m, "r.csv:3: column 1 (time): the time step changes from 0.2 to 0.6")) << m;
  t.columns = {{0.0, 0.2, 0.2, 0.4, 0.6, 0.8}};
  m = error_of([&] { t.uniform_interval(0, "r.csv"); });
  EXPECT_TRUE(has(m, "r.csv:4: column 1 (time): time does not increase")) << m;
}
