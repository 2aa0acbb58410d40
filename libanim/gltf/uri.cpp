// Base64 and URI helpers for glTF buffers and images.
#include "libanim/gltf/uri.h"

#include <algorithm>
#include <array>
#include <cctype>

namespace anim {
namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

constexpr std::array<std::int8_t, 256> make_decode_table() {
  std::array<std::int8_t, 256> table{};
  for (auto& v : table) v = -1;
  for (int i = 0; i < 64; ++i) table[static_cast<unsigned char>(kAlphabet[i])] = static_cast<std::int8_t>(i);
  return table;
}
constexpr auto kDecodeTable = make_decode_table();

bool ends_with_ci(std::string_view s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i]) return false;
  return true;
}

}  // namespace

std::string base64_encode(std::span<const std::uint8_t> bytes) {
  std::string out;
  out.resize((bytes.size() + 2) / 3 * 4);
  std::size_t o = 0, i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
    out[o++] = kAlphabet[(v >> 18) & 63];
    out[o++] = kAlphabet[(v >> 12) & 63];
    out[o++] = kAlphabet[(v >> 6) & 63];
    out[o++] = kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t v = bytes[i] << 16;
    if (i + 1 < bytes.size()) v |= bytes[i + 1] << 8;
    out[o++] = kAlphabet[(v >> 18) & 63];
    out[o++] = kAlphabet[(v >> 12) & 63];
    out[o++] = i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out[o++] = '=';
  }
  return out;
}

