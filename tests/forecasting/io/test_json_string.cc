// The one JSON string escaper (motron/io/json_string.h): every escape RFC 8259 requires, exactly
// as written, and bytes it must leave alone (printable ASCII, DEL, UTF-8 sequences).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "motron/io/json_string.h"
#include "motron/io/number_text.h"

namespace motron {
namespace {

TEST(JsonString, PlainTextIsOnlyQuoted) {
  EXPECT_EQ(json_string(""), "\"\"");
  EXPECT_EQ(json_string("walk_1 a/b.bvh"), "\"walk_1 a/b.bvh\"");
}

TEST(JsonString, QuoteAndBackslashAreEscaped) {
  EXPECT_EQ(json_string("a\"b"), "\"a\\\"b\"");
  EXPECT_EQ(json_string("C:\\clips\\"), "\"C:\\\\clips\\\\\"");
  EXPECT_EQ(json_string("\\\""), "\"\\\\\\\"\"");
}

TEST(JsonString, ShortEscapesForTheirFiveControlCharacters) {
  EXPECT_EQ(json_string("a\nb"), "\"a\\nb\"");
  EXPECT_EQ(json_string("a\tb"), "\"a\\tb\"");
  EXPECT_EQ(json_string("a\rb"), "\"a\\rb\"");
  EXPECT_EQ(json_string("a\bb"), "\"a\\bb\"");
  EXPECT_EQ(json_string("a\fb"), "\"a\\fb\"");
}

TEST(JsonString, OtherControlCharactersAsUnicodeEscapes) {
  EXPECT_EQ(json_string(std::string(1, '\0')), "\"\\u0000\"");
  EXPECT_EQ(json_string("\x01"), "\"\\u0001\"");
  EXPECT_EQ(json_string("\x0b"), "\"\\u000b\"");
  EXPECT_EQ(json_string("\x1b[0m"), "\"\\u001b[0m\"");
  EXPECT_EQ(json_string("\x1f"), "\"\\u001f\"");
  // Every character below U+0020 is escaped, nothing at or above it (but " and \).
  for (int c = 0; c < 0x80; ++c) {
    const std::string out = json_string(std::string(1, char(c)));
    if (c < 0x20)
      EXPECT_EQ(out[1], '\\') << c;
    else if (c != '"' && c != '\\')
      EXPECT_EQ(out, "\"" + std::string(1, char(c)) + "\"") << c;
  }
}

TEST(JsonString, Utf8BytesPassThroughUnchanged) {
  const std::string utf8 = "Gr\xc3\xbc\xc3\x9f \xe2\x86\x92 \xf0\x9f\x9a\xb6";  // Grüß → 🚶
  EXPECT_EQ(json_string(utf8), "\"" + utf8 + "\"");
  EXPECT_EQ(json_string("\x7f"), "\"\x7f\"");  // DEL needs no escape
}

// The one number format (number_text.h): printf's %.Ng, NaN of either sign as "nan".
TEST(FormatG, SignificantDigitsAndNan) {
  EXPECT_EQ(format_g(1.0 / 3.0, 9), "0.333333333");
  EXPECT_EQ(format_g(0.1, 9), "0.1");
  EXPECT_EQ(format_g(static_cast<double>(0.1f), 9), "0.100000001");  // a float round-trips
  EXPECT_EQ(format_g(123456789.0, 6), "1.23457e+08");
  EXPECT_EQ(format_g(-2.5e-10, 6), "-2.5e-10");
  EXPECT_EQ(format_g(0.0, 9), "0");
  EXPECT_EQ(format_g(std::numeric_limits<double>::quiet_NaN(), 9), "nan");
  EXPECT_EQ(format_g(-std::numeric_limits<double>::quiet_NaN(), 6), "nan");
  EXPECT_EQ(format_g(-std::numeric_limits<double>::infinity(), 9), "-inf");
}

}  // namespace
}  // namespace motron
