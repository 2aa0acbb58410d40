// JSON text to and from the nlohmann DOM without nlohmann's per-character lexer and serializer: a
// recursive-descent reader that builds each object and array once at its final size, and a writer
// that copies plain string runs and formats numbers as nlohmann does.
#include "libanim/gltf/json_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>
#include <utility>
#include <vector>

#include "libanim/core/limits.h"

namespace anim {
namespace {

// Well-formed UTF-8 (RFC 3629, as nlohmann's lexer accepts it): the length of the sequence that
// starts at p, or 0 when it is not one.
std::size_t utf8_sequence(const std::uint8_t* p, const std::uint8_t* end) {
  const auto in = [](std::uint8_t c, std::uint8_t lo, std::uint8_t hi) { return c >= lo && c <= hi; };
  const std::size_t left = static_cast<std::size_t>(end - p);
  const std::uint8_t c = p[0];
  if (in(c, 0xC2, 0xDF)) return left >= 2 && in(p[1], 0x80, 0xBF) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    if (left < 3 || !in(p[2], 0x80, 0xBF)) return 0;
    const std::uint8_t lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    return in(p[1], lo, hi) ? 3 : 0;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    if (left < 4 || !in(p[2], 0x80, 0xBF) || !in(p[3], 0x80, 0xBF)) return 0;
    const std::uint8_t lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    return in(p[1], lo, hi) ? 4 : 0;
  }
  return 0;
}

int hex_digit(std::uint8_t c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// The reader. Every method returns false where nlohmann would refuse the text or where the fast
// path does not follow nlohmann exactly (duplicate keys, integers past 64 bits, floats out of range):
// the caller then hands the text to nlohmann.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> text) : p_(text.data()), end_(text.data() + text.size()) {}

  std::optional<Json> run() {
    Json value;
    skip_space();
    if (!read_value(value, 0)) return std::nullopt;
    skip_space();
    if (p_ != end_) return std::nullopt;
    return value;
  }

 private:
  void skip_space() {
    while (p_ != end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t')) ++p_;
  }

  bool literal(const char* word, std::size_t size) {
    if (static_cast<std::size_t>(end_ - p_) < size || std::memcmp(p_, word, size) != 0) return false;
    p_ += size;
    return true;
  }

  bool read_value(Json& out, std::size_t depth) {
    if (p_ == end_) return false;
    switch (*p_) {
      case '{':
        return read_object(out, depth + 1);
      case '[':
        return read_array(out, depth + 1);
      case '"': {
        std::string s;
        if (!read_string(s)) return false;
        out = Json(std::move(s));
        return true;
      }
      case 't':
        out = true;
        return literal("true", 4);
      case 'f':
        out = false;
        return literal("false", 5);
      case 'n':
        out = nullptr;
        return literal("null", 4);
      default:
        return read_number(out);
    }
  }

  bool read_object(Json& out, std::size_t depth) {
    if (depth > kMaxJsonDepth) return false;
    ++p_;  // '{'
    const std::size_t base = members_.size();
    skip_space();
    if (p_ != end_ && *p_ == '}') {
      ++p_;
      out = Json::object();
      return true;
    }
    while (true) {
      skip_space();
      std::string key;
      if (p_ == end_ || *p_ != '"' || !read_string(key)) return false;
      skip_space();
      if (p_ == end_ || *p_ != ':') return false;
      ++p_;
      skip_space();
      Json value;
      if (!read_value(value, depth)) return false;
      members_.emplace_back(std::move(key), std::move(value));
      skip_space();
      if (p_ == end_) return false;
      if (*p_ == ',') {
        ++p_;
        continue;
      }
      if (*p_ != '}') return false;
      ++p_;
      break;
    }
    if (has_duplicate_key(base)) return false;  // nlohmann keeps the first place and the last value
    out = Json::object();
    auto& object = out.get_ref<Json::object_t&>();
    object.reserve(members_.size() - base);
    for (std::size_t i = base; i < members_.size(); ++i)
      object.emplace_back(std::move(members_[i].first), std::move(members_[i].second));
    members_.resize(base);
    return true;
  }

  bool has_duplicate_key(std::size_t base) const {
    const std::size_t n = members_.size() - base;
    if (n <= 16) {
      for (std::size_t i = base; i < members_.size(); ++i)
        for (std::size_t j = i + 1; j < members_.size(); ++j)
          if (members_[i].first == members_[j].first) return true;
      return false;
    }
    std::vector<std::string_view> keys;
    keys.reserve(n);
    for (std::size_t i = base; i < members_.size(); ++i) keys.emplace_back(members_[i].first);
    std::sort(keys.begin(), keys.end());
    return std::adjacent_find(keys.begin(), keys.end()) != keys.end();
  }

  bool read_array(Json& out, std::size_t depth) {
    if (depth > kMaxJsonDepth) return false;
    ++p_;  // '['
    const std::size_t base = elements_.size();
    skip_space();
    if (p_ != end_ && *p_ == ']') {
      ++p_;
      out = Json::array();
      return true;
    }
    while (true) {
      skip_space();
      Json value;
      if (!read_value(value, depth)) return false;
      elements_.push_back(std::move(value));
      skip_space();
      if (p_ == end_) return false;
      if (*p_ == ',') {
        ++p_;
        continue;
      }
      if (*p_ != ']') return false;
      ++p_;
      break;
    }
    out = Json::array();
    auto& array = out.get_ref<Json::array_t&>();
    array.reserve(elements_.size() - base);
    for (std::size_t i = base; i < elements_.size(); ++i) array.push_back(std::move(elements_[i]));
    elements_.resize(base);
    return true;
  }

  // The string at p_ (which is '"'), unescaped.
  bool read_string(std::string& out) {
    ++p_;
    const std::uint8_t* run = p_;  // start of the bytes not yet appended
    while (true) {
      if (p_ == end_) return false;
      const std::uint8_t c = *p_;
      if (c == '"') {
        out.append(reinterpret_cast<const char*>(run), static_cast<std::size_t>(p_ - run));
        ++p_;
        return true;
      }
      if (c < 0x20) return false;
      if (c < 0x80 && c != '\\') {
        ++p_;
        continue;
      }
      if (c >= 0x80) {
        const std::size_t n = utf8_sequence(p_, end_);
        if (n == 0) return false;
        p_ += n;
        continue;
      }
      out.append(reinterpret_cast<const char*>(run), static_cast<std::size_t>(p_ - run));
      if (!read_escape(out)) return false;
      run = p_;
    }
  }

  // The escape at p_ (which is '\\').
  bool read_escape(std::string& out) {
    if (end_ - p_ < 2) return false;
    const std::uint8_t e = p_[1];
    p_ += 2;
    switch (e) {
      case '"':
      case '\\':
      case '/':
        out += static_cast<char>(e);
        return true;
      case 'b':
        out += '\b';
        return true;
      case 'f':
        out += '\f';
        return true;
      case 'n':
        out += '\n';
        return true;
      case 'r':
        out += '\r';
        return true;
      case 't':
        out += '\t';
        return true;
      case 'u':
        break;
      default:
        return false;
    }
    std::uint32_t cp = 0;
    if (!read_hex4(cp)) return false;
    if (cp >= 0xDC00 && cp <= 0xDFFF) return false;  // a low surrogate with no high one
    if (cp >= 0xD800 && cp <= 0xDBFF) {
      std::uint32_t low = 0;
      if (end_ - p_ < 2 || p_[0] != '\\' || p_[1] != 'u') return false;
      p_ += 2;
      if (!read_hex4(low) || low < 0xDC00 || low > 0xDFFF) return false;
      cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
    }
    append_utf8(out, cp);
    return true;
  }

  bool read_hex4(std::uint32_t& cp) {
    if (end_ - p_ < 4) return false;
    for (int i = 0; i < 4; ++i) {
      const int d = hex_digit(p_[i]);
      if (d < 0) return false;
      cp = cp * 16 + static_cast<std::uint32_t>(d);
    }
    p_ += 4;
    return true;
  }

  // JSON's number grammar; integers become number_unsigned (no sign) or number_integer (a '-'), as
  // nlohmann types them; anything with a fraction or exponent a double, correctly rounded as strtod.
  bool read_number(Json& out) {
    const std::uint8_t* begin = p_;
    const bool negative = *p_ == '-';
    if (negative) ++p_;
    const auto digits = [this] {
      const std::uint8_t* start = p_;
      while (p_ != end_ && *p_ >= '0' && *p_ <= '9') ++p_;
      return p_ - start;
    };
    const std::uint8_t* int_begin = p_;
    const auto int_digits = digits();
    if (int_digits == 0 || (*int_begin == '0' && int_digits > 1)) return false;
    bool is_float = false;
    if (p_ != end_ && *p_ == '.') {
      ++p_;
      if (digits() == 0) return false;
      is_float = true;
    }
    if (p_ != end_ && (*p_ == 'e' || *p_ == 'E')) {
      ++p_;
      if (p_ != end_ && (*p_ == '+' || *p_ == '-')) ++p_;
      if (digits() == 0) return false;
      is_float = true;
    }
    if (!is_float) {
      std::uint64_t magnitude = 0;
      for (const std::uint8_t* d = int_begin; d != p_; ++d) {
        const auto digit = static_cast<std::uint64_t>(*d - '0');
        if (magnitude > (std::numeric_limits<std::uint64_t>::max() - digit) / 10) return false;
        magnitude = magnitude * 10 + digit;
      }
      if (!negative) {
        out = magnitude;
        return true;
      }
      constexpr auto kMinMagnitude = std::uint64_t{1} << 63;
      if (magnitude > kMinMagnitude) return false;
      out =
          magnitude == kMinMagnitude ? std::numeric_limits<std::int64_t>::min() : -static_cast<std::int64_t>(magnitude);
      return true;
    }
    double value = 0;
    const auto* first = reinterpret_cast<const char*>(begin);
    const auto* last = reinterpret_cast<const char*>(p_);
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec != std::errc() || ptr != last) return false;
    out = value;
    return true;
  }

  const std::uint8_t* p_;
  const std::uint8_t* end_;
  // Members and elements parsed but not yet placed in their object or array, innermost last.
  std::vector<std::pair<std::string, Json>> members_;
  std::vector<Json> elements_;
};

// The writer: nlohmann's serializer (dump) rules, ensure_ascii off, strict UTF-8.
class Writer {
 public:
  Writer(std::string& out, int indent) : out_(out), pretty_(indent >= 0), step_(indent < 0 ? 0 : indent) {}