std::optional<std::vector<std::uint8_t>> base64_decode(std::string_view text) {
  while (!text.empty() && text.back() == '=') text.remove_suffix(1);
  if (text.size() % 4 == 1) return std::nullopt;
  std::vector<std::uint8_t> out;
  out.reserve(text.size() * 3 / 4);
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : text) {
    const int v = kDecodeTable[static_cast<unsigned char>(c)];
    if (v < 0) return std::nullopt;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

bool is_data_uri(std::string_view uri) { return uri.substr(0, 5) == "data:"; }

std::optional<std::vector<std::uint8_t>> decode_data_uri(std::string_view uri) {
  if (!is_data_uri(uri)) return std::nullopt;
  const auto comma = uri.find(',');
  if (comma == std::string_view::npos) return std::nullopt;
  const std::string_view header = uri.substr(5, comma - 5);
  if (header.size() < 7 || header.substr(header.size() - 7) != ";base64") return std::nullopt;
  return base64_decode(uri.substr(comma + 1));
}

std::string data_uri_mime(std::string_view uri) {
  if (!is_data_uri(uri)) return {};
  const auto end = uri.find_first_of(";,");
  return end == std::string_view::npos ? std::string{} : std::string(uri.substr(5, end - 5));
}

std::string make_data_uri(std::string_view mime, std::span<const std::uint8_t> bytes) {
  std::string uri = "data:";
  uri += mime;
  uri += ";base64,";
  uri += base64_encode(bytes);
  return uri;
}

std::string percent_decode(std::string_view uri) {
  std::string out;
  out.reserve(uri.size());
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += static_cast<char>(std::stoi(std::string(uri.substr(i + 1, 2)), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

bool is_relative_uri(std::string_view uri) {
  if (uri.empty() || uri.front() == '/') return false;
  const auto colon = uri.find(':');
  const auto slash = uri.find('/');
  return colon == std::string_view::npos || (slash != std::string_view::npos && slash < colon);
}

bool is_remote_uri(std::string_view uri) {
  if (uri.empty() || uri.front() == '/' || is_relative_uri(uri) || is_data_uri(uri)) return false;
  const std::string_view scheme = uri.substr(0, uri.find(':'));
  auto is_file = scheme.size() == 4;
  for (std::size_t i = 0; is_file && i < 4; ++i)
    is_file = std::tolower(static_cast<unsigned char>(scheme[i])) == "file"[i];
  return !is_file;
}

Result<std::string> uri_file_path(std::string_view uri) {
  auto bad = [&](const std::string& why) { return make_error(ErrorCode::kBadInput, "uri " + why); };
  if (uri.empty()) return bad("is empty");
  if (!is_relative_uri(uri) && uri.front() != '/')
    // The scheme is shown short: the uri is untrusted text and may be megabytes long.
    return bad("has a scheme ('" + std::string(uri.substr(0, std::min<std::size_t>(uri.find(':'), 32))) +
               ":'); only relative file references are read");
  std::string decoded;
  decoded.reserve(uri.size());
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      decoded += uri[i];
      continue;
    }
    if (i + 2 >= uri.size() || !std::isxdigit(static_cast<unsigned char>(uri[i + 1])) ||
        !std::isxdigit(static_cast<unsigned char>(uri[i + 2])))
      return bad("has a '%' not followed by two hex digits");
    const int hi =
        std::isdigit(static_cast<unsigned char>(uri[i + 1])) ? uri[i + 1] - '0' : (std::tolower(uri[i + 1]) - 'a' + 10);
    const int lo =
        std::isdigit(static_cast<unsigned char>(uri[i + 2])) ? uri[i + 2] - '0' : (std::tolower(uri[i + 2]) - 'a' + 10);
    decoded += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  if (decoded.find('\0') != std::string::npos) return bad("holds a NUL byte");
  if (decoded.empty()) return bad("names no file");
  // Drop "." and empty segments; ".." stays for the reader's policy to judge.
  std::string path = decoded.front() == '/' ? "/" : "";
  std::size_t begin = 0;
  while (begin <= decoded.size()) {
    std::size_t end = decoded.find('/', begin);
    if (end == std::string::npos) end = decoded.size();
    const std::string_view segment(decoded.data() + begin, end - begin);
    if (!segment.empty() && segment != ".") {
      if (!path.empty() && path.back() != '/') path += '/';
      path += segment;
    }
    begin = end + 1;
  }
  if (path.empty() || path == "/") return bad("names no file");
  return path;
}

std::string lexically_normal_path(std::string_view path) {
  const bool absolute = !path.empty() && path.front() == '/';
  std::vector<std::string_view> kept;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    std::size_t end = path.find('/', begin);
    if (end == std::string_view::npos) end = path.size();
    const std::string_view segment = path.substr(begin, end - begin);
    begin = end + 1;
    if (segment.empty() || segment == ".") continue;
    if (segment == "..") {
      if (!kept.empty() && kept.back() != "..") {
        kept.pop_back();
        continue;
      }
      if (absolute) continue;  // "/.." is "/"
    }
    kept.push_back(segment);
  }
  std::string out = absolute ? "/" : "";
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (i > 0) out += '/';
    out += kept[i];
  }
  return out;
}

std::string join_path(std::string_view base, std::string_view path) {
  if (!path.empty() && path.front() == '/') return lexically_normal_path(path);
  std::string joined(base);
  joined += '/';
  joined += path;
  return lexically_normal_path(joined);
}

bool path_is_inside(std::string_view path, std::string_view root) {
  const std::string p = lexically_normal_path(path), r = lexically_normal_path(root);
  const bool p_absolute = !p.empty() && p.front() == '/', r_absolute = !r.empty() && r.front() == '/';
  if (p_absolute != r_absolute) return false;
  std::string_view rest = p;
  if (r.empty() || r == "/") {
    if (p_absolute) rest.remove_prefix(1);
  } else {
    if (p.size() < r.size() || p.compare(0, r.size(), r) != 0) return false;
    if (p.size() > r.size() && p[r.size()] != '/') return false;
    rest.remove_prefix(std::min(p.size(), r.size() + 1));
  }
  // Normal relative paths hold ".." only in front: what is left must not climb out of the root.
  return rest != ".." && rest.substr(0, 3) != "../";
}

std::string image_mime(std::span<const std::uint8_t> bytes, std::string_view uri) {
  auto starts = [&](std::initializer_list<std::uint8_t> magic) {
    if (bytes.size() < magic.size()) return false;
    std::size_t i = 0;
    for (const auto b : magic)
      if (bytes[i++] != b) return false;
    return true;
  };
  if (starts({0x89, 'P', 'N', 'G'})) return "image/png";
  if (starts({0xFF, 0xD8, 0xFF})) return "image/jpeg";
  if (bytes.size() >= 12 && starts({'R', 'I', 'F', 'F'}) && bytes[8] == 'W' && bytes[9] == 'E' && bytes[10] == 'B' &&
      bytes[11] == 'P')
    return "image/webp";
  if (starts({0xAB, 'K', 'T', 'X', ' ', '2', '0'})) return "image/ktx2";
  if (ends_with_ci(uri, ".png")) return "image/png";
  if (ends_with_ci(uri, ".jpg") || ends_with_ci(uri, ".jpeg")) return "image/jpeg";
  if (ends_with_ci(uri, ".webp")) return "image/webp";
  if (ends_with_ci(uri, ".ktx2")) return "image/ktx2";
  return "application/octet-stream";
}

}  // namespace anim
