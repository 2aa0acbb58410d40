// The BVH reader: a lexer that knows lines (errors name them; a frame is one line), the HIERARCHY
// walked with an explicit stack (no recursion a hostile file could deepen), then the MOTION values
// parsed straight into quaternions and positions.
#include "libanim/import/bvh.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include <glm/gtc/quaternion.hpp>

#include "libanim/core/limits.h"
#include "libanim/track/frame_grid.h"

namespace anim {
namespace {

struct Token {
  std::string_view text;
  std::size_t line = 0;
};

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Tokens separated by blanks; '\n' ends a line (CRLF's '\r' is a blank).
class Lexer {
 public:
  explicit Lexer(std::span<const std::uint8_t> bytes)
      : text_(reinterpret_cast<const char*>(bytes.data()), bytes.size()) {}

  // The next token on any line; empty text at the end of the input.
  Token next() {
    while (pos_ < text_.size() && (is_blank(text_[pos_]) || text_[pos_] == '\n')) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    return word();
  }
  // The next token of the current line; empty text where the line ends (its '\n' is not consumed).
  Token next_on_line() {
    while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
    return word();
  }
  std::size_t line() const { return line_; }
  std::size_t remaining() const { return text_.size() - pos_; }

 private:
  Token word() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_blank(text_[pos_]) && text_[pos_] != '\n') ++pos_;
    return {text_.substr(start, pos_ - start), line_};
  }
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return (x >= 'A' && x <= 'Z' ? x + 32 : x) == (y >= 'A' && y <= 'Z' ? y + 32 : y);
         });
}

Error at_line(std::size_t line, const std::string& message) {
  return bad_input_error(message, "line " + std::to_string(line));
}

// A token for a message, quoted and cut short (the tool escapes unprintable bytes).
std::string shown(std::string_view text) {
  if (text.empty()) return "the end of the file";
  return "'" + std::string(text.substr(0, 40)) + (text.size() > 40 ? "...'" : "'");
}

// A C-locale decimal (exponent, -0 and a leading + allowed), finite.
Result<double> number(const Token& t) {
  std::string_view s = t.text;
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size())
    return at_line(t.line, "expected a number, found " + shown(t.text));
  if (!std::isfinite(v)) return at_line(t.line, shown(t.text) + " is not a finite number");
  return v;
}