  void write(const Json& j, std::size_t current) {
    switch (j.type()) {
      case Json::value_t::object:
        write_object(j.get_ref<const Json::object_t&>(), current);
        return;
      case Json::value_t::array:
        write_array(j.get_ref<const Json::array_t&>(), current);
        return;
      case Json::value_t::string:
        write_string(j.get_ref<const std::string&>());
        return;
      case Json::value_t::boolean:
        out_ += j.get<bool>() ? "true" : "false";
        return;
      case Json::value_t::number_integer:
        write_integer(j.get<std::int64_t>());
        return;
      case Json::value_t::number_unsigned:
        write_integer(j.get<std::uint64_t>());
        return;
      case Json::value_t::number_float:
        write_float(j.get<double>());
        return;
      case Json::value_t::null:
        out_ += "null";
        return;
      default:
        out_ += j.dump();  // binary and discarded: never parsed from text; nlohmann's own form
        return;
    }
  }

 private:
  void indent(std::size_t n) { out_.append(n, ' '); }

  void write_object(const Json::object_t& object, std::size_t current) {
    if (object.empty()) {
      out_ += "{}";
      return;
    }
    out_ += pretty_ ? "{\n" : "{";
    const std::size_t inner = current + step_;
    bool first = true;
    for (const auto& [key, value] : object) {
      if (!first) out_ += pretty_ ? ",\n" : ",";
      first = false;
      if (pretty_) indent(inner);
      write_string(key);
      out_ += pretty_ ? ": " : ":";
      write(value, inner);
    }
    if (pretty_) {
      out_ += '\n';
      indent(current);
    }
    out_ += '}';
  }

