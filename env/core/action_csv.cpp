#include "env/core/action_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "util/file_io.h"

namespace kerb::env {
namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

std::string at(const std::string& path, int line) { return path + ":" + std::to_string(line) + ": "; }

double parse_cell(const std::string& cell, ActionCell kind, const std::string& where, const std::string& column) {
  const std::string what = where + column + " = '" + cell + "'";
  if (cell.empty()) throw std::runtime_error(what + " is empty; every step needs a value");
  char* end = nullptr;
  errno = 0;
  if (kind == ActionCell::kInteger) {
    const long v = std::strtol(cell.c_str(), &end, 10);
    if (*end != '\0') throw std::runtime_error(what + " is not an integer action index");
    if (errno == ERANGE || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      throw std::runtime_error(what + " is out of range for an action index");
    return static_cast<double>(v);
  }
  const double v = kind == ActionCell::kFloat32 ? static_cast<double>(std::strtof(cell.c_str(), &end))
                                                : std::strtod(cell.c_str(), &end);
  if (*end != '\0') throw std::runtime_error(what + " is not a number");
  if (!std::isfinite(v))
    throw std::runtime_error(what + (errno == ERANGE ? " is out of range" : " is not finite") + "; actions must be finite");
  return v;
}

}  // namespace

std::vector<std::vector<double>> parse_action_csv(const std::string& text, const std::string& path,
                                                  const std::vector<std::string>& columns, ActionCell cell,
                                                  const std::string& header_hint) {
  std::istringstream f(text);
  std::string line;
  if (!std::getline(f, line))
    throw std::runtime_error(path + ": empty file; expected a header line " + joined(columns));
  if (util::split_csv_line(line) != columns)
    throw std::runtime_error(at(path, 1) + "header must be '" + joined(columns) + "'" + header_hint + ", got '" + line + "'");
  std::vector<std::vector<double>> rows;
  for (int lineno = 2; std::getline(f, line); ++lineno) {
    if (line.empty() || line == "\r") continue;
    const auto cells = util::split_csv_line(line);
    if (cells.size() != columns.size())
      throw std::runtime_error(at(path, lineno) + "expected " + std::to_string(columns.size()) + " values, got " +
                               std::to_string(cells.size()));
    std::vector<double> row(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) row[i] = parse_cell(cells[i], cell, at(path, lineno), columns[i]);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<std::vector<double>> read_action_csv(const std::string& path, const std::vector<std::string>& columns,
                                                 ActionCell cell, const std::string& header_hint) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open actions file '" + path + "'");
  std::ostringstream text;
  text << f.rdbuf();
  return parse_action_csv(text.str(), path, columns, cell, header_hint);
}

}  // namespace kerb::env
