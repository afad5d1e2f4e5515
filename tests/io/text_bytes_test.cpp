// io/text_bytes: the strict UTF-8 check against an independent decoder, glibc's iconv (UTF-8 to
// UTF-32LE), on the boundary cases of RFC 3629 and on random byte strings; the offset reported
// must be where iconv stops (EILSEQ: an invalid sequence, EINVAL: one cut off by the end).
// Seen failing (both agreement tests) with E0's second byte allowed from 80 (overlong forms
// accepted) and with a sequence cut off by the end accepted.
#include <gtest/gtest.h>

#include <iconv.h>

#include <random>
#include <string>
#include <vector>

#include "io/text_bytes.hpp"

namespace ofc {
namespace {

/// iconv's verdict: npos if all of `s` converts, else the offset of the sequence it stops at.
std::size_t iconv_first_invalid(const std::string& s) {
  iconv_t cd = iconv_open("UTF-32LE", "UTF-8");
  EXPECT_NE(cd, reinterpret_cast<iconv_t>(-1));
  std::vector<char> out(4 * s.size() + 16);
  char* in = const_cast<char*>(s.data());
  std::size_t in_left = s.size();
  char* o = out.data();
  std::size_t out_left = out.size();
  const std::size_t r = iconv(cd, &in, &in_left, &o, &out_left);
  iconv_close(cd);
  if (r != static_cast<std::size_t>(-1)) return std::string::npos;
  return static_cast<std::size_t>(in - s.data());
}

TEST(TextBytes, Rfc3629BoundariesAgreeWithIconv) {
  const std::vector<std::string> cases = {"plain ascii",
                                          "\xC2\x80",
                                          "\xDF\xBF",
                                          "\xE0\xA0\x80",
                                          "\xEF\xBF\xBF",
                                          "\xF0\x90\x80\x80",
                                          "\xF4\x8F\xBF\xBF",  // valid
                                          "\xC0\xAF",
                                          "\xC1\xBF",
                                          "\xE0\x9F\xBF",
                                          "\xF0\x8F\xBF\xBF",  // overlong
                                          "\xED\xA0\x80",
                                          "\xED\xBF\xBF",  // surrogates
                                          "\xF4\x90\x80\x80",
                                          "\xF5\x80\x80\x80",
                                          "\xFF",
                                          "\xFE",  // above U+10FFFF, never used
                                          "\x80",
                                          "ab\xBF",
                                          "\xC2",
                                          "x\xE0\xA0",
                                          "\xF0\x90\x80",  // lone continuation, truncated
                                          "\xC2\x41",
                                          "\xE1\x80\x41",
                                          "<pare\xFF\xFFnt link=\"b\"/>"};
  for (const std::string& s : cases) EXPECT_EQ(io::first_invalid_utf8(s), iconv_first_invalid(s)) << io::printable(s);
  EXPECT_EQ(io::first_invalid_utf8(""), std::string::npos);
}

TEST(TextBytes, RandomBytesAgreeWithIconv) {
  // 20000 strings of 1-12 bytes drawn mostly from the bytes that matter (80-FF, and ASCII), so
  // every branch (each lead range, each second-byte range, truncation) is hit many times.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> len(1, 12), byte(0, 255), pick(0, 3);
  int invalid = 0;
  for (int k = 0; k < 20000; ++k) {
    std::string s;
    const int n = len(rng);
    for (int i = 0; i < n; ++i) s += static_cast<char>(pick(rng) == 0 ? 'a' : 0x80 + byte(rng) % 128);
    const std::size_t expected = iconv_first_invalid(s);
    invalid += expected != std::string::npos;
    ASSERT_EQ(io::first_invalid_utf8(s), expected) << io::printable(s);
  }
  EXPECT_GT(invalid, 1000);  // the draw exercised the invalid paths
}

TEST(TextBytes, LineAndColumnAndPrintable) {
  EXPECT_EQ(io::line_and_column("ab\ncd\nef", 7), "line 3, column 2");
  EXPECT_EQ(io::line_and_column("abc", 0), "line 1, column 1");
  EXPECT_EQ(io::printable("a\xFF\n"), "a\\xFF\\x0A");
}

}  // namespace
}  // namespace ofc