  void write_array(const Json::array_t& array, std::size_t current) {
    if (array.empty()) {
      out_ += "[]";
      return;
    }
    out_ += pretty_ ? "[\n" : "[";
    const std::size_t inner = current + step_;
    bool first = true;
    for (const Json& value : array) {
      if (!first) out_ += pretty_ ? ",\n" : ",";
      first = false;
      if (pretty_) indent(inner);
      write(value, inner);
    }
    if (pretty_) {
      out_ += '\n';
      indent(current);
    }
    out_ += ']';
  }

  void write_string(const std::string& s) {
    const bool plain = std::all_of(s.begin(), s.end(), [](char c) {
      const auto u = static_cast<unsigned char>(c);
      return u >= 0x20 && u < 0x80 && c != '"' && c != '\\';
    });
    if (plain) {
      out_ += '"';
      out_ += s;
      out_ += '"';
      return;
    }
    // Escapes and non-ASCII text (whose UTF-8 nlohmann checks, throwing where it is invalid) are rare
    // in glTF: nlohmann writes those strings itself.
    out_ += Json(s).dump();
  }

  template <typename Integer>
  void write_integer(Integer v) {
    char buffer[24];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    out_.append(buffer, end);
  }

  void write_float(double v) {
    if (!std::isfinite(v)) {
      out_ += "null";
      return;
    }
    char buffer[64];
    char* end = nlohmann::detail::to_chars(buffer, buffer + sizeof buffer, v);
    out_.append(buffer, end);
  }

  std::string& out_;
  bool pretty_;
  std::size_t step_;
};

}  // namespace

std::optional<Json> read_json_fast(std::span<const std::uint8_t> text) { return Reader(text).run(); }

std::string json_text(const Json& j, int indent) {
  std::string out;
  Writer(out, indent).write(j, 0);
  return out;
}

bool identical_json(const Json& a, const Json& b) {
  if (a.type() != b.type()) return false;
  switch (a.type()) {
    case Json::value_t::object: {
      const auto& x = a.get_ref<const Json::object_t&>();
      const auto& y = b.get_ref<const Json::object_t&>();
      if (x.size() != y.size()) return false;
      for (auto i = x.begin(), k = y.begin(); i != x.end(); ++i, ++k)
        if (i->first != k->first || !identical_json(i->second, k->second)) return false;
      return true;
    }
    case Json::value_t::array: {
      const auto& x = a.get_ref<const Json::array_t&>();
      const auto& y = b.get_ref<const Json::array_t&>();
      if (x.size() != y.size()) return false;
      for (std::size_t i = 0; i < x.size(); ++i)
        if (!identical_json(x[i], y[i])) return false;
      return true;
    }
    case Json::value_t::number_float: {
      const double x = a.get<double>(), y = b.get<double>();
      return std::memcmp(&x, &y, sizeof x) == 0;
    }
    default:
      return a == b;
  }
}

}  // namespace anim
