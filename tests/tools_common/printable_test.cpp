// Tests for printable (tools/common/printable.cpp): what error lines escape and what they keep.
#include "tools/common/printable.h"

#include <string>

#include <gtest/gtest.h>

namespace anim::tools {
namespace {

TEST(Printable, KeepsPrintableAsciiAndValidUtf8) {
  EXPECT_EQ(printable("anim-retime: error: in.gltf: /nodes/0: fine"), "anim-retime: error: in.gltf: /nodes/0: fine");
  EXPECT_EQ(printable("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\xa6\x8a"), "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\xa6\x8a");
  EXPECT_EQ(printable(""), "");
}

TEST(Printable, EscapesControlCharactersAndDel) {
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(printable("line\nnext\r\t\x1b[2J\x7f"), "line\\x0Anext\\x0D\\x09\\x1B[2J\\x7F");
}

TEST(Printable, EscapesInvalidUtf8ByteByByte) {
  EXPECT_EQ(printable("last read: '\x82'"), "last read: '\\x82'");
  EXPECT_EQ(printable("\xff\xfe"), "\\xFF\\xFE");
  EXPECT_EQ(printable("\xc3"), "\\xC3");                             // truncated sequence
  EXPECT_EQ(printable("\xc3(x"), "\\xC3(x");                         // bad continuation: the next byte is kept
  EXPECT_EQ(printable("\xc0\xaf"), "\\xC0\\xAF");                    // overlong '/'
  EXPECT_EQ(printable("\xe0\x80\xaf"), "\\xE0\\x80\\xAF");           // overlong, three bytes
  EXPECT_EQ(printable("\xed\xa0\x80"), "\\xED\\xA0\\x80");           // a UTF-16 surrogate
  EXPECT_EQ(printable("\xf4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80");  // past U+10FFFF
  EXPECT_EQ(printable("\xe2\x82"), "\\xE2\\x82");
}

TEST(Printable, EscapesC1ControlsAndBidiOverrides) {
  EXPECT_EQ(printable("\xc2\x85"), "\\xC2\\x85");  // NEL
  EXPECT_EQ(printable("ab\xe2\x80\xae"
                      "c"),
            "ab\\xE2\\x80\\xAEc");                            // RIGHT-TO-LEFT OVERRIDE
  EXPECT_EQ(printable("\xe2\x81\xa6x"), "\\xE2\\x81\\xA6x");  // LEFT-TO-RIGHT ISOLATE
  EXPECT_EQ(printable("\xc2\xa0"), "\xc2\xa0");               // NO-BREAK SPACE is printable
}

TEST(Printable, EscapedTextIsPrintableAsciiForAnyBytes) {
  std::string all;
  for (int b = 0; b < 256; ++b) all += static_cast<char>(b);
  const std::string out = printable(all);
  for (const char c : out) {
    const auto u = static_cast<unsigned char>(c);
    EXPECT_TRUE(u >= 0x20 && u < 0x7F) << static_cast<int>(u);
  }
}

}  // namespace
}  // namespace anim::tools
