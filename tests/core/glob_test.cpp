// glob_match: the documented syntax case by case, agreement with POSIX fnmatch on generated patterns
// (fixed seed), and names long enough that a backtracking matcher would not finish; star_spans (the
// pair rules' matcher): its spans against a backtracking oracle, and its work on a megabyte name.
#include "libanim/core/glob.h"

#include <fnmatch.h>

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace anim {
namespace {

bool fnmatch_says(const std::string& pattern, const std::string& text) {
  return ::fnmatch(pattern.c_str(), text.c_str(), 0) == 0;
}

TEST(Glob, StarsAndQuestionMarks) {
  EXPECT_TRUE(glob_match("b_Leg*", "b_Leg_L"));
  EXPECT_TRUE(glob_match("b_Leg*", "b_Leg"));
  EXPECT_TRUE(glob_match("*", ""));
  EXPECT_TRUE(glob_match("**", "x"));
  EXPECT_TRUE(glob_match("*_L", "b_Arm_L"));
  EXPECT_TRUE(glob_match("b_*_*_L", "b_Arm_Upper_L"));
  EXPECT_TRUE(glob_match("?_Neck", "b_Neck"));
  EXPECT_TRUE(glob_match("*?", "a"));
  EXPECT_FALSE(glob_match("*?", ""));
  EXPECT_FALSE(glob_match("b_Leg*", "a_Leg"));
  EXPECT_FALSE(glob_match("Neck", "neck"));  // case matters
  EXPECT_FALSE(glob_match("a*a", "a"));      // the two runs may not overlap
  EXPECT_FALSE(glob_match("", "a"));
  EXPECT_TRUE(glob_match("", ""));
}

TEST(Glob, BracketExpressions) {
  EXPECT_TRUE(glob_match("[LR]_hand", "R_hand"));
  EXPECT_FALSE(glob_match("[LR]_hand", "C_hand"));
  EXPECT_TRUE(glob_match("joint[0-9]", "joint7"));
  EXPECT_FALSE(glob_match("joint[0-9]", "jointx"));
  EXPECT_TRUE(glob_match("[!x]", "y"));
  EXPECT_FALSE(glob_match("[!x]", "x"));
  EXPECT_TRUE(glob_match("[^x]", "y"));
  EXPECT_TRUE(glob_match("[]]", "]"));
  EXPECT_TRUE(glob_match("[!]]", "a"));
  EXPECT_FALSE(glob_match("[!]]", "]"));
  EXPECT_TRUE(glob_match("[a-]", "-"));
  EXPECT_TRUE(glob_match("[[:digit:]]*", "7up"));
  EXPECT_FALSE(glob_match("[[:upper:]]", "a"));
  EXPECT_TRUE(glob_match("[[=a=]]", "a"));
  EXPECT_TRUE(glob_match("[[.-.]]", "-"));
  EXPECT_FALSE(glob_match("[z-a]", "m"));  // an empty range
}

TEST(Glob, EscapesAndMalformedPatterns) {
  EXPECT_TRUE(glob_match("\\*", "*"));
  EXPECT_FALSE(glob_match("\\*", "a"));
  EXPECT_TRUE(glob_match("[\\]]", "]"));
  EXPECT_FALSE(glob_match("a\\", "a\\"));  // a lone trailing backslash matches nothing (as fnmatch)
  EXPECT_TRUE(glob_match("[ab", "[ab"));   // an unterminated '[' is an ordinary byte
  EXPECT_FALSE(glob_match("[ab", "a"));
  EXPECT_FALSE(glob_match("[a-", "a"));
  EXPECT_FALSE(glob_match("[[:nosuchclass:]]", "a"));
  EXPECT_TRUE(glob_match("[a[:nosuchclass:]]", "a"));  // members before it still match
  EXPECT_TRUE(glob_match("[a[.ab.]]", "a"));
  EXPECT_FALSE(glob_match("[a[.ab.]]", "b"));
  EXPECT_FALSE(glob_match("[[.ab", "[[.ab"));
}

TEST(Glob, NamesMayHoldAnyByte) {
  EXPECT_TRUE(glob_match("a?b", std::string("a\0b", 3)));
  EXPECT_TRUE(glob_match("*b", std::string("a\0b", 3)));
  EXPECT_FALSE(glob_match("a", std::string("a\0b", 3)));
  EXPECT_TRUE(glob_match("[!a]", "\xff"));
  EXPECT_TRUE(glob_match("\xc3\xa9*", "\xc3\xa9t\xc3\xa9"));  // UTF-8 names, matched byte by byte
}

// Deterministic pseudo-random numbers (the standard distributions differ between libraries).
struct Lcg {
  std::uint64_t state;
  unsigned below(unsigned n) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<unsigned>((state >> 33) % n);
  }
};

// A bracket expression as the documented syntax writes it. (A collating symbol is never directly
// before a '-]': glibc then skips its byte, a quirk glob_match does not copy.)
std::string random_bracket(Lcg& rng) {
  static const std::vector<std::string> kMembers = {
      "a",         "b",         "c",         "A",     "1",      "a-c", "b-a", "0-9", "\\]", "\\\\", "\\-",
      "[:alpha:]", "[:digit:]", "[:upper:]", "[=a=]", "[.b.]c", "!",   "^",   ":",   "[",   "*",    "?"};
  std::string b = "[";
  if (rng.below(3) == 0) b += rng.below(2) ? "!" : "^";
  if (rng.below(6) == 0) b += "]";
  for (unsigned k = 1 + rng.below(3); k > 0; --k) b += kMembers[rng.below(static_cast<unsigned>(kMembers.size()))];
  if (rng.below(6) == 0) b += "-";
  return b + "]";
}

// Patterns of the documented syntax; malformed ones only in the forms glob.h documents (a trailing
// unterminated '[', a trailing lone backslash).
std::string random_pattern(Lcg& rng) {
  static const std::vector<std::string> kPieces = {"a", "b", "c", "A", "1",   "*",   "*",   "?",   "]",
                                                   "!", "^", "-", ":", "\\*", "\\?", "\\[", "\\a", "\\\\"};
  std::string p;
  for (unsigned i = rng.below(8); i > 0; --i)
    p += rng.below(4) == 0 ? random_bracket(rng) : kPieces[rng.below(static_cast<unsigned>(kPieces.size()))];
  const unsigned tail = rng.below(12);
  if (tail == 0) p += "[ab";
  if (tail == 1) p += "\\";
  return p;
}

std::string random_text(Lcg& rng, const std::string& pattern) {
  static const std::string kBytes = "abc[]-!\\:A1^";
  std::string t;
  if (rng.below(2) == 0) {
    const unsigned n = rng.below(9);
    for (unsigned i = 0; i < n; ++i) t += kBytes[rng.below(static_cast<unsigned>(kBytes.size()))];
    return t;
  }
  // Follow the pattern loosely, so that many cases match.
  for (const char c : pattern) {
    if (c == '*') {
      for (unsigned k = rng.below(3); k > 0; --k) t += kBytes[rng.below(static_cast<unsigned>(kBytes.size()))];
    } else if (c == '?' || rng.below(6) == 0) {
      t += kBytes[rng.below(static_cast<unsigned>(kBytes.size()))];
    } else {
      t += c;
    }
  }
  return t;
}

TEST(Glob, AgreesWithFnmatchOnGeneratedCases) {
  Lcg rng{20261215};
  int matches = 0;
  const int kCases = 300000;
  for (int i = 0; i < kCases; ++i) {
    const std::string pattern = random_pattern(rng);
    const std::string text = random_text(rng, pattern);
    const bool expected = fnmatch_says(pattern, text);
    matches += expected;
    ASSERT_EQ(glob_match(pattern, text), expected) << "pattern '" << pattern << "' text '" << text << "'";
  }
  // The generator must exercise both outcomes.
  EXPECT_GT(matches, kCases / 20);
  EXPECT_LT(matches, kCases - kCases / 20);
}

TEST(Glob, MegabyteNameAgainstManyStars) {
  // A backtracking matcher (fnmatch) takes time growing like name length ^ stars here.
  const std::string name(1 << 20, 'a');
  std::string many_stars;
  for (int i = 0; i < 64; ++i) many_stars += "*a";
  EXPECT_TRUE(glob_match(many_stars + "*", name));
  EXPECT_TRUE(glob_match(many_stars, name));
  EXPECT_FALSE(glob_match(many_stars + "*b", name));
  EXPECT_FALSE(glob_match(many_stars + "b*", name));
  EXPECT_FALSE(glob_match("*[!a]*", name));
  std::string ends_in_b = name;
  ends_in_b.back() = 'b';
  EXPECT_TRUE(glob_match(many_stars + "*b", ends_in_b));
  EXPECT_TRUE(glob_match("*?a?*[b]", ends_in_b));
  // A long run of plain bytes between stars (fnmatch compares it at every place: 2e9 steps here).
  const std::string long_run = "*" + std::string(2000, 'a') + "b*";
  EXPECT_FALSE(glob_match(long_run, name));
  EXPECT_TRUE(glob_match(long_run, ends_in_b));
}

// The spans of a backtracking matcher that tries shorter runs first for each '*' in turn (the
// left/right pair rules' matcher before star_spans), as the oracle: exponential, so small cases only.
bool backtracking_spans(const std::string& p, std::size_t pi, const std::string& s, std::size_t si,
                        std::vector<StarSpan>& spans) {
  if (pi == p.size()) return si == s.size();
  if (p[pi] != '*') return si < s.size() && p[pi] == s[si] && backtracking_spans(p, pi + 1, s, si + 1, spans);
  for (std::size_t len = 0; si + len <= s.size(); ++len) {
    spans.push_back({si, len});
    if (backtracking_spans(p, pi + 1, s, si + len, spans)) return true;
    spans.pop_back();
  }
  return false;
}

std::vector<std::pair<std::size_t, std::size_t>> as_pairs(const std::vector<StarSpan>& spans) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const StarSpan& s : spans) out.push_back({s.start, s.length});
  return out;
}

