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

// The header and the last `tail` non-empty lines (all of them when tail is 0). With a tail only the
// end of the text is split: a progress poll reads a long run's updates.csv every few seconds.
CsvTable parse_table(const std::string& path, std::size_t tail) {
  const std::string text = util::read_file_or_gz(path);
  CsvTable t;
  const std::size_t header_end = text.find('\n');  // the '\n' before the body
  std::stringstream header(text.substr(0, header_end));
  for (std::string cell; std::getline(header, cell, ',');) t.header.push_back(cell);
  if (header_end == std::string::npos) return t;
  // The '\n' before the first line to parse: for a tail, before the last tail + 1 non-empty lines
  // (one more, in case the last was cut short).
  std::size_t start = header_end;
  for (std::size_t pos = text.size(), found = 0; tail > 0 && pos > header_end && found <= tail; pos = start) {
    start = text.rfind('\n', pos - 1);
    if (pos - start > 1) ++found;
  }
  std::istringstream body(text.substr(start + 1));
  std::size_t number = 2 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(start), '\n'));
  std::vector<std::pair<std::size_t, std::string>> lines;
  for (std::string line; std::getline(body, line); ++number)
    if (!line.empty()) lines.emplace_back(number, line);
  std::vector<double> v;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const bool ok = parse_row(lines[i].second, v);
    if (v.size() != t.header.size() || !ok) {
      if (i + 1 == lines.size()) break;  // a row cut short by a kill mid-append
      throw std::runtime_error(path + ":" + std::to_string(lines[i].first) + ": expected " +
                               std::to_string(t.header.size()) + " numeric cells");
    }
    t.rows.push_back(v);
  }
  if (tail > 0 && t.rows.size() > tail) t.rows.erase(t.rows.begin(), t.rows.end() - static_cast<std::ptrdiff_t>(tail));
  return t;
}

}  // namespace

CsvTable read_csv_table(const std::string& path) { return parse_table(path, 0); }

CsvTable read_csv_tail(const std::string& path, std::size_t rows) { return parse_table(path, std::max<std::size_t>(rows, 1)); }

}  // namespace kerb::util
