// The bytes of a written file's buffer that nothing references (issue 23: no output holds one), read
// from the file itself and independently of libanim's writer: a bufferView that only accessors name
// (and that does not interleave) is referenced where their elements lie (main and sparse data); any
// other view (an image's, a Draco primitive's, an extension's, one with byteStride) is referenced
// whole. A gap of 1-3 bytes before a 4-byte boundary is padding, not dead.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/run.h"

namespace anim::test {

struct DeadBytes {
  std::size_t buffer_bytes = 0;
  std::size_t dead = 0;
  std::string where;  // the first dead range, "[begin, end)"
};

namespace dead_bytes_detail {

inline std::size_t component_bytes(int type) {
  switch (type) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    default:
      return 4;
  }
}

// Bytes of one element, matrix columns padded to 4 bytes as glTF lays them out.
inline std::size_t element_bytes(const nlohmann::json& acc) {
  const std::string type = acc.value("type", "SCALAR");
  const std::size_t c = component_bytes(acc.value("componentType", 5126));
  const int rows = type == "MAT2" ? 2 : type == "MAT3" ? 3 : type == "MAT4" ? 4 : 0;
  if (rows > 0) return static_cast<std::size_t>(rows) * ((rows * c + 3) / 4 * 4);
  const int n = type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 1;
  return static_cast<std::size_t>(n) * c;
}

// Views named anywhere but in accessors (images, extensions, ...).
inline void other_view_refs(const nlohmann::json& j, bool top, std::vector<bool>& named) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      if (top && key == "accessors") continue;
      if (key == "bufferView" && value.is_number_integer() && value.get<long long>() >= 0 &&
          value.get<std::size_t>() < named.size())
        named[value.get<std::size_t>()] = true;
      other_view_refs(value, false, named);
    }
  } else if (j.is_array()) {
    for (const auto& v : j) other_view_refs(v, false, named);
  }
}

}  // namespace dead_bytes_detail

// The dead bytes of buffer 0 (its byteLength) of a .glb or .gltf.
inline DeadBytes dead_bytes(const fs::path& file) {
  using dead_bytes_detail::element_bytes;
  const std::string bytes = read_file_text(file);
  nlohmann::json j;
  DeadBytes out;
  if (bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0) {
    std::uint32_t json_length = 0;
    std::memcpy(&json_length, bytes.data() + 12, 4);
    j = nlohmann::json::parse(bytes.substr(20, json_length));
  } else {
    j = nlohmann::json::parse(bytes);
  }
  if (j.contains("buffers") && !j["buffers"].empty())
    out.buffer_bytes = j["buffers"][0].value("byteLength", std::size_t{0});
  if (out.buffer_bytes == 0) return out;
  const nlohmann::json views = j.value("bufferViews", nlohmann::json::array());
  std::vector<bool> named(views.size(), false), by_accessor(views.size(), false);
  dead_bytes_detail::other_view_refs(j, true, named);
  std::vector<std::pair<std::size_t, std::size_t>> used;  // in the buffer
  const auto view_start = [&](std::size_t v) { return views[v].value("byteOffset", std::size_t{0}); };
  const auto add = [&](std::size_t v, std::size_t offset, std::size_t length) {
    by_accessor[v] = true;
    if (!named[v] && !views[v].contains("byteStride"))
      used.push_back({view_start(v) + offset, view_start(v) + offset + length});
  };
  for (const auto& acc : j.value("accessors", nlohmann::json::array())) {
    const std::size_t count = acc.value("count", std::size_t{0});
    if (acc.contains("bufferView") && count > 0) {
      const std::size_t v = acc["bufferView"].get<std::size_t>();
      const std::size_t stride = views[v].value("byteStride", element_bytes(acc));
      add(v, acc.value("byteOffset", std::size_t{0}), (count - 1) * stride + element_bytes(acc));
    }
    if (acc.contains("sparse")) {
      const auto& s = acc["sparse"];
      const std::size_t n = s.value("count", std::size_t{0});
      add(s["indices"]["bufferView"].get<std::size_t>(), s["indices"].value("byteOffset", std::size_t{0}),
          n * dead_bytes_detail::component_bytes(s["indices"].value("componentType", 5125)));
      add(s["values"]["bufferView"].get<std::size_t>(), s["values"].value("byteOffset", std::size_t{0}),
          n * element_bytes(acc));
    }
  }
  for (std::size_t v = 0; v < views.size(); ++v)
    if (named[v] || !by_accessor[v] || views[v].contains("byteStride"))
      used.push_back({view_start(v), view_start(v) + views[v].value("byteLength", std::size_t{0})});
  std::sort(used.begin(), used.end());
  std::size_t at = 0;
  used.push_back({out.buffer_bytes, out.buffer_bytes});
  for (const auto& [begin, end] : used) {
    if (begin > at && begin - at >= 4) {
      if (out.dead == 0) out.where = "[" + std::to_string(at) + ", " + std::to_string(begin) + ")";
      out.dead += begin - at;
    }
    at = std::max(at, end);
  }
  return out;
}

// Success when no file of `files` (relative to `dir` or absolute) holds a dead byte.
inline ::testing::AssertionResult no_dead_bytes(const fs::path& dir, const std::vector<fs::path>& files) {
  std::string report;
  for (const fs::path& f : files) {
    const fs::path path = f.is_absolute() ? f : dir / f;
    const DeadBytes d = dead_bytes(path);
    if (d.dead > 0)
      report += "\n  " + path.string() + ": " + std::to_string(d.dead) + " of " + std::to_string(d.buffer_bytes) +
                " buffer bytes referenced by nothing, first " + d.where;
  }
  if (report.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "unreferenced buffer bytes:" << report;
}

}  // namespace anim::test
