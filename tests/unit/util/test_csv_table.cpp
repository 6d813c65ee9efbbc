// The CSV table: columns by name, empty cells as NaN, a last row cut short dropped, bad cells named
// by file and line, and the tail read that progress polls use agreeing with the whole read.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "util/csv_table.h"

using namespace kerb::util;

namespace {

std::string write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(CsvTable, ColumnsEmptyCellsAndACutLastRow) {
  const std::string path = write("kerb_csv_a.csv", "update,step,extra\n1,10,\n2,20,0.5\n\n3,30,1\n4,4");
  const CsvTable t = read_csv_table(path);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.col("step"), (std::vector<double>{10, 20, 30}));
  EXPECT_TRUE(std::isnan(t.rows[0][2]));
  EXPECT_EQ(t.column("missing"), -1);
}

TEST(CsvTable, TailAgreesWithTheWholeRead) {
  const std::string path = write("kerb_csv_b.csv", "update,step\n1,10\n2,20\n\n3,30\n4,40\n5,5");
  const CsvTable whole = read_csv_table(path);
  for (std::size_t n : {1u, 2u, 3u, 10u}) {
    const CsvTable tail = read_csv_tail(path, n);
    EXPECT_EQ(tail.header, whole.header);
    const std::size_t k = std::min(n, whole.rows.size());
    ASSERT_EQ(tail.rows.size(), k) << n;
    for (std::size_t i = 0; i < k; ++i) EXPECT_EQ(tail.rows[i], whole.rows[whole.rows.size() - k + i]) << n;
  }
  EXPECT_TRUE(read_csv_tail(write("kerb_csv_c.csv", "update,step\n"), 1).rows.empty());
}

TEST(CsvTable, ABadCellNamesTheFileAndLine) {
  const std::string path = write("kerb_csv_d.csv", "update,step\n1,10\n\n2,x\n3,30\n");
  try {
    read_csv_table(path);
    FAIL() << "a bad cell was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("kerb_csv_d.csv:4: expected 2 numeric cells"), std::string::npos) << e.what();
  }
}
