// Structure-aware mutations for the document fuzz targets (LLVMFuzzerCustomMutator): with some
// probability the input's glTF JSON (plain or a GLB's JSON chunk) is parsed with nlohmann and edited
// where the reader's checks live (indices, counts, types, componentTypes, strides, offsets, lengths,
// sparse, node children with cycles and second parents, skin joints, animation samplers, value
// types); otherwise, and whenever that is not possible, libFuzzer's byte mutations run.
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fuzz/fuzz_input.h"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

using nlohmann::json;
using Rng = std::minstd_rand;

std::size_t below(Rng& rng, std::size_t n) { return n == 0 ? 0 : rng() % n; }

// Nesting deeper than this is left to the byte mutator: nlohmann's parser recurses per level.
constexpr int kMaxMutateDepth = 100;

bool shallow_enough(std::string_view text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxMutateDepth) return false;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return true;
}

// An index-like value: mostly a valid index of a collection of `n`, sometimes its edges.
json index_value(Rng& rng, std::size_t n) {
  switch (below(rng, 8)) {
    case 0:
      return static_cast<std::int64_t>(n);  // one past the end
    case 1:
      return -1;
    case 2:
      return 4294967296LL;
    case 3:
      return 2147483647;
    default:
      return n == 0 ? 0 : below(rng, n);
  }
}

json interesting_number(Rng& rng) {
  static const json kValues[] = {0,
                                 1,
                                 -1,
                                 2,
                                 3,
                                 4,
                                 7,
                                 8,
                                 16,
                                 255,
                                 256,
                                 65535,
                                 65536,
                                 2147483647,
                                 -2147483648LL,
                                 4294967295LL,
                                 4294967296LL,
                                 9007199254740993ULL,
                                 18446744073709551615ULL,
                                 0.5,
                                 -0.0,
                                 1e38,
                                 3.5e38,
                                 1e308,
                                 1e-320};
  return kValues[below(rng, std::size(kValues))];
}

std::size_t size_of(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_array() ? j[key].size() : 0;
}

// A random element of top-level array `key` (nullptr when none).
json* element(json& doc, const char* key, Rng& rng) {
  const std::size_t n = size_of(doc, key);
  if (n == 0) return nullptr;
  json& e = doc[key][below(rng, n)];
  return e.is_object() ? &e : nullptr;
}

// Every value in the tree, for the generic mutations.
void collect(json& j, std::vector<json*>& out) {
  out.push_back(&j);
  if (j.is_object() || j.is_array())
    for (auto& child : j) collect(child, out);
}

