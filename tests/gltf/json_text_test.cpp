// The fast JSON reader and writer against nlohmann: the same DOM (types, key order, bits) or no
// answer from the reader, and the same bytes from the writer, on every shared asset, on hand-picked
// edge cases and on generated and mutated documents.
#include "libanim/gltf/json_text.h"

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/core/limits.h"
#include "support/assets.h"

namespace anim {
namespace {

std::span<const std::uint8_t> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

std::optional<Json> nlohmann_parse(const std::string& text) {
  try {
    return Json::parse(text);
  } catch (const Json::exception&) {
    return std::nullopt;
  }
}

// The reader's contract on one text: no answer, or nlohmann's DOM; no answer where nlohmann refuses.
// Returns whether the fast path answered.
bool check_text(const std::string& text) {
  const auto fast = read_json_fast(bytes_of(text));
  if (!fast) return false;
  const auto slow = nlohmann_parse(text);
  EXPECT_TRUE(slow.has_value()) << "the fast reader took what nlohmann refuses: " << text;
  if (slow) {
    EXPECT_TRUE(identical_json(*fast, *slow)) << "different DOMs for: " << text;
  }
  return true;
}

std::string json_chunk(const Bytes& glb) {
  std::uint32_t length = 0;
  std::memcpy(&length, glb.data() + 12, 4);
  return std::string(reinterpret_cast<const char*>(glb.data()) + 20, length);
}

TEST(JsonText, IdenticalJsonTellsWhatEqualityDoesNot) {
  EXPECT_TRUE(identical_json(Json::parse(R"({"a":[1,-1,0.5,"s",null,true]})"),
                             Json::parse(R"({"a":[1,-1,0.5,"s",null,true]})")));
  EXPECT_FALSE(identical_json(Json(1u), Json(1.0)));
  EXPECT_FALSE(identical_json(Json(1u), Json(std::int64_t{1})));
  EXPECT_FALSE(identical_json(Json(0.0), Json(-0.0)));
  EXPECT_FALSE(identical_json(Json::parse(R"({"a":1,"b":2})"), Json::parse(R"({"b":2,"a":1})")));
  EXPECT_FALSE(identical_json(Json::parse("[1,2]"), Json::parse("[1,2,3]")));
  EXPECT_EQ(Json(1u), Json(1.0));  // what nlohmann's == says
}

TEST(JsonText, EveryAssetReadsFastAndWritesAsNlohmannDoes) {
  int files = 0;
  for (const auto& path : test::all_shared_assets()) {
    const Bytes bytes = test::read_bytes(path);
    const std::string text = path.extension() == ".glb" ? json_chunk(bytes) : std::string(bytes.begin(), bytes.end());
    // GLB JSON chunks end in padding spaces, which JSON allows.
    EXPECT_TRUE(check_text(text)) << path << " fell back to nlohmann";
    const Json j = Json::parse(text);
    EXPECT_EQ(json_text(j), j.dump()) << path;
    EXPECT_EQ(json_text(j, 2), j.dump(2)) << path;
    ++files;
  }
  EXPECT_GT(files, 20);
}

TEST(JsonText, EdgeCasesAreReadAsNlohmannReadsThem) {
  const std::vector<std::string> taken = {"0",
                                          "-0",
                                          "1",
                                          "-1",
                                          "18446744073709551615",
                                          "-9223372036854775808",
                                          "0.5",
                                          "-0.0",
                                          "1e5",
                                          "1E+5",
                                          "1e-5",
                                          "2.2250738585072014e-308",
                                          "4.9e-324",
                                          "1.7976931348623157e308",
                                          "123456789012345678901234.5",
                                          R"("")",
                                          R"("a\"b\\c\/d\b\f\n\r\t")",
                                          R"("\u0000\u001f\u00e9\u20AC\ud83d\ude00")",
                                          "\"caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80\"",
                                          "true",
                                          "false",
                                          "null",
                                          "[]",
                                          "{}",
                                          " [ 1 , [ ] , { } ] \n\t\r",
                                          R"({"b":1,"a":[true,null,{"c":"d"}]})",
                                          R"({"accessors":[{"min":[-1.5,0,2e-7],"max":[1,2,3]}]})"};
  for (const std::string& text : taken) EXPECT_TRUE(check_text(text)) << "no fast answer for " << text;