TEST(StarSpans, WhatEachStarMatched) {
  const auto left = star_spans("*Left*", "b_LeftArm_09");
  ASSERT_TRUE(left);
  EXPECT_EQ(as_pairs(*left), (std::vector<std::pair<std::size_t, std::size_t>>{{0, 2}, {6, 6}}));
  EXPECT_EQ(as_pairs(*star_spans("L_*", "L_Hand")), (std::vector<std::pair<std::size_t, std::size_t>>{{2, 4}}));
  EXPECT_EQ(as_pairs(*star_spans("*_L", "Arm_L")), (std::vector<std::pair<std::size_t, std::size_t>>{{0, 3}}));
  // The first star takes the shortest: "a_L_b_L_c" against *_L_* splits at the first "_L_".
  EXPECT_EQ(as_pairs(*star_spans("*_L_*", "a_L_b_L_c")),
            (std::vector<std::pair<std::size_t, std::size_t>>{{0, 1}, {4, 5}}));
  // Two stars side by side: the first is empty.
  EXPECT_EQ(as_pairs(*star_spans("a**", "abc")), (std::vector<std::pair<std::size_t, std::size_t>>{{1, 0}, {1, 2}}));
  EXPECT_TRUE(star_spans("exact", "exact"));
  EXPECT_TRUE(star_spans("exact", "exact")->empty());
  EXPECT_FALSE(star_spans("exact", "exacts"));
  EXPECT_FALSE(star_spans("*Left*", "Right"));
  EXPECT_FALSE(star_spans("*_L", "L"));
  // Only '*' is special: '?', '[' and '\\' stand for themselves.
  EXPECT_TRUE(star_spans("a?[\\*", "a?[\\x"));
  EXPECT_FALSE(star_spans("a?*", "ab"));
  EXPECT_FALSE(star_spans("[ab]*", "a"));
}

