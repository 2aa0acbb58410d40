// Shell-style glob matching of joint and node names, shared by every tool option that takes a JOINT
// pattern. Same meaning as POSIX fnmatch(pattern, name, 0) in the C locale (the tools' locale):
//   *        any run of bytes, also empty        ?       any one byte
//   [abc]    one of the listed bytes             [a-z]   a byte in the range (byte values)
//   [!x] or [^x]  any byte not listed            []x] [!]x]  a ']' first in the list is listed
//   [[:alpha:]]   a C-locale class (alnum alpha blank cntrl digit graph lower print punct space
//                 upper xdigit); [[=c=]] and [[.c.]] stand for the byte c
//   \c       the byte c itself (also inside [...]); a pattern ending in a lone '\' matches nothing
//   an unterminated '[' is an ordinary byte.
// Invariant: matching costs at most O(pattern length x name length) time and O(pattern length)
// memory (no backtracking), and O(pattern length / 64 x name length) for the runs between stars:
// linear in the name while no run between two stars is longer than 64 elements.
// Names may hold any bytes, NUL too.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace anim {

bool glob_match(const std::string& pattern, const std::string& text);

// Where one '*' of a pattern matched: text.substr(start, length).
struct StarSpan {
  std::size_t start = 0;
  std::size_t length = 0;
};

// A pattern in which only '*' is special (every other byte stands for itself: the left/right pair
// rules "*_L=*_R"), matched against all of `text`: what each '*' matched, in order, or nullopt. Each
// star takes the shortest text that lets the rest match, first star first (what a backtracking
// matcher trying shorter runs first finds). Same cost as glob_match: the runs between stars are found
// leftmost, one pass over the text, no copies. `work`, when given, counts the bytes of text examined
// (the tests' check that the cost is linear).
std::optional<std::vector<StarSpan>> star_spans(const std::string& pattern, const std::string& text,
                                                std::size_t* work = nullptr);

}  // namespace anim
