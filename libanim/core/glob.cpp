// Glob matching without backtracking: the pattern is compiled into runs of one-byte sets split at
// '*', and each run is found leftmost in turn.
#include "libanim/core/glob.h"

#include <array>
#include <bitset>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <vector>

namespace anim {
namespace {

using ByteSet = std::bitset<256>;

// The pattern as runs of one-byte elements separated by stars. Every element matches exactly one
// byte, so each run has a fixed length and finding runs leftmost, one after the other, is exact:
// a match that places a run later can always move it to the leftmost place that fits.
struct Compiled {
  std::vector<std::vector<ByteSet>> runs;  // runs.size() - 1 stars between them
  bool matches_nothing = false;            // a trailing '\' or a malformed [...] that fnmatch refuses
};

unsigned char byte_at(const std::string& s, std::size_t i) { return static_cast<unsigned char>(s[i]); }

ByteSet single(unsigned char c) {
  ByteSet set;
  set.set(c);
  return set;
}

// Adds the C-locale character class `name` to `out`; false when there is no such class.
bool class_set(const std::string& name, ByteSet& out) {
  static const std::array<std::pair<const char*, int (*)(int)>, 12> kClasses = {{
      {"alnum", [](int c) { return std::isalnum(c); }},
      {"alpha", [](int c) { return std::isalpha(c); }},
      {"blank", [](int c) { return std::isblank(c); }},
      {"cntrl", [](int c) { return std::iscntrl(c); }},
      {"digit", [](int c) { return std::isdigit(c); }},
      {"graph", [](int c) { return std::isgraph(c); }},
      {"lower", [](int c) { return std::islower(c); }},
      {"print", [](int c) { return std::isprint(c); }},
      {"punct", [](int c) { return std::ispunct(c); }},
      {"space", [](int c) { return std::isspace(c); }},
      {"upper", [](int c) { return std::isupper(c); }},
      {"xdigit", [](int c) { return std::isxdigit(c); }},
  }};
  for (const auto& [n, test] : kClasses) {
    if (name != n) continue;
    // The tools run in the C locale, where these are ASCII-only.
    for (int c = 0; c < 128; ++c)
      if (test(c)) out.set(static_cast<std::size_t>(c));
    return true;
  }
  return false;
}

// Reads one byte of a bracket list at p[i] ("\\c", "[.c.]" or a plain byte) and moves i past it.
// False when fnmatch refuses it: a lone '\\' at the end, an unterminated "[.".
bool read_list_byte(const std::string& p, std::size_t& i, unsigned char& out) {
  const std::size_t n = p.size();
  if (p[i] == '\\') {
    if (i + 1 >= n) return false;
    out = byte_at(p, i + 1);
    i += 2;
  } else if (p[i] == '[' && i + 1 < n && p[i + 1] == '.') {
    if (!(i + 4 < n && p[i + 3] == '.' && p[i + 4] == ']')) return false;
    out = byte_at(p, i + 2);
    i += 5;
  } else {
    out = byte_at(p, i);
    ++i;
  }
  return true;
}

enum class Bracket { kSet, kUnterminated, kMatchesNothing };

// Parses the bracket expression whose '[' is at pattern[open] into the set of bytes it matches;
// on kSet, `end` is the index after its ']'. fnmatch reads the list member by member and stops at
// the first that matches, so a member it cannot read (an unknown class, a long collating symbol)
// refuses only the bytes not listed before it: those members still match, negated or not.
Bracket parse_bracket(const std::string& p, std::size_t open, ByteSet& set, std::size_t& end) {
  std::size_t i = open + 1;
  const std::size_t n = p.size();
  bool negate = false;
  if (i < n && (p[i] == '!' || p[i] == '^')) {
    negate = true;
    ++i;
  }
  ByteSet members;
  bool poisoned = false;  // a member fnmatch cannot read came before the end
  ByteSet before_poison;
  auto poison = [&] {
    if (!poisoned) before_poison = members;
    poisoned = true;
  };
  bool first = true;
  while (true) {
    if (i >= n) {
      // fnmatch then reads '[' as an ordinary byte.
      set = single('[');
      return Bracket::kUnterminated;
    }
    if (p[i] == ']' && !first) {
      end = i + 1;
      break;
    }
    first = false;
    // One member: its byte `lo` (maybe a range start), or a whole class.
    unsigned char lo = 0;
    if (p[i] == '[' && i + 1 < n && p[i + 1] == ':') {
      // [:name:] with a name of the letters a..y (fnmatch's test); else '[' is an ordinary member.
      std::size_t j = i + 2;
      while (j < n && p[j] >= 'a' && p[j] < 'z') ++j;
      if (j + 1 < n && p[j] == ':' && p[j + 1] == ']') {
        if (!class_set(p.substr(i + 2, j - i - 2), members)) poison();
        i = j + 2;
        continue;
      }
      lo = '[';
      ++i;
    } else if (p[i] == '[' && i + 4 < n && p[i + 1] == '=' && p[i + 3] == '=' && p[i + 4] == ']') {
      members.set(byte_at(p, i + 2));
      i += 5;
      continue;
    } else if (p[i] == '[' && i + 1 < n && p[i + 1] == '.' && !(i + 4 < n && p[i + 3] == '.' && p[i + 4] == ']')) {
      // Not a one-byte collating symbol (the only kind the C locale has).
      const std::size_t close = p.find(".]", i + 2);
      if (close == std::string::npos) return Bracket::kMatchesNothing;
      poison();
      i = close + 2;
      continue;
    } else if (!read_list_byte(p, i, lo)) {
      return Bracket::kMatchesNothing;
    }
    if (i < n && p[i] == '-' && i + 1 == n) {
      // "[a-": a range without an end refuses every byte, except that fnmatch takes a '[' listed
      // before it as a match and then, finding no ']', reads the '[' as an ordinary byte.
      if (members.test('[') || lo == '[') {
        set = single('[');
        return Bracket::kUnterminated;
      }
      return Bracket::kMatchesNothing;
    }
    if (i + 1 < n && p[i] == '-' && p[i + 1] != ']') {
      // A range lo-hi (a '-' just before the ']' is an ordinary member).
      std::size_t j = i + 1;
      unsigned char hi = 0;
      if (!read_list_byte(p, j, hi)) return Bracket::kMatchesNothing;
      for (unsigned c = lo; c <= hi; ++c) members.set(c);
      i = j;
    } else {
      members.set(lo);
    }
  }
  if (poisoned)
    set = negate ? ByteSet() : before_poison;
  else
    set = negate ? ~members : members;
  return Bracket::kSet;
}

// Only '*' special: every other byte an element of its own. Each star starts a run (an empty one
// between two stars), so the runs are one more than the stars.
Compiled compile_stars_only(const std::string& p) {
  Compiled c;
  c.runs.emplace_back();
  for (const char ch : p) {
    if (ch == '*')
      c.runs.emplace_back();
    else
      c.runs.back().push_back(single(static_cast<unsigned char>(ch)));
  }
  return c;
}

Compiled compile(const std::string& p) {
  Compiled c;
  c.runs.emplace_back();
  for (std::size_t i = 0; i < p.size();) {
    const char ch = p[i];
    if (ch == '*') {
      if (!c.runs.back().empty() || c.runs.size() == 1) c.runs.emplace_back();
      ++i;
    } else if (ch == '?') {
      c.runs.back().push_back(ByteSet().set());
      ++i;
    } else if (ch == '\\') {
      if (i + 1 >= p.size()) {
        c.matches_nothing = true;
        return c;
      }
      c.runs.back().push_back(single(byte_at(p, i + 1)));
      i += 2;
    } else if (ch == '[') {
      ByteSet set;
      std::size_t end = 0;
      switch (parse_bracket(p, i, set, end)) {
        case Bracket::kSet:
          c.runs.back().push_back(set);
          i = end;
          break;
        case Bracket::kUnterminated:
          c.runs.back().push_back(set);
          ++i;
          break;
        case Bracket::kMatchesNothing:
          c.matches_nothing = true;
          return c;
      }
    } else {
      c.runs.back().push_back(single(byte_at(p, i)));
      ++i;
    }
  }
  return c;
}

bool run_matches_at(const std::vector<ByteSet>& run, const std::string& text, std::size_t at) {
  for (std::size_t k = 0; k < run.size(); ++k)
    if (!run[k].test(byte_at(text, at + k))) return false;
  return true;
}

// The leftmost place at or after `from` where `run` matches and ends by `limit`, or npos. Shift-And
// (Baeza-Yates and Gonnet): bit k of the state says the last k + 1 bytes match the run's first
// k + 1 elements, so each byte of the text costs one pass over ceil(run / 64) words, whatever the
// elements are (plain bytes, '?', [...]): linear in the text for runs of up to 64 elements.
std::size_t find_run(const std::vector<ByteSet>& run, const std::string& text, std::size_t from, std::size_t limit,
                     std::size_t& work) {
  const std::size_t m = run.size();
  if (m == 0) return from <= limit ? from : std::string::npos;
  const std::size_t words = (m + 63) / 64;
  // accepts[c * words + w]: the elements of word w that accept byte c.
  std::vector<std::uint64_t> accepts(256 * words, 0);
  for (std::size_t k = 0; k < m; ++k)
    for (std::size_t c = 0; c < 256; ++c)
      if (run[k].test(c)) accepts[c * words + k / 64] |= std::uint64_t{1} << (k % 64);
  std::vector<std::uint64_t> state(words, 0);
  const std::uint64_t last_bit = std::uint64_t{1} << ((m - 1) % 64);
  for (std::size_t i = from; i < limit; ++i) {
    ++work;
    const std::uint64_t* a = accepts.data() + byte_at(text, i) * words;
    std::uint64_t carry = 1;  // a match of the first element may start at every byte
    for (std::size_t w = 0; w < words; ++w) {
      const std::uint64_t next_carry = state[w] >> 63;
      state[w] = ((state[w] << 1) | carry) & a[w];
      carry = next_carry;
    }
    if (state[words - 1] & last_bit) return i + 1 - m;
  }
  return std::string::npos;
}

// Where each run of `c` lies in `text` when they match all of it: the first run at the start, the
// last at the end, the ones between leftmost, each after the one before (exact, see Compiled).
std::optional<std::vector<std::size_t>> place_runs(const Compiled& c, const std::string& text, std::size_t& work) {
  if (c.matches_nothing) return std::nullopt;
  const std::size_t n = text.size();
  const auto& runs = c.runs;
  if (runs.size() == 1) {
    work += n;
    if (runs[0].size() == n && run_matches_at(runs[0], text, 0)) return std::vector<std::size_t>{0};
    return std::nullopt;
  }
  const std::vector<ByteSet>& head = runs.front();
  const std::vector<ByteSet>& tail = runs.back();
  if (head.size() + tail.size() > n || !run_matches_at(head, text, 0)) return std::nullopt;
  std::vector<std::size_t> at{0};
  std::size_t pos = head.size();
  const std::size_t limit = n - tail.size();  // middle runs must end by here
  for (std::size_t r = 1; r + 1 < runs.size(); ++r) {
    const std::size_t found = find_run(runs[r], text, pos, limit, work);
    if (found == std::string::npos) return std::nullopt;
    at.push_back(found);
    pos = found + runs[r].size();
  }
  work += head.size() + tail.size();
  if (!run_matches_at(tail, text, limit)) return std::nullopt;
  at.push_back(limit);
  return at;
}

}  // namespace

bool glob_match(const std::string& pattern, const std::string& text) {
  std::size_t work = 0;
  return place_runs(compile(pattern), text, work).has_value();
}

std::optional<std::vector<StarSpan>> star_spans(const std::string& pattern, const std::string& text,
                                                std::size_t* work) {
  std::size_t examined = 0;
  const Compiled c = compile_stars_only(pattern);
  const auto at = place_runs(c, text, examined);
  if (work) *work += examined;
  if (!at) return std::nullopt;
  // Star k lies between run k's end and run k + 1's start.
  std::vector<StarSpan> spans;
  for (std::size_t k = 0; k + 1 < at->size(); ++k) {
    const std::size_t start = (*at)[k] + c.runs[k].size();
    spans.push_back({start, (*at)[k + 1] - start});
  }
  return spans;
}

}  // namespace anim