void mutate_accessor(json& doc, Rng& rng) {
  json* a = element(doc, "accessors", rng);
  if (!a) return;
  static const int kComponents[] = {5120, 5121, 5122, 5123, 5125, 5126, 5124, 0, 5127};
  static const char* kTypes[] = {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4", "VEC5", ""};
  switch (below(rng, 9)) {
    case 0:
      (*a)["count"] = interesting_number(rng);
      break;
    case 1:
      (*a)["componentType"] = kComponents[below(rng, std::size(kComponents))];
      break;
    case 2:
      (*a)["type"] = kTypes[below(rng, std::size(kTypes))];
      break;
    case 3:
      (*a)["byteOffset"] = interesting_number(rng);
      break;
    case 4:
      (*a)["bufferView"] = index_value(rng, size_of(doc, "bufferViews"));
      break;
    case 5:
      a->erase("bufferView");
      break;  // zero-filled accessor
    case 6:
      (*a)["normalized"] = !a->value("normalized", false);
      break;
    case 7: {  // sparse: add one or edit its parts
      json& sparse = (*a)["sparse"];
      if (!sparse.is_object()) sparse = json::object();
      const std::size_t views = size_of(doc, "bufferViews");
      switch (below(rng, 6)) {
        case 0:
          sparse["count"] = interesting_number(rng);
          break;
        case 1:
          sparse["indices"]["bufferView"] = index_value(rng, views);
          break;
        case 2:
          sparse["indices"]["componentType"] = kComponents[below(rng, std::size(kComponents))];
          break;
        case 3:
          sparse["indices"]["byteOffset"] = interesting_number(rng);
          break;
        case 4:
          sparse["values"]["bufferView"] = index_value(rng, views);
          break;
        default:
          sparse["values"]["byteOffset"] = interesting_number(rng);
          break;
      }
      if (!sparse.contains("count")) sparse["count"] = 1 + below(rng, 4);
      if (!sparse.contains("indices"))
        sparse["indices"] = {{"bufferView", index_value(rng, views)}, {"componentType", 5123}};
      if (!sparse.contains("values")) sparse["values"] = {{"bufferView", index_value(rng, views)}};
      break;
    }
    default:
      (*a)[below(rng, 2) ? "min" : "max"] = json::array({interesting_number(rng)});
      break;
  }
}

void mutate_buffer_view(json& doc, Rng& rng) {
  json* v = element(doc, "bufferViews", rng);
  if (!v) return;
  static const int kStrides[] = {0, 1, 2, 3, 4, 6, 12, 16, 252, 253, 256, 65536};
  switch (below(rng, 5)) {
    case 0:
      (*v)["byteStride"] = kStrides[below(rng, std::size(kStrides))];
      break;
    case 1:
      (*v)["byteOffset"] = interesting_number(rng);
      break;
    case 2:
      (*v)["byteLength"] = interesting_number(rng);
      break;
    case 3:
      (*v)["buffer"] = index_value(rng, size_of(doc, "buffers"));
      break;
    default:
      (*v)["target"] = below(rng, 2) ? 34962 : 1;
      break;
  }
}

void mutate_buffer(json& doc, Rng& rng) {
  json* b = element(doc, "buffers", rng);
  if (!b) return;
  static const char* kUris[] = {"../../../../etc/passwd",
                                "%2Fetc%2Fpasswd",
                                "/proc/self/environ",
                                "file:///etc/passwd",
                                "data:application/octet-stream;base64,AAAA",
                                "data:application/octet-stream;base64,A",
                                "a%00b.bin",
                                "x.bin",
                                "http://example.com/x.bin",
                                "%",
                                "data:,"};
  switch (below(rng, 3)) {
    case 0:
      (*b)["byteLength"] = interesting_number(rng);
      break;
    case 1:
      (*b)["uri"] = kUris[below(rng, std::size(kUris))];
      break;
    default:
      b->erase("uri");
      break;
  }
}

// Node graphs: cycles (a node under itself or its descendant), second parents, bad indices.
void mutate_nodes(json& doc, Rng& rng) {
  const std::size_t n = size_of(doc, "nodes");
  if (n == 0) return;
  const std::size_t index = below(rng, n);
  json& node = doc["nodes"][index];
  if (!node.is_object()) return;
  json& children = node["children"];
  if (!children.is_array()) children = json::array();
  switch (below(rng, 8)) {
    case 0:
      children.push_back(index);
      break;   // itself
    case 1: {  // an ancestor or any node: a cycle or a second parent
      children.push_back(below(rng, n));
      break;
    }
    case 2:
      if (!children.empty()) children.push_back(children[below(rng, children.size())]);
      break;  // duplicate
    case 3:
      children.push_back(index_value(rng, n));
      break;
    case 4:
      node["mesh"] = index_value(rng, size_of(doc, "meshes"));
      break;
    case 5:
      node["skin"] = index_value(rng, size_of(doc, "skins"));
      break;
    case 6: {
      static const char* kKeys[] = {"translation", "rotation", "scale", "matrix", "weights"};
      json values = json::array();
      const std::size_t count = below(rng, 18);
      for (std::size_t i = 0; i < count; ++i) values.push_back(below(rng, 4) ? json(0.5) : interesting_number(rng));
      node[kKeys[below(rng, std::size(kKeys))]] = values;
      break;
    }
    default: {  // the scene's roots
      json* scene = element(doc, "scenes", rng);
      if (scene) (*scene)["nodes"].push_back(index_value(rng, n));
      break;
    }
  }
  if (children.empty()) node.erase("children");
}

void mutate_skin(json& doc, Rng& rng) {
  json* s = element(doc, "skins", rng);
  if (!s) return;
  const std::size_t nodes = size_of(doc, "nodes");
  json& joints = (*s)["joints"];
  if (!joints.is_array()) joints = json::array();
  switch (below(rng, 6)) {
    case 0:
      if (!joints.empty()) joints.push_back(joints[below(rng, joints.size())]);
      break;
    case 1:
      joints.push_back(index_value(rng, nodes));
      break;
    case 2:
      if (!joints.empty()) joints.erase(joints.begin() + static_cast<long>(below(rng, joints.size())));
      break;
    case 3:
      if (joints.size() > 1) std::swap(joints[0], joints[joints.size() - 1]);
      break;
    case 4:
      (*s)["skeleton"] = index_value(rng, nodes);
      break;
    default:
      (*s)["inverseBindMatrices"] = index_value(rng, size_of(doc, "accessors"));
      break;
  }
}

void mutate_animation(json& doc, Rng& rng) {
  json* a = element(doc, "animations", rng);
  if (!a) return;
  const std::size_t accessors = size_of(doc, "accessors");
  static const char* kInterpolations[] = {"LINEAR", "STEP", "CUBICSPLINE", "linear", ""};
  static const char* kPaths[] = {"translation", "rotation", "scale", "weights", "pointer", "matrix"};
  if (below(rng, 2) && size_of(*a, "samplers") > 0) {
    json& sampler = (*a)["samplers"][below(rng, (*a)["samplers"].size())];
    if (!sampler.is_object()) return;
    switch (below(rng, 4)) {
      case 0:
        sampler["input"] = index_value(rng, accessors);
        break;
      case 1:
        sampler["output"] = index_value(rng, accessors);
        break;
      case 2:
        sampler["interpolation"] = kInterpolations[below(rng, std::size(kInterpolations))];
        break;
      default:
        std::swap(sampler["input"], sampler["output"]);
        break;
    }
  } else if (size_of(*a, "channels") > 0) {
    json& channel = (*a)["channels"][below(rng, (*a)["channels"].size())];
    if (!channel.is_object()) return;
    switch (below(rng, 4)) {
      case 0:
        channel["sampler"] = index_value(rng, size_of(*a, "samplers"));
        break;
      case 1:
        channel["target"]["node"] = index_value(rng, size_of(doc, "nodes"));
        break;
      case 2:
        channel["target"]["path"] = kPaths[below(rng, std::size(kPaths))];
        break;
      default:
        (*a)["channels"].push_back(channel);
        break;  // two channels on one target
    }
  }
}

void mutate_mesh(json& doc, Rng& rng) {
  json* m = element(doc, "meshes", rng);
  if (!m || size_of(*m, "primitives") == 0) return;
  json& prim = (*m)["primitives"][below(rng, (*m)["primitives"].size())];
  if (!prim.is_object()) return;
  const std::size_t accessors = size_of(doc, "accessors");
  static const char* kAttributes[] = {"POSITION", "NORMAL", "JOINTS_0", "WEIGHTS_0", "TANGENT", "JOINTS_1"};
  switch (below(rng, 4)) {
    case 0:
      prim["attributes"][kAttributes[below(rng, std::size(kAttributes))]] = index_value(rng, accessors);
      break;
    case 1:
      prim["indices"] = index_value(rng, accessors);
      break;
    case 2:
      prim["mode"] = interesting_number(rng);
      break;
    default:
      prim["targets"].push_back({{"POSITION", index_value(rng, accessors)}});
      break;
  }
}

// Anywhere in the tree: strings become numbers and back, values change type or go away.
void mutate_generic(json& doc, Rng& rng) {
  std::vector<json*> all;
  collect(doc, all);
  json& v = *all[below(rng, all.size())];
  switch (below(rng, 6)) {
    case 0:
      v = v.is_string() ? json(7) : json("7");
      break;
    case 1:
      v = interesting_number(rng);
      break;
    case 2:
      v = below(rng, 2) ? json::array() : json::object();
      break;
    case 3:
      v = nullptr;
      break;
    case 4:
      if (v.is_array() && !v.empty())
        v.erase(v.begin() + static_cast<long>(below(rng, v.size())));
      else if (v.is_object() && !v.empty())
        v.erase(std::next(v.begin(), static_cast<long>(below(rng, v.size()))).key());
      break;
    default:
      if (v.is_number_integer())
        v = v.get<std::int64_t>() + (below(rng, 2) ? 1 : -1);
      else if (v.is_array() && !v.empty())
        v.push_back(v[below(rng, v.size())]);
      break;
  }
}

void mutate_json(json& doc, Rng& rng) {
  const std::size_t steps = 1 + below(rng, 3);
  for (std::size_t i = 0; i < steps; ++i) {
    switch (below(rng, 9)) {
      case 0:
        mutate_accessor(doc, rng);
        break;
      case 1:
        mutate_buffer_view(doc, rng);
        break;
      case 2:
        mutate_buffer(doc, rng);
        break;
      case 3:
        mutate_nodes(doc, rng);
        break;
      case 4:
        mutate_skin(doc, rng);
        break;
      case 5:
        mutate_animation(doc, rng);
        break;
      case 6:
        mutate_mesh(doc, rng);
        break;
      case 7:
        mutate_accessor(doc, rng);
        break;
      default:
        mutate_generic(doc, rng);
        break;
    }
  }
}

std::uint32_t read_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// The structured mutation of header + document into `out`; false when the document's JSON cannot
// be found or parsed.
bool mutate_structure(const std::uint8_t* data, std::size_t size, Rng& rng, std::vector<std::uint8_t>& out) {
  using anim::fuzz::kHeaderBytes;
  if (size <= kHeaderBytes) return false;
  const std::uint8_t* doc = data + kHeaderBytes;
  const std::size_t n = size - kHeaderBytes;
  const bool glb = n >= 20 && std::memcmp(doc, "glTF", 4) == 0;
  std::string_view text;
  const std::uint8_t* rest = nullptr;  // a GLB's chunks after the JSON chunk, kept as they are
  std::size_t rest_size = 0;
  if (glb) {
    const std::uint32_t json_length = read_u32(doc + 12);
    if (json_length > n - 20 || read_u32(doc + 16) != 0x4E4F534Au) return false;
    text = std::string_view(reinterpret_cast<const char*>(doc + 20), json_length);
    rest = doc + 20 + json_length;
    rest_size = n - 20 - json_length;
  } else {
    text = std::string_view(reinterpret_cast<const char*>(doc), n);
  }
  if (!shallow_enough(text)) return false;
  json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return false;
  try {
    mutate_json(j, rng);
  } catch (const nlohmann::json::exception&) {
    return false;  // an edit met a value of another type (e.g. push_back on a string): use bytes
  }
  std::string dumped = j.dump();
  out.assign(data, data + kHeaderBytes);
  if (!glb) {
    out.insert(out.end(), dumped.begin(), dumped.end());
    return true;
  }
  while (dumped.size() % 4 != 0) dumped.push_back(' ');
  out.insert(out.end(), doc, doc + 8);  // magic and version
  put_u32(out, static_cast<std::uint32_t>(12 + 8 + dumped.size() + rest_size));
  put_u32(out, static_cast<std::uint32_t>(dumped.size()));
  put_u32(out, 0x4E4F534Au);
  out.insert(out.end(), dumped.begin(), dumped.end());
  out.insert(out.end(), rest, rest + rest_size);
  return true;
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  Rng rng(seed);
  const std::size_t choice = below(rng, 16);
  if (choice < 2 && size >= anim::fuzz::kHeaderBytes) {  // the options and the UriReader mode
    data[below(rng, anim::fuzz::kHeaderBytes)] = static_cast<std::uint8_t>(rng());
    return size;
  }
  if (choice < 9) {
    std::vector<std::uint8_t> out;
    if (mutate_structure(data, size, rng, out) && out.size() <= max_size) {
      std::memcpy(data, out.data(), out.size());
      return out.size();
    }
  }
  return LLVMFuzzerMutate(data, size, max_size);
}
