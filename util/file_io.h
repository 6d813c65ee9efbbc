#pragma once
// Whole-file writes that never leave a half-written file behind: write to PATH.tmp, flush, check,
// rename over PATH. A full disk or a missing directory is a std::runtime_error naming the path.
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace kerb::util {

void write_file_atomic(const std::string& path, const std::string& content);
// The same for content too large to hold twice (a replay buffer): write() streams it into PATH.tmp.
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write);
std::string read_file(const std::string& path);
// The file's text, or, when it is missing and FILE.gz exists, that file's decompressed text (a
// finished long run's logs are kept gzipped). Throws std::runtime_error naming both paths.
std::string read_file_or_gz(const std::string& path);

// One line of a CSV file, split at commas, each cell stripped of spaces and a trailing \r.
std::vector<std::string> split_csv_line(const std::string& line);

}  // namespace kerb::util
