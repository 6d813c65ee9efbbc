#include "util/csv_table.h"

#include "util/file_io.h"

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

CsvTable read_csv_table(const std::string& path) {
  std::istringstream f(util::read_file_or_gz(path));
  CsvTable t;
  std::string line;
  if (!std::getline(f, line)) return t;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) t.header.push_back(line);
  std::vector<std::string> lines;
  while (std::getline(f, line))
    if (!line.empty()) lines.push_back(line);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::vector<double> v;
    std::stringstream ss(lines[i]);
    bool bad = false;
    for (std::string cell; std::getline(ss, cell, ',');) {
      try {
        std::size_t used = 0;
        v.push_back(std::stod(cell, &used));
        bad |= used != cell.size();
      } catch (const std::exception&) {
        bad = true;
      }
    }
    const bool last = i + 1 == lines.size();
    if (v.size() != t.header.size() || bad) {
      if (last) break;  // a row cut short by a kill mid-append
      throw std::runtime_error(path + ":" + std::to_string(i + 2) + ": expected " + std::to_string(t.header.size()) +
                               " numeric cells");
    }
    t.rows.push_back(std::move(v));
  }
  return t;
}

}  // namespace kerb::util