TEST(StarSpans, AgreeWithBacktrackingOnGeneratedCases) {
  Lcg rng{20261222};
  static const std::string kBytes = "LR_ab*";
  int matches = 0;
  const int kCases = 100000;
  for (int i = 0; i < kCases; ++i) {
    std::string pattern, text;
    for (unsigned k = rng.below(7); k > 0; --k) pattern += kBytes[rng.below(6)];
    for (unsigned k = rng.below(10); k > 0; --k) text += kBytes[rng.below(5)];
    std::vector<StarSpan> expected;
    const bool matched = backtracking_spans(pattern, 0, text, 0, expected);
    matches += matched;
    const auto got = star_spans(pattern, text);
    ASSERT_EQ(got.has_value(), matched) << "pattern '" << pattern << "' text '" << text << "'";
    if (matched) {
      ASSERT_EQ(as_pairs(*got), as_pairs(expected)) << "pattern '" << pattern << "' text '" << text << "'";
    }
  }
  EXPECT_GT(matches, kCases / 50);
}

// A joint named "Left" and a megabyte of text, against the default pair rules (track-mirror
// --left-right): each rule examines each byte of the name at most a few times, so the work for a
// name twice as long is at most twice as much plus a constant, never the square.
TEST(StarSpans, WorkIsLinearInTheNameForEveryPairRule) {
  const std::vector<std::string> rules = {"*Left*", "*Right*", "*left*", "*right*", "*LEFT*", "*RIGHT*", "*_L",
                                          "*_R",    "*_l",     "*_r",    "*.L",     "*.R",    "*.l",     "*.r",
                                          "L_*",    "R_*",     "l_*",    "r_*",     "*_L_*",  "*_R_*"};
  auto work_for = [&](std::size_t tail) {
    const std::string name = "Left" + std::string(tail, 'x');
    std::size_t work = 0;
    for (const std::string& rule : rules) {
      const auto spans = star_spans(rule, name, &work);
      if (rule == "*Left*") {
        EXPECT_TRUE(spans);
        if (spans) {
          EXPECT_EQ(spans->back().length, tail);
        }
      }
    }
    return work;
  };
  const std::size_t mb = std::size_t{1} << 20;
  const std::size_t one = work_for(mb), two = work_for(2 * mb);
  EXPECT_GT(one, mb) << "the counter counts nothing";
  EXPECT_LE(one, rules.size() * (mb + 8));
  EXPECT_LE(two, 2 * one + 64);
}

}  // namespace
}  // namespace anim
