#include "util/binary_io.h"

#include <cstring>
#include <stdexcept>
#include <vector>

namespace kerb::util {

void BinaryWriter::check(const std::string& what) const {
  if (!out_) throw std::runtime_error("writing " + what + " failed (disk full?)");
}

void BinaryReader::bytes(void* p, std::size_t n, const char* field) {
  if (!in_.read(static_cast<char*>(p), static_cast<std::streamsize>(n)))
    fail(std::string("truncated (while reading ") + field + ")");
  sum_ = fnv1a(p, n, sum_);
}

void BinaryReader::expect_magic(const std::string& magic, const std::string& bad_header_message) {
  std::vector<char> got(magic.size());
  if (!in_.read(got.data(), static_cast<std::streamsize>(got.size())) ||
      std::memcmp(got.data(), magic.data(), magic.size()) != 0)
    throw std::runtime_error(bad_header_message);
  sum_ = fnv1a(got.data(), got.size(), sum_);
}

void BinaryReader::finish() {
  std::uint64_t stored = 0;
  if (!in_.read(reinterpret_cast<char*>(&stored), sizeof stored)) fail("truncated (checksum missing)");
  if (stored != sum_) fail("corrupted (checksum mismatch)");
}

void BinaryReader::fail(const std::string& why) const { throw std::runtime_error(what_ + " is " + why); }

}  // namespace kerb::util
