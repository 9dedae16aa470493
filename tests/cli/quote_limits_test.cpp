// SPDX-License-Identifier: GPL-2.0-or-later
// sift::io::printable/quoted (what error messages echo) and the memory limit check.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "sift/io/error.hpp"
#include "sift/io/limits.hpp"
#include "sift/io/quote.hpp"

namespace {

using sift::io::printable;
using sift::io::quoted;
using testing::HasSubstr;

TEST(Printable, EscapesControlBytesAndKeepsUtf8) {
  EXPECT_EQ(printable("plain text 1.5e3"), "plain text 1.5e3");
  EXPECT_EQ(printable("\x1b[2J\rX\n\t"), "\\x1b[2J\\rX\\n\\t");
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");  // a NUL no longer cuts the text
  EXPECT_EQ(printable("\x7f"), "\\x7f");
  EXPECT_EQ(printable("\xce\xbcm \xe2\x86\x92 \xf0\x9f\x94\x8a"),
            "\xce\xbcm \xe2\x86\x92 \xf0\x9f\x94\x8a");     // µm → and a 4-byte emoji pass
  EXPECT_EQ(printable("\xff\xc3"), "\\xff\\xc3");           // invalid and truncated sequences
  EXPECT_EQ(printable("\xc0\xaf"), "\\xc0\\xaf");           // overlong '/'
  EXPECT_EQ(printable("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a UTF-16 surrogate
  EXPECT_EQ(printable("\xc2\x9b"
                      "2J \xc2\xa0"),
            "\\xc2\\x9b2J \xc2\xa0");  // C1 CSI; NBSP passes
  // The output never holds a byte below 0x20: nothing a terminal interprets.
  std::string all;
  for (int c = 0; c < 256; ++c) all += static_cast<char>(c);
  for (const char c : printable(all)) EXPECT_GE(static_cast<unsigned char>(c), 0x20U);
}

TEST(Quoted, TruncatesLongInputAtACharacterBoundary) {
  EXPECT_EQ(quoted("x"), "'x'");
  EXPECT_EQ(quoted(std::string(100, 'a'), 10), "'aaaaaaaaaa'...");
  // 'µ' is two bytes; a cut at 3 bytes of "aµµ" falls inside the second µ and backs off.
  EXPECT_EQ(quoted("a\xce\xbc\xce\xbc", 4), "'a\xce\xbc'...");
}

TEST(MemoryLimit, RefusesEstimatesAboveTheLimitAndStatesIt) {
  const auto old = sift::io::memory_limit();
  sift::io::set_memory_limit(std::uint64_t{1} << 20);  // 1 MiB
  EXPECT_NO_THROW(sift::io::check_memory(1e6, "small"));
  try {
    sift::io::check_memory(3.2e9, "--frame 100000000", "use a shorter frame");
    ADD_FAILURE() << "3.2 GB passed a 1 MiB limit";
  } catch (const sift::io::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("--frame 100000000 needs about 3.2 GB"));
    EXPECT_THAT(e.what(), HasSubstr("1.0 MB memory limit (--max-memory); use a shorter frame"));
  }
  EXPECT_THROW(sift::io::check_memory(std::numeric_limits<double>::quiet_NaN(), "nan"),
               sift::io::Error);
  EXPECT_THROW(sift::io::check_memory(std::numeric_limits<double>::infinity(), "inf"),
               sift::io::Error);
  sift::io::set_memory_limit(old);
  EXPECT_EQ(sift::io::format_bytes(512), "512 B");
  EXPECT_EQ(sift::io::format_bytes(4.0 * (1ULL << 30)), "4.3 GB");
}

}  // namespace
