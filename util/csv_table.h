#pragma once
// The numeric CSV files of a run directory (updates.csv, eval.csv, episodes.csv), read by column
// name. A last row cut short by a kill mid-append is dropped; an empty cell (a column added after
// the row was written) is NaN; any other bad cell is an error naming the file and line.
#include <string>
#include <vector>

namespace kerb::util {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;  // -1 when absent
  std::vector<double> col(const std::string& name) const;  // throws naming the column
};

CsvTable read_csv_table(const std::string& path);  // or PATH.gz; a missing file is an error naming it
// The header and only the last `rows` complete rows (for polling a long run's progress).
CsvTable read_csv_tail(const std::string& path, std::size_t rows);

}  // namespace kerb::util
