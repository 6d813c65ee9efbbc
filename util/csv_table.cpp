#include "util/csv_table.h"

#include "util/file_io.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace kerb::util {

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return int(i);
  return -1;
}

std::vector<double> CsvTable::col(const std::string& name) const {
  const int c = column(name);
  if (c < 0) throw std::invalid_argument("CSV has no column '" + name + "'");
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r[std::size_t(c)]);
  return v;
}

namespace {

// Cells as numbers; an empty cell (a column added after the row was written) is NaN. False when a
// cell is not a number.
bool parse_row(const std::string& line, std::vector<double>& v) {
  v.clear();
  std::stringstream ss(line);
  bool ok = true;
  for (std::string cell; std::getline(ss, cell, ',');) {
    if (cell.empty() || cell == "\r") {
      v.push_back(std::nan(""));
      continue;
    }
    try {
      std::size_t used = 0;
      v.push_back(std::stod(cell, &used));
      ok &= used == cell.size() || (used + 1 == cell.size() && cell.back() == '\r');
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!line.empty() && line.back() == ',') v.push_back(std::nan(""));
  return ok;
}

// The header and the last `tail` non-empty lines (all of them when tail is 0).
CsvTable parse_table(const std::string& path, std::size_t tail) {
  std::istringstream f(util::read_file_or_gz(path));
  CsvTable t;
  std::string line;
  if (!std::getline(f, line)) return t;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) t.header.push_back(line);
  std::vector<std::string> lines;
  std::size_t first_line = 2;
  while (std::getline(f, line))
    if (!line.empty()) lines.push_back(line);
  if (tail > 0 && lines.size() > tail + 1) {  // one more, in case the last was cut short
    first_line += lines.size() - tail - 1;
    lines.erase(lines.begin(), lines.end() - static_cast<std::ptrdiff_t>(tail + 1));
  }
  std::vector<double> v;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const bool ok = parse_row(lines[i], v);
    const bool last = i + 1 == lines.size();
    if (v.size() != t.header.size() || !ok) {
      if (last) break;  // a row cut short by a kill mid-append
      throw std::runtime_error(path + ":" + std::to_string(first_line + i) + ": expected " +
                               std::to_string(t.header.size()) + " numeric cells");
    }
    t.rows.push_back(v);
  }
  if (tail > 0 && t.rows.size() > tail) t.rows.erase(t.rows.begin());
  return t;
}

}  // namespace

CsvTable read_csv_table(const std::string& path) { return parse_table(path, 0); }

CsvTable read_csv_tail(const std::string& path, std::size_t rows) { return parse_table(path, std::max<std::size_t>(rows, 1)); }

}  // namespace kerb::util
