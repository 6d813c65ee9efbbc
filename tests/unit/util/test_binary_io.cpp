// The binary reader/writer: what is written reads back, the checksum catches a flipped bit, and a
// reader names its file and the field it was reading when the data ran out.
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "util/binary_io.h"

using namespace kerb::util;

namespace {

std::string sample() {
  std::ostringstream out;
  BinaryWriter w(out);
  w.bytes("MAGIC123", 8);
  w.pod(std::uint32_t{7});
  w.str("hello");
  w.str<std::uint32_t>("short");
  w.pod(2.5);
  w.finish("the sample");
  return out.str();
}

struct Sample {
  std::uint32_t version = 0;
  std::string greeting, word;
  double value = 0;
};

// Reads a sample into out; returns the error, or "" when it read.
std::string read_error(const std::string& blob, Sample* out = nullptr) {
  std::istringstream in(blob);
  BinaryReader r(in, "sample file");
  Sample s;
  try {
    r.expect_magic("MAGIC123", "not a sample");
    s.version = r.pod<std::uint32_t>("version");
    s.greeting = r.str("greeting", 64);
    s.word = r.str<std::uint32_t>("word", 64);
    s.value = r.pod<double>("value");
    r.finish();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  if (out) *out = s;
  return "";
}

}  // namespace

TEST(BinaryIo, RoundTrips) {
  Sample s;
  ASSERT_EQ(read_error(sample(), &s), "");
  EXPECT_EQ(s.version, 7u);
  EXPECT_EQ(s.greeting, "hello");
  EXPECT_EQ(s.word, "short");
  EXPECT_EQ(s.value, 2.5);
}

TEST(BinaryIo, LayoutIsNativePodsAndLengthPrefixedStrings) {
  // 8 magic + 4 version + (8 + 5) + (4 + 5) + 8 double + 8 checksum
  EXPECT_EQ(sample().size(), 8u + 4 + 13 + 9 + 8 + 8);
}

TEST(BinaryIo, ErrorsNameTheFileAndTheField) {
  const std::string blob = sample();
  EXPECT_EQ(read_error("WRONGMAG" + blob.substr(8)), "not a sample");
  EXPECT_EQ(read_error(blob.substr(0, 14)), "sample file is truncated (while reading greeting)");
  EXPECT_EQ(read_error(blob.substr(0, blob.size() - 4)), "sample file is truncated (checksum missing)");
  std::string flipped = blob;
  flipped[21] ^= 1;  // inside "hello"
  EXPECT_EQ(read_error(flipped), "sample file is corrupted (checksum mismatch)");
  std::string huge = blob;
  huge[12] = '\x7f';  // the greeting's length
  EXPECT_EQ(read_error(huge), "sample file is corrupted (greeting length)");
}
