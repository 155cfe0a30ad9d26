// core/csv.h: RFC 4180 read and written one way, line numbers in errors, and
// the formula guard of every CSV a person opens in a spreadsheet.
#include "core/csv.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"

namespace crashlab::core {
namespace {

TEST(Csv, ReadsQuotedFieldsWithCommasQuotesAndLineBreaks) {
  const std::string text =
      "a,b,c\r\n"
      "1,\"x, y\",\"say \"\"hi\"\"\"\r\n"
      "\n"
      "2,\"two\nlines\",\n"
      "3,last,\"\"";
  const std::vector<CsvRow> rows = ParseCsv(text, "t.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].fields, (std::vector<std::string>{"1", "x, y", "say \"hi\""}));
  EXPECT_EQ(rows[1].line, 2);
  EXPECT_EQ(rows[2].fields, (std::vector<std::string>{"2", "two\nlines", ""}));
  EXPECT_EQ(rows[2].line, 4);  // the blank line 3 passed over
  EXPECT_EQ(rows[3].line, 6);  // after the field over lines 4 and 5
  EXPECT_EQ(rows[3].fields, (std::vector<std::string>{"3", "last", ""}));
}

TEST(Csv, TrimsAndSkipsCommentsWhenAsked) {
  const std::vector<CsvRow> rows = ParseCsv("# floor points\nu_px , v_px\n  1 ,\t2\n \n", "p.csv",
                                            {.trim = true, .comments = true});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].fields, (std::vector<std::string>{"u_px", "v_px"}));
  EXPECT_EQ(rows[1].fields, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(rows[1].line, 3);
}

void ExpectError(const std::string& text, const std::string& says) {
  try {
    ParseCsv(text, "bad.csv");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
}

TEST(Csv, NamesTheLineOfABadRecord) {
  ExpectError("a,b\n1,2\n3,\"open\n\n", "bad.csv:3");
  ExpectError("a,b\n1,\"x\"y\n", "bad.csv:2");
  ExpectError("a,b\n1,\x01\n", "bad.csv:2");
  EXPECT_THROW(ParseCsv("a\n1\n2\n3\n", "t.csv", {.max_rows = 3}), InputError);
}

TEST(Csv, PlainNumbers) {
  for (const char* n : {"0", "-43.9", "1.2e+05", "-1.2E-5", ".5", "7.", "-0"}) {
    EXPECT_TRUE(IsPlainNumber(n)) << n;
  }
  for (const char* t : {"", "-", "+1", "1e", "-43.9 deg", "-2+3", "1,5", "nan", "inf", "0x10"}) {
    EXPECT_FALSE(IsPlainNumber(t)) << t;
  }
}

// OWASP's rule: text starting with = + - @ tab or CR is written as text.
TEST(Csv, GuardsFormulasAndLeavesNumbersAlone) {
  EXPECT_EQ(CsvField("-1+cmd|' /C calc'!A0"), "'-1+cmd|' /C calc'!A0");
  EXPECT_EQ(CsvField("-2+3"), "'-2+3");
  EXPECT_EQ(CsvField("\t=1+1"), "'\t=1+1");
  EXPECT_EQ(CsvField("=1+1"), "'=1+1");
  EXPECT_EQ(CsvField("+1"), "'+1");
  EXPECT_EQ(CsvField("@SUM(A1)"), "'@SUM(A1)");
  EXPECT_EQ(CsvField("\r=1"), "\"'\r=1\"");
  EXPECT_EQ(CsvField("-43.9 deg"), "'-43.9 deg");
  EXPECT_EQ(CsvField("-1.2e+05 J"), "'-1.2e+05 J");
  EXPECT_EQ(CsvField("-43.9"), "-43.9");
  EXPECT_EQ(CsvField("-1.2e+05"), "-1.2e+05");
  EXPECT_EQ(CsvField("12 m/s"), "12 m/s");
  EXPECT_EQ(CsvField("=1+1", false), "=1+1");  // a machine's file: as it is
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
}

TEST(Csv, WhatTheWriterWritesReadsBackAsGiven) {
  const std::vector<std::string> fields = {
      "plain",   "-43.9", "-43.9 deg", "=1+1", "\t=1+1",     "-1+cmd|' /C calc'!A0",
      "'quoted", "'=x",   "''",        "'",    "two\nlines", "a, \"b\"",
      "",        "\r\n",  "@x"};
  const std::string text = CsvLine(fields) + CsvLine(fields);
  const std::vector<CsvRow> rows = ParseCsv(text, "w.csv", {.unguard_formulas = true});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].fields, fields);
  EXPECT_EQ(rows[1].fields, fields);
  EXPECT_EQ(rows[1].line, 4);  // the first record ran over three lines
}

TEST(Csv, ColumnsByName) {
  const CsvRow header{1, {"student", " question ", "answer"}};
  EXPECT_EQ(CsvColumn(header, "question"), 1);
  EXPECT_EQ(CsvColumn(header, "grade"), -1);
}

}  // namespace
}  // namespace crashlab::core
