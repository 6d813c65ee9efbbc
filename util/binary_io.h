#pragma once
// The one binary reader/writer of Kerb's state files (checkpoints, optimizer state, weights, env
// replay state): native-endian PODs, byte runs and length-prefixed strings, with a running FNV-1a
// checksum of everything passed through. A reader names its file or section in every error, so a
// truncated or corrupted file says what it is and where it broke.
#include <cstddef>
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>

#include "util/checksum.h"

namespace kerb::util {

class BinaryWriter {
 public:
  explicit BinaryWriter(std::ostream& out) : out_(out) {}
  void bytes(const void* p, std::size_t n) {
    out_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    sum_ = fnv1a(p, n, sum_);
  }
  template <class T>
  void pod(const T& v) {
    bytes(&v, sizeof v);
  }
  template <class Len = std::uint64_t>  // the length prefix's type
  void str(const std::string& s) {
    pod(static_cast<Len>(s.size()));
    bytes(s.data(), s.size());
  }
  std::uint64_t checksum() const { return sum_; }
  // Appends the checksum of what came before (not itself summed); throws if any write failed.
  void finish(const std::string& what) {
    const std::uint64_t s = sum_;
    out_.write(reinterpret_cast<const char*>(&s), sizeof s);
    check(what);
  }
  void check(const std::string& what) const;  // throws "writing WHAT failed (disk full?)"

 private:
  std::ostream& out_;
  std::uint64_t sum_ = kFnvOffset;
};

class BinaryReader {
 public:
  // what: the name errors use ("optimizer state", "weights file", ...).
  BinaryReader(std::istream& in, std::string what) : in_(in), what_(std::move(what)) {}
  void bytes(void* p, std::size_t n, const char* field);
  template <class T>
  T pod(const char* field) {
    T v{};
    bytes(&v, sizeof v, field);
    return v;
  }
  template <class T>
  void get(T& v, const char* field) {
    bytes(&v, sizeof v, field);
  }
  template <class Len = std::uint64_t>
  std::string str(const char* field, std::size_t max_len) {
    const auto n = pod<Len>(field);
    if (n > max_len) fail(std::string("corrupted (") + field + " length)");
    std::string s(static_cast<std::size_t>(n), '\0');
    bytes(s.data(), s.size(), field);
    return s;
  }
  // Reads magic.size() bytes and throws bad_header_message unless they are magic.
  void expect_magic(const std::string& magic, const std::string& bad_header_message);
  // Reads the stored checksum and compares it with what was read so far.
  void finish();
  [[noreturn]] void fail(const std::string& why) const;  // "WHAT is WHY"
  std::istream& stream() { return in_; }

 private:
  std::istream& in_;
  std::string what_;
  std::uint64_t sum_ = kFnvOffset;
};

}  // namespace kerb::util