Result<std::size_t> whole_number(const Token& t, const char* what) {
  std::size_t v = 0;
  const auto [end, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
  if (t.text.empty() || ec == std::errc::invalid_argument || end != t.text.data() + t.text.size())
    return at_line(t.line, std::string(what) + ": expected a whole number, found " + shown(t.text));
  if (ec != std::errc())
    return unsupported_error(std::string(what) + " " + shown(t.text) + " is out of range",
                             "line " + std::to_string(t.line));
  return v;
}

// Channel kinds: 0..2 position x, y, z; 3..5 rotation x, y, z.
std::optional<std::uint8_t> channel_kind(std::string_view name) {
  static constexpr std::array<const char*, 6> kNames = {"Xposition", "Yposition", "Zposition",
                                                        "Xrotation", "Yrotation", "Zrotation"};
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (iequals(name, kNames[i])) return static_cast<std::uint8_t>(i);
  return std::nullopt;
}

class Parser {
 public:
  explicit Parser(std::span<const std::uint8_t> bytes) : lex_(bytes) {}
  Result<ImportedMotion> parse() {
    ANIM_TRY(hierarchy());
    ANIM_TRY(motion_header());
    ANIM_TRY(frames());
    return std::move(motion_);
  }

 private:
  Result<void> hierarchy();
  Result<void> open_joint(const Token& keyword, int parent, std::vector<int>& open);
  Result<void> end_site(const Token& keyword, int parent);
  Result<int> add_joint(const Token& keyword, std::string name, int parent, std::size_t depth);
  Result<glm::dvec3> offset();
  Result<void> channels(std::vector<std::uint8_t>& kinds);
  Result<void> expect(const char* word);
  Result<void> motion_header();
  Result<void> check_budget(const Token& frames_token);
  Result<void> frames();
  Result<void> frame_values(std::size_t k, std::vector<double>& values);
  void store_frame(const std::vector<double>& values);

  Lexer lex_;
  ImportedMotion motion_;
  std::vector<std::vector<std::uint8_t>> kinds_;  // per joint, the channels in file order
  std::size_t channel_count_ = 0;
};

Result<void> Parser::expect(const char* word) {
  const Token t = lex_.next();
  if (!iequals(t.text, word)) return at_line(t.line, std::string("expected ") + word + ", found " + shown(t.text));
  return {};
}

Result<void> Parser::hierarchy() {
  const Token first = lex_.next();
  if (first.text.empty()) return at_line(first.line, "empty input: expected HIERARCHY");
  if (!iequals(first.text, "HIERARCHY")) return at_line(first.line, "expected HIERARCHY, found " + shown(first.text));
  std::vector<int> open;  // joints whose closing } is still to come, outermost first
  while (true) {
    const Token t = lex_.next();
    if (t.text.empty()) {
      if (open.empty()) return at_line(t.line, "the file ends before MOTION");
      const ImportedJoint& j = motion_.joints[static_cast<std::size_t>(open.back())];
      return at_line(t.line, "the file ends inside the block of joint '" + j.name + "'");
    }
    if (open.empty()) {
      if (iequals(t.text, "MOTION")) {
        if (motion_.joints.empty()) return at_line(t.line, "MOTION before any ROOT");
        return {};
      }
      if (!iequals(t.text, "ROOT")) return at_line(t.line, "expected ROOT or MOTION, found " + shown(t.text));
      ANIM_TRY(open_joint(t, -1, open));
    } else if (t.text == "}") {
      open.pop_back();
    } else if (iequals(t.text, "JOINT")) {
      ANIM_TRY(open_joint(t, open.back(), open));
    } else if (iequals(t.text, "End")) {
      ANIM_TRY(end_site(t, open.back()));
    } else {
      return at_line(t.line, "expected JOINT, End Site or }, found " + shown(t.text));
    }
  }
}

Result<int> Parser::add_joint(const Token& keyword, std::string name, int parent, std::size_t depth) {
  const std::string where = "line " + std::to_string(keyword.line);
  if (motion_.joints.size() >= kMaxImportJoints)
    return unsupported_error("more than " + std::to_string(kMaxImportJoints) + " joints (kMaxImportJoints)", where);
  if (depth >= kMaxImportDepth)
    return unsupported_error("joints nested deeper than " + std::to_string(kMaxImportDepth) + " (kMaxImportDepth)",
                             where);
  ImportedJoint joint;
  joint.name = std::move(name);
  joint.parent = parent;
  motion_.joints.push_back(std::move(joint));
  kinds_.emplace_back();
  return static_cast<int>(motion_.joints.size() - 1);
}

Result<void> Parser::open_joint(const Token& keyword, int parent, std::vector<int>& open) {
  // The name is the rest of the line, up to a { written on it.
  std::string name;
  bool brace = false;
  for (Token t = lex_.next_on_line(); !t.text.empty(); t = lex_.next_on_line()) {
    if (t.text == "{") {
      brace = true;
      break;
    }
    if (!name.empty()) name += ' ';
    name.append(t.text);
  }
  if (name.empty()) return at_line(keyword.line, std::string(keyword.text) + " without a name");
  ANIM_TRY_ASSIGN(const int index, add_joint(keyword, std::move(name), parent, open.size()));
  if (!brace) ANIM_TRY(expect("{"));
  ANIM_TRY_ASSIGN(motion_.joints[static_cast<std::size_t>(index)].offset, offset());
  ANIM_TRY(channels(kinds_[static_cast<std::size_t>(index)]));
  open.push_back(index);
  return {};
}

Result<void> Parser::end_site(const Token& keyword, int parent) {
  const Token site = lex_.next_on_line();
  if (!iequals(site.text, "Site")) return at_line(keyword.line, "expected End Site, found End " + shown(site.text));
  const std::string base = motion_.joints[static_cast<std::size_t>(parent)].name + "_end";
  std::size_t siblings = 0;
  for (const ImportedJoint& j : motion_.joints)
    if (j.parent == parent && j.end_site) ++siblings;
  std::string name = siblings == 0 ? base : base + std::to_string(siblings + 1);
  std::size_t depth = 1;
  for (int p = parent; motion_.joints[static_cast<std::size_t>(p)].parent >= 0;
       p = motion_.joints[static_cast<std::size_t>(p)].parent)
    ++depth;
  ANIM_TRY_ASSIGN(const int index, add_joint(keyword, std::move(name), parent, depth));
  motion_.joints[static_cast<std::size_t>(index)].end_site = true;
  ANIM_TRY(expect("{"));
  ANIM_TRY_ASSIGN(motion_.joints[static_cast<std::size_t>(index)].offset, offset());
  return expect("}");
}

Result<glm::dvec3> Parser::offset() {
  ANIM_TRY(expect("OFFSET"));
  glm::dvec3 v(0.0);
  for (int i = 0; i < 3; ++i) {
    ANIM_TRY_ASSIGN(v[i], number(lex_.next()));
  }
  return v;
}

Result<void> Parser::channels(std::vector<std::uint8_t>& kinds) {
  ANIM_TRY(expect("CHANNELS"));
  const Token count_token = lex_.next();
  ANIM_TRY_ASSIGN(const std::size_t count, whole_number(count_token, "CHANNELS"));
  if (count > 6)
    return at_line(count_token.line, "CHANNELS " + std::to_string(count) + ": a joint has at most 6 channels");
  for (std::size_t i = 0; i < count; ++i) {
    const Token t = lex_.next();
    const std::optional<std::uint8_t> kind = channel_kind(t.text);
    if (!kind) return at_line(t.line, "expected a channel (Xposition ... Zrotation), found " + shown(t.text));
    if (std::find(kinds.begin(), kinds.end(), *kind) != kinds.end())
      return at_line(t.line, "channel " + std::string(t.text) + " given twice");
    kinds.push_back(*kind);
  }
  channel_count_ += count;
  return {};
}

Result<void> Parser::motion_header() {
  const Token frames_word = lex_.next();
  if (!iequals(frames_word.text, "Frames:"))
    return at_line(frames_word.line, "expected Frames:, found " + shown(frames_word.text));
  const Token frames_token = lex_.next_on_line();
  ANIM_TRY_ASSIGN(motion_.frames, whole_number(frames_token, "Frames"));
  ANIM_TRY(expect("Frame"));
  const Token time_word = lex_.next_on_line();
  if (!iequals(time_word.text, "Time:"))
    return at_line(time_word.line, "expected Frame Time:, found Frame " + shown(time_word.text));
  const Token time_token = lex_.next_on_line();
  ANIM_TRY_ASSIGN(motion_.frame_time_s, number(time_token));
  if (!(motion_.frame_time_s > 0))
    return at_line(time_token.line, "Frame Time: " + std::string(time_token.text) + " is not a positive time");
  if (const Token rest = lex_.next_on_line(); !rest.text.empty())
    return at_line(rest.line, "unexpected " + shown(rest.text) + " after Frame Time:");
  return check_budget(frames_token);
}

// Frames and values, checked against the limits and the bytes left before anything is allocated.
Result<void> Parser::check_budget(const Token& frames_token) {
  const std::string where = "line " + std::to_string(frames_token.line);
  if (motion_.frames == 0) return at_line(frames_token.line, "Frames: 0: the file holds no motion");
  if (channel_count_ == 0) return unsupported_error("no joint has CHANNELS: nothing moves", where);
  std::size_t tracks = 0;
  for (const auto& kinds : kinds_) {
    tracks += std::any_of(kinds.begin(), kinds.end(), [](std::uint8_t k) { return k >= 3; });
    tracks += std::any_of(kinds.begin(), kinds.end(), [](std::uint8_t k) { return k < 3; });
  }
  const double frames = static_cast<double>(motion_.frames);
  ANIM_TRY(check_key_budget(frames, frames * static_cast<double>(tracks), "Frames: " + format_quantity(frames),
                            ErrorCode::kUnsupported, where));
  // Each value takes a character and a separator at least.
  const double least_bytes = 2.0 * frames * static_cast<double>(channel_count_) - 1.0;
  if (least_bytes > static_cast<double>(lex_.remaining()))
    return at_line(frames_token.line, "Frames: " + format_quantity(frames) + " of " + std::to_string(channel_count_) +
                                          " values need at least " + format_quantity(least_bytes) +
                                          " bytes; the file has " + std::to_string(lex_.remaining()) + " left");
  return check_float_time(frames * motion_.frame_time_s, "the end of Frames: x Frame Time:", ErrorCode::kBadInput,
                          where);
}

Result<void> Parser::frames() {
  const std::size_t n = motion_.frames;
  motion_.rotations.resize(motion_.joints.size());
  motion_.translations.resize(motion_.joints.size());
  for (std::size_t j = 0; j < kinds_.size(); ++j) {
    const auto& kinds = kinds_[j];
    if (std::any_of(kinds.begin(), kinds.end(), [](std::uint8_t k) { return k >= 3; }))
      motion_.rotations[j].reserve(4 * n);
    if (std::any_of(kinds.begin(), kinds.end(), [](std::uint8_t k) { return k < 3; }))
      motion_.translations[j].reserve(3 * n);
  }
  std::vector<double> values(channel_count_);
  for (std::size_t k = 0; k < n; ++k) {
    ANIM_TRY(frame_values(k, values));
    store_frame(values);
  }
  const Token extra = lex_.next();
  if (!extra.text.empty())
    return at_line(extra.line,
                   "more frame lines than Frames: " + std::to_string(n) + " (found " + shown(extra.text) + ")");
  return {};
}

// The values of frame k: one line (blank lines before it skipped) of exactly channel_count_ numbers.
Result<void> Parser::frame_values(std::size_t k, std::vector<double>& values) {
  const Token first = lex_.next();
  if (first.text.empty())
    return at_line(first.line, "the file ends after " + std::to_string(k) +
                                   " of Frames: " + std::to_string(motion_.frames) + " frame lines");
  const auto count_mismatch = [&](std::size_t found) {
    return at_line(first.line, "frame " + std::to_string(k) + " has " + std::to_string(found) +
                                   " values; the CHANNELS declare " + std::to_string(channel_count_));
  };
  Token t = first;
  for (std::size_t c = 0; c < values.size(); ++c) {
    if (c > 0) t = lex_.next_on_line();
    if (t.text.empty()) return count_mismatch(c);
    ANIM_TRY_ASSIGN(values[c], number(t));
  }
  std::size_t found = values.size();
  while (!lex_.next_on_line().text.empty()) ++found;
  if (found != values.size()) return count_mismatch(found);
  return {};
}

// One frame's values into each joint's rotation (product in channel order, hemisphere-continuous)
// and position (OFFSET + the channels).
void Parser::store_frame(const std::vector<double>& values) {
  std::size_t next = 0;
  for (std::size_t j = 0; j < kinds_.size(); ++j) {
    if (kinds_[j].empty()) continue;
    glm::dquat q(1, 0, 0, 0);
    glm::dvec3 p(0.0);
    bool moves = false, turns = false;
    for (const std::uint8_t kind : kinds_[j]) {
      const double v = values[next++];
      if (kind < 3) {
        p[kind] = v;
        moves = true;
      } else {
        glm::dvec3 axis(0.0);
        axis[kind - 3] = 1.0;
        q = q * glm::angleAxis(glm::radians(v), axis);
        turns = true;
      }
    }
    if (turns) {
      std::vector<float>& r = motion_.rotations[j];
      float f[4] = {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z), static_cast<float>(q.w)};
      // The hemisphere is chosen on the float key itself, so that a reader's float dot product with
      // the previous key is never negative (negation is exact; a double dot near 0 may round either way).
      if (r.size() >= 4) {
        const float* prev = r.data() + r.size() - 4;
        if (prev[0] * f[0] + prev[1] * f[1] + prev[2] * f[2] + prev[3] * f[3] < 0)
          for (float& c : f) c = -c;
      }
      r.insert(r.end(), f, f + 4);
    }
    if (moves) {
      const glm::dvec3 at = motion_.joints[j].offset + p;
      motion_.translations[j].insert(motion_.translations[j].end(),
                                     {static_cast<float>(at.x), static_cast<float>(at.y), static_cast<float>(at.z)});
    }
  }
}

}  // namespace

double rest_height(const ImportedMotion& motion) {
  std::vector<glm::dvec3> world(motion.joints.size());
  glm::dvec3 lo(0.0), hi(0.0);
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    const ImportedJoint& joint = motion.joints[j];
    world[j] = joint.offset + (joint.parent >= 0 ? world[static_cast<std::size_t>(joint.parent)] : glm::dvec3(0.0));
    lo = j == 0 ? world[j] : glm::min(lo, world[j]);
    hi = j == 0 ? world[j] : glm::max(hi, world[j]);
  }
  const glm::dvec3 extent = hi - lo;
  return std::max({extent.x, extent.y, extent.z});
}

bool looks_like_bvh(std::span<const std::uint8_t> bytes) {
  Lexer lex(bytes);
  return iequals(lex.next().text, "HIERARCHY");
}

Result<ImportedMotion> parse_bvh(std::span<const std::uint8_t> bytes) { return Parser(bytes).parse(); }

}  // namespace anim