  // nlohmann refuses these; the reader must too.
  const std::vector<std::string> refused = {"",
                                            " ",
                                            "01",
                                            "-",
                                            "1.",
                                            ".5",
                                            "1e",
                                            "1e+",
                                            "+1",
                                            "[1,]",
                                            "{\"a\":1,}",
                                            "{\"a\"}",
                                            "{a:1}",
                                            "[1 2]",
                                            "\"abc",
                                            "\"a\x01\"",
                                            R"("\x")",
                                            R"("\u12")",
                                            R"("\ud800")",
                                            R"("\udc00")",
                                            R"("\ud800\u0041")",
                                            "\"\xC0\xAF\"",
                                            "\"\xED\xA0\x80\"",
                                            "\"\xF4\x90\x80\x80\"",
                                            "\"\x80\"",
                                            "tru",
                                            "nul",
                                            "[1]x",
                                            "{} {}",
                                            "NaN",
                                            "Infinity",
                                            "[-]",
                                            "// c\n1",
                                            "1e400"};
  for (const std::string& text : refused) {
    EXPECT_FALSE(read_json_fast(bytes_of(text)).has_value()) << "took " << text;
    EXPECT_FALSE(nlohmann_parse(text).has_value()) << "the case is not one nlohmann refuses: " << text;
  }
}

TEST(JsonText, WhatTheReaderLeavesToNlohmannStillParsesThroughParseJsonText) {
  // Valid JSON the fast path declines: duplicate keys, integers past 64 bits, floats out of range,
  // a byte order mark. parse_json_text still gives nlohmann's DOM.
  const std::vector<std::string> declined = {R"({"a":1,"b":2,"a":3})", "18446744073709551616", "-9223372036854775809",
                                             "1e-400", "\xEF\xBB\xBF{}"};
  for (const std::string& text : declined) {
    EXPECT_FALSE(read_json_fast(bytes_of(text)).has_value()) << text;
    auto parsed = parse_json_text(bytes_of(text));
    ASSERT_TRUE(parsed.has_value()) << text;
    EXPECT_TRUE(identical_json(*parsed, Json::parse(text))) << text;
  }
  // Duplicates in a large object are found too (the sorted check).
  std::string big = "{";
  for (int i = 0; i < 40; ++i) big += "\"k" + std::to_string(i) + "\":" + std::to_string(i) + ",";
  EXPECT_TRUE(check_text(big + "\"z\":0}"));
  EXPECT_FALSE(read_json_fast(bytes_of(big + "\"k7\":0}")).has_value());
}

TEST(JsonText, NestingPastTheLimitIsLeftToTheDepthCheck) {
  const std::string deep_ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  const std::string too_deep = std::string(kMaxJsonDepth + 1, '[') + std::string(kMaxJsonDepth + 1, ']');
  EXPECT_TRUE(check_text(deep_ok));
  EXPECT_FALSE(read_json_fast(bytes_of(too_deep)).has_value());
  auto parsed = parse_json_text(bytes_of(too_deep));
  ASSERT_FALSE(parsed.has_value());
  EXPECT_NE(parsed.error().message.find("nests deeper than"), std::string::npos) << parsed.error().message;
}

TEST(JsonText, TheWriterFormatsEveryKindOfValueAsDump) {
  Json j = Json::object();
  j["floats"] = {0.0, -0.0, 1.0, 0.1, 1e-7, 1e21, 1e15, 123456789.125, -2.5e-300, 3.4028234663852886e38};
  j["odd floats"] = {std::nan(""), INFINITY, -INFINITY};  // dump writes null
  j["ints"] = {std::int64_t{-1}, std::int64_t{std::numeric_limits<std::int64_t>::min()},
               std::uint64_t{std::numeric_limits<std::uint64_t>::max()}, 0u};
  j["strings"] = {"", "plain", "q\"b\\s", "ctl\x01\x1f\x7f", "tab\tnl\n", "caf\xC3\xA9"};
  j["empty"] = {Json::object(), Json::array()};
  j["nested"] = {{"a", {{"b", {1, 2, {{"c", nullptr}}}}}}, {"t", true}, {"f", false}};
  for (const int indent : {-1, 0, 1, 2, 4}) EXPECT_EQ(json_text(j, indent), j.dump(indent)) << indent;

  // Invalid UTF-8 in a string throws, as dump does (the writer's caller reports it).
  const Json bad = {{"name", "\xFF"}};
  EXPECT_THROW((void)bad.dump(), Json::exception);
  EXPECT_THROW((void)json_text(bad), Json::exception);
}

// A random DOM of every value kind, with strings drawn from a small alphabet of awkward characters.
Json random_value(std::mt19937& rng, int depth) {
  std::uniform_int_distribution<int> kind(0, depth > 4 ? 5 : 7);
  const auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  const auto random_string = [&] {
    static const std::vector<std::string> pieces = {
        "a",    "Z",    " ", "\"", "\\", "/", "\n", "\x01", "\xC3\xA9", "\xE2\x82\xAC", "\xF0\x9F\x98\x80",
        "\x7f", "name", "0"};
    std::string s;
    for (int i = pick(6); i > 0; --i) s += pieces[pick(static_cast<int>(pieces.size()))];
    return s;
  };
  switch (kind(rng)) {
    case 0:
      return nullptr;
    case 1:
      return pick(2) == 1;
    case 2:
      return std::uint64_t{rng()} << pick(33);
    case 3:
      return -static_cast<std::int64_t>(rng() >> pick(32));
    case 4: {
      const double mantissa = std::uniform_real_distribution<double>(-1, 1)(rng);
      return std::ldexp(mantissa, pick(200) - 100);
    }
    case 5:
      return random_string();
    case 6: {
      Json a = Json::array();
      for (int i = pick(5); i > 0; --i) a.push_back(random_value(rng, depth + 1));
      return a;
    }
    default: {
      Json o = Json::object();
      for (int i = pick(5); i > 0; --i) o[random_string() + std::to_string(i)] = random_value(rng, depth + 1);
      return o;
    }
  }
}

TEST(JsonText, GeneratedAndMutatedDocumentsAgreeWithNlohmann) {
  std::mt19937 rng(20261215);
  int fast_answers = 0, mutations_taken = 0;
  for (int doc = 0; doc < 300; ++doc) {
    const Json j = random_value(rng, 0);
    for (const int indent : {-1, 2}) {
      const std::string text = j.dump(indent);
      EXPECT_EQ(json_text(j, indent), text);
      // (Compared with nlohmann's reading of the text, not with j: "0" reads back unsigned.)
      ASSERT_TRUE(check_text(text)) << text;
      ++fast_answers;
      // One-byte mutations: the fast reader answers only where nlohmann answers the same.
      for (int m = 0; m < 8 && !text.empty(); ++m) {
        std::string mutated = text;
        const std::size_t at = std::uniform_int_distribution<std::size_t>(0, text.size() - 1)(rng);
        static const char kBytes[] = "{}[],:\"\\0123456789.eE+-tfnu \x01\x80\xC3";
        mutated[at] = kBytes[std::uniform_int_distribution<std::size_t>(0, sizeof kBytes - 2)(rng)];
        mutations_taken += check_text(mutated) ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(fast_answers, 600);
  EXPECT_GT(mutations_taken, 100);  // the mutation check compared real answers, not only refusals
}

}  // namespace
}  // namespace anim
