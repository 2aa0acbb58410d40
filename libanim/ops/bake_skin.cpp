// The document-level skin bake: read each skinned node's mesh once, pose the joints, run the kernel,
// write the results as new accessors and meshes, then drop the skins nothing uses any more.
#include "libanim/ops/bake_skin.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <map>

#include "libanim/core/limits.h"
#include "libanim/gltf/accessor.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/draco_mesh.h"
#include "libanim/gltf/scene_io.h"

namespace anim {
namespace {

constexpr const char* kDraco = "KHR_draco_mesh_compression";

Error bad(std::string message, std::string pointer) {
  return make_error(ErrorCode::kBadInput, std::move(message), std::move(pointer));
}

std::string primitive_pointer(int mesh, std::size_t primitive) {
  return pointer_to("meshes", mesh) + "/primitives/" + std::to_string(primitive);
}

bool is_draco(const Json& primitive) {
  return primitive.contains("extensions") && primitive["extensions"].is_object() &&
         primitive["extensions"].contains(kDraco);
}

bool is_influence(const std::string& semantic) {
  return semantic.rfind("JOINTS_", 0) == 0 || semantic.rfind("WEIGHTS_", 0) == 0;
}

bool is_skinned_semantic(const std::string& semantic) {
  return semantic == "POSITION" || semantic == "NORMAL" || semantic == "TANGENT";
}

// The accessor `value` names, of one of `types`. Checked here although the reader validates
// references at load: the reads below trust the index and the element size, so a dangling index or
// a wrong type must never reach them.
Result<int> accessor_ref(const Document& doc, const Json& value, std::initializer_list<const char*> types,
                         const std::string& what, const std::string& at) {
  if (!value.is_number_integer()) return bad(what + " must be an accessor index", at);
  const std::size_t count = count_of(doc.json, "accessors");
  const bool in_range = value.is_number_unsigned() ? value.get<std::uint64_t>() < count
                                                   : value.get<std::int64_t>() >= 0 && static_cast<std::uint64_t>(value.get<std::int64_t>()) < count;
  if (!in_range)
    return bad(what + " names accessor " + value.dump() + ", but the file has " + std::to_string(count) + " accessors", at);
  const auto index = static_cast<std::size_t>(value.get<std::uint64_t>());
  const Json& acc = doc.json["accessors"][index];
  const std::string type = acc.is_object() && acc.contains("type") && acc["type"].is_string() ? acc["type"].get<std::string>() : "";
  std::string allowed;
  for (const char* t : types) {
    if (type == t) return static_cast<int>(index);
    allowed += (allowed.empty() ? "" : " or ") + std::string(t);
  }
  return bad(what + " must be a " + allowed + " accessor, not " + (type.empty() ? "an accessor without a type" : "'" + type + "'") +
                 " (" + pointer_to("accessors", index) + ")",
             at);
}

// Decoded Draco bytes (tightly packed, the accessor's format) as numbers.
double component_at(const DecodedAttribute& a, std::size_t i) {
  const std::uint8_t* p = a.bytes.data() + i * component_size(a.component_type);
  switch (a.component_type) {
    case kComponentFloat: { float f; std::memcpy(&f, p, 4); return f; }
    case kComponentUnsignedByte: return a.normalized ? p[0] / 255.0 : p[0];
    case kComponentByte: { const auto v = static_cast<std::int8_t>(p[0]); return a.normalized ? std::max(v / 127.0, -1.0) : v; }
    case kComponentUnsignedShort: { std::uint16_t v; std::memcpy(&v, p, 2); return a.normalized ? v / 65535.0 : v; }
    case kComponentShort: { std::int16_t v; std::memcpy(&v, p, 2); return a.normalized ? std::max(v / 32767.0, -1.0) : v; }
    case kComponentUnsignedInt: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    default: return 0;
  }
}

std::vector<float> decoded_floats(const DecodedAttribute& a) {
  std::vector<float> out(a.bytes.size() / std::max(1, component_size(a.component_type)));
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(component_at(a, i));
  return out;
}

// One primitive's vertex data as read from the file (before morphing, normalising and skinning).
struct PrimitiveData {
  bool skinned = true;  // false: a morph-only mesh (no influences read or removed)
  std::size_t vertex_count = 0;
  std::vector<float> positions, normals, tangents;
  std::vector<std::vector<float>> target_positions, target_normals, target_tangents;  // 3 per vertex
  std::vector<std::uint32_t> joints;  // per_vertex per vertex, as in the file
  std::vector<float> weights;
  int per_vertex = 4;
  bool draco = false;
  DecodedMesh decoded;  // Draco input: every attribute and the indices, to rewrite as plain data
};

struct Attribute {
  std::vector<float> floats;
  std::vector<std::uint32_t> uints;
};

Result<std::vector<float>> read_floats(const Document& doc, const Json& attributes, const std::string& semantic,
                                       std::size_t components, std::size_t vertex_count, const std::string& where) {
  const std::string at = where + "/" + semantic;
  static constexpr const char* kTypeOf[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
  auto index = accessor_ref(doc, attributes[semantic], {kTypeOf[components]}, semantic, at);
  if (!index) return index.error();
  auto values = read_accessor_floats(doc, *index);
  if (!values) return make_error(values.error().code, values.error().message, values.error().pointer.empty() ? at : values.error().pointer);
  if (vertex_count != 0 && values->size() != vertex_count * components)
    return bad(semantic + " holds " + std::to_string(values->size() / std::max<std::size_t>(1, components)) +
                   " elements of " + std::to_string(components) + ", POSITION " + std::to_string(vertex_count),
               at);
  return values;
}

Result<PrimitiveData> read_primitive(const Document& doc, int mesh, std::size_t index, bool skinned) {
  const std::string where = primitive_pointer(mesh, index);
  const Json& prim = doc.json["meshes"][mesh]["primitives"][index];
  if (!prim.contains("attributes") || !prim["attributes"].is_object()) return bad("missing 'attributes'", where);
  const Json& attributes = prim["attributes"];
  const std::string aw = where + "/attributes";
  PrimitiveData data;
  data.skinned = skinned;
  if (!attributes.contains("POSITION")) return bad(std::string("a ") + (skinned ? "skinned" : "morphed") + " primitive needs POSITION", aw);
  if (skinned && (!attributes.contains("JOINTS_0") || !attributes.contains("WEIGHTS_0")))
    return bad("a primitive of a skinned mesh needs JOINTS_0 and WEIGHTS_0", aw);
  const bool second_set = skinned && (attributes.contains("JOINTS_1") || attributes.contains("WEIGHTS_1"));
  if (second_set && !(attributes.contains("JOINTS_1") && attributes.contains("WEIGHTS_1")))
    return bad("JOINTS_1 and WEIGHTS_1 must come together", aw);
  if (skinned && (attributes.contains("JOINTS_2") || attributes.contains("WEIGHTS_2")))
    return make_error(ErrorCode::kUnsupported, "more than 8 influences per vertex (JOINTS_2) are not supported", aw);
  data.per_vertex = second_set ? 8 : 4;
  const int sets = !skinned ? 0 : second_set ? 2 : 1;
  std::vector<std::vector<float>> weight_sets(sets);
  std::vector<std::vector<std::uint32_t>> joint_sets(sets);

  if (is_draco(prim)) {
    if (prim.contains("targets"))
      return make_error(ErrorCode::kUnsupported, "Draco-compressed primitives with morph targets are not supported", where);
    auto decoded = decode_draco_primitive(doc, mesh, static_cast<int>(index));
    if (!decoded) return decoded.error();
    data.draco = true;
    data.vertex_count = decoded->vertex_count;
    for (const DecodedAttribute& a : decoded->attributes) {
      if (a.semantic == "POSITION") data.positions = decoded_floats(a);
      if (a.semantic == "NORMAL") data.normals = decoded_floats(a);
      if (a.semantic == "TANGENT") data.tangents = decoded_floats(a);
      for (int s = 0; s < sets; ++s) {
        if (a.semantic == "WEIGHTS_" + std::to_string(s)) weight_sets[s] = decoded_floats(a);
        if (a.semantic == "JOINTS_" + std::to_string(s)) {
          joint_sets[s].resize(a.bytes.size() / std::max(1, component_size(a.component_type)));
          for (std::size_t i = 0; i < joint_sets[s].size(); ++i) {
            // A float joint index beyond uint32 would not convert (undefined behaviour): such a
            // value names no joint, and the joint-count check below rejects 2^32 - 1.
            const double j = component_at(a, i);
            joint_sets[s][i] = j >= 0 && j < 4294967295.0 ? static_cast<std::uint32_t>(j) : 0xFFFFFFFFu;
          }
        }
      }
    }
    // Attributes outside the Draco data keep their own accessors in glTF, but Draco reorders
    // vertices, so they could not line up with the decoded ones.
    for (const auto& [semantic, acc] : attributes.items()) {
      const bool compressed = std::any_of(decoded->attributes.begin(), decoded->attributes.end(),
                                          [&name = semantic](const DecodedAttribute& a) { return a.semantic == name; });
      if (!compressed) return make_error(ErrorCode::kUnsupported, semantic + " is not in the Draco data", aw + "/" + semantic);
    }
    data.decoded = std::move(*decoded);
  } else {
    auto positions = read_floats(doc, attributes, "POSITION", 3, 0, aw);
    if (!positions) return positions.error();
    data.positions = std::move(*positions);
    data.vertex_count = data.positions.size() / 3;
    if (attributes.contains("NORMAL")) {
      auto v = read_floats(doc, attributes, "NORMAL", 3, data.vertex_count, aw);
      if (!v) return v.error();
      data.normals = std::move(*v);
    }
    if (attributes.contains("TANGENT")) {
      auto v = read_floats(doc, attributes, "TANGENT", 4, data.vertex_count, aw);
      if (!v) return v.error();
      data.tangents = std::move(*v);
    }
    for (int s = 0; s < sets; ++s) {
      const std::string js = "JOINTS_" + std::to_string(s), ws = "WEIGHTS_" + std::to_string(s);
      auto w = read_floats(doc, attributes, ws, 4, data.vertex_count, aw);
      if (!w) return w.error();
      weight_sets[s] = std::move(*w);
      auto joints_index = accessor_ref(doc, attributes[js], {"VEC4"}, js, aw + "/" + js);
      if (!joints_index) return joints_index.error();
      auto j = read_accessor_uints(doc, *joints_index);
      if (!j) return j.error();
      joint_sets[s] = std::move(*j);
    }
    if (prim.contains("targets")) {
      if (!prim["targets"].is_array()) return bad("'targets' must be an array", where + "/targets");
      for (std::size_t k = 0; k < prim["targets"].size(); ++k) {
        const Json& target = prim["targets"][k];
        const std::string tw = where + "/targets/" + std::to_string(k);
        if (!target.is_object()) return bad("a morph target must be an object", tw);
        auto read_target = [&](const char* semantic, std::vector<std::vector<float>>& into, bool wanted) -> Result<void> {
          if (!target.contains(semantic)) {
            if (wanted) into.emplace_back(data.vertex_count * 3, 0.0f);
            return {};
          }
          auto v = read_floats(doc, target, semantic, 3, data.vertex_count, tw);
          if (!v) return v.error();
          into.push_back(std::move(*v));
          return {};
        };
        ANIM_TRY(read_target("POSITION", data.target_positions, true));
        ANIM_TRY(read_target("NORMAL", data.target_normals, !data.normals.empty()));
        ANIM_TRY(read_target("TANGENT", data.target_tangents, !data.tangents.empty()));
      }
    }
  }
  for (int s = 0; s < sets; ++s) {
    const std::string js = "JOINTS_" + std::to_string(s), ws = "WEIGHTS_" + std::to_string(s);
    if (joint_sets[s].size() != data.vertex_count * 4) return bad(js + " must hold 4 joints per vertex", aw + "/" + js);
    if (weight_sets[s].size() != data.vertex_count * 4) return bad(ws + " must hold 4 weights per vertex", aw + "/" + ws);
  }
  data.joints.resize(data.vertex_count * data.per_vertex);
  data.weights.resize(data.vertex_count * data.per_vertex);
  for (std::size_t v = 0; v < data.vertex_count; ++v)
    for (int s = 0; s < sets; ++s)
      for (int k = 0; k < 4; ++k) {
        data.joints[v * data.per_vertex + s * 4 + k] = joint_sets[s][v * 4 + k];
        data.weights[v * data.per_vertex + s * 4 + k] = weight_sets[s][v * 4 + k];
      }
  return data;
}

// The skin of one baked node: joints and inverse bind matrices.
struct SkinData {
  std::vector<int> joints;
  std::vector<glm::mat4> inverse_binds;
};

Result<SkinData> read_skin(const Document& doc, int index) {
  const std::string where = pointer_to("skins", index);
  const Json& skin = doc.json["skins"][index];
  if (!skin.is_object() || !skin.contains("joints") || !skin["joints"].is_array() || skin["joints"].empty())
    return bad("a skin needs a non-empty 'joints' array", where);
  SkinData data;
  const std::size_t nodes = count_of(doc.json, "nodes");
  for (std::size_t k = 0; k < skin["joints"].size(); ++k) {
    const Json& j = skin["joints"][k];
    if (!j.is_number_integer() || j.get<long long>() < 0 || j.get<std::size_t>() >= nodes)
      return bad("joint is not a node of this file", where + "/joints/" + std::to_string(k));
    data.joints.push_back(j.get<int>());
  }
  if (data.joints.size() >= 0xFFFF)
    return make_error(ErrorCode::kUnsupported, "skins of 65535 joints or more are not supported", where + "/joints");
  data.inverse_binds.assign(data.joints.size(), glm::mat4(1.0f));
  if (skin.contains("inverseBindMatrices")) {
    const std::string iw = where + "/inverseBindMatrices";
    auto acc = accessor_ref(doc, skin["inverseBindMatrices"], {"MAT4"}, "inverseBindMatrices", iw);
    if (!acc) return acc.error();
    auto m = read_accessor_floats(doc, *acc);
    if (!m) return m.error();
    if (m->size() < data.joints.size() * 16) return bad("fewer inverse bind matrices than joints", iw);
    for (std::size_t k = 0; k < data.joints.size(); ++k) std::memcpy(&data.inverse_binds[k][0][0], m->data() + k * 16, 64);
  }
  return data;
}

// The morph weights in effect on `node`: an animated value, else the node's, else the mesh's.
Result<std::vector<float>> morph_weights(const Document& doc, const Pose& pose, int node, int mesh, std::size_t targets) {
  std::vector<float> w(targets, 0.0f);
  const std::vector<float>* animated =
      static_cast<std::size_t>(node) < pose.weights.size() && !pose.weights[node].empty() ? &pose.weights[node] : nullptr;
  const Json* fixed = nullptr;
  std::string where;
  if (doc.json["nodes"][node].contains("weights")) {
    fixed = &doc.json["nodes"][node]["weights"];
    where = pointer_to("nodes", node) + "/weights";
  } else if (doc.json["meshes"][mesh].contains("weights")) {
    fixed = &doc.json["meshes"][mesh]["weights"];
    where = pointer_to("meshes", mesh) + "/weights";
  }
  for (std::size_t k = 0; k < targets; ++k) {
    if (animated && k < animated->size()) {
      w[k] = (*animated)[k];
    } else if (!animated && fixed && fixed->is_array() && k < fixed->size()) {
      // A double beyond float's range does not convert (undefined behaviour): checked first.
      const Json& v = (*fixed)[k];
      if (!v.is_number() || !(std::fabs(v.get<double>()) <= FLT_MAX))
        return bad("a morph weight must be a finite number", where + "/" + std::to_string(k));
      w[k] = static_cast<float>(v.get<double>());
    }
  }
  return w;
}

// One skinned node to bake and everything its bake needs.
struct NodeBake {
  int node = -1;
  int mesh = -1;
  int skin = -1;  // -1: a morph-only mesh (no skin): baked by its weights alone
  bool in_place = false;  // takes over the original mesh (every user of that mesh is baked)
  std::vector<Influences> influences;  // per primitive, normalised for this skin
};

struct Posed {
  std::vector<glm::mat4> world;
  Pose pose;
};

Posed pose_at(const NodeTree& tree, const Clip* clip, float t) {
  Posed p;
  p.pose = rest_pose(tree);
  if (!clip) {
    p.world = world_matrices(tree);
    return p;
  }
  apply_clip(*clip, t, p.pose);
  // Nodes no channel animates keep their exact matrices; animated ones use the sampled TRS.
  NodeTree posed = tree;
  for (const Channel& c : clip->channels)
    if (c.node >= 0 && (c.path == TrackPath::kTranslation || c.path == TrackPath::kRotation || c.path == TrackPath::kScale))
      posed.local_matrix[c.node] = to_matrix(p.pose.local[c.node]);
  p.world = world_matrices(posed);
  return p;
}

// The skinned vertex data of one primitive at one instant.
struct Skinned {
  std::vector<float> positions, normals, tangents;
};

// Unit normals (3 floats each) and tangents (xyz of 4) after morphing, as skinning leaves them.
void renormalise(std::vector<float>& v, int stride) {
  for (std::size_t i = 0; i + stride <= v.size(); i += stride) {
    const glm::vec3 d(v[i], v[i + 1], v[i + 2]);
    const float len = glm::length(d);
    if (len > 0.0f)
      for (int c = 0; c < 3; ++c) v[i + c] /= len;
  }
}

// skin == nullptr: a morph-only mesh, morphed and left in the node's space.
Result<Skinned> skin_primitive(const Document& doc, const PrimitiveData& data, const Influences* influences,
                               const SkinData* skin, const Posed& posed, const NodeBake& bake, SkinMethod method,
                               int threads) {
  SkinPalette palette;
  if (skin) {
    const glm::mat4& global = posed.world[bake.node];
    if (!(std::fabs(glm::determinant(global)) > 1e-30f))
      return bad("the skinned mesh node's global transform is singular", pointer_to("nodes", bake.node));
    std::vector<glm::mat4> joint_globals(skin->joints.size()), joints(skin->joints.size());
    for (std::size_t k = 0; k < skin->joints.size(); ++k) joint_globals[k] = posed.world[skin->joints[k]];
    joint_matrices(glm::inverse(global), joint_globals, skin->inverse_binds, joints);
    palette = SkinPalette(joints, method);
  }

  std::vector<float> positions = data.positions, normals = data.normals, tangents = data.tangents;
  if (!data.target_positions.empty()) {
    auto weights = morph_weights(doc, posed.pose, bake.node, bake.mesh, data.target_positions.size());
    if (!weights) return weights.error();
    const std::vector<float>& w = *weights;
    auto morph = [&](std::vector<float>& base, const std::vector<std::vector<float>>& targets, int stride) {
      if (targets.empty() || base.empty()) return;
      if (stride == 3) {
        std::vector<std::span<const float>> spans(targets.begin(), targets.end());
        apply_morph_targets(base, spans, w);
        return;
      }
      // Tangent targets move xyz; w (handedness) is not a morphable quantity.
      std::vector<float> xyz(data.vertex_count * 3);
      for (std::size_t v = 0; v < data.vertex_count; ++v)
        for (int c = 0; c < 3; ++c) xyz[v * 3 + c] = base[v * 4 + c];
      std::vector<std::span<const float>> spans(targets.begin(), targets.end());
      apply_morph_targets(xyz, spans, w);
      for (std::size_t v = 0; v < data.vertex_count; ++v)
        for (int c = 0; c < 3; ++c) base[v * 4 + c] = xyz[v * 3 + c];
    };
    morph(positions, data.target_positions, 3);
    morph(normals, data.target_normals, 3);
    morph(tangents, data.target_tangents, 4);
  }
  Skinned out;
  if (!skin) {
    renormalise(normals, 3);
    renormalise(tangents, 4);
    out.positions = std::move(positions);
    out.normals = std::move(normals);
    out.tangents = std::move(tangents);
    return out;
  }
  out.positions.resize(positions.size());
  out.normals.resize(normals.size());
  out.tangents.resize(tangents.size());
  const SkinInput in{positions, normals, tangents, influences};
  skin_vertices_parallel(in, palette, SkinOutput{out.positions, out.normals, out.tangents}, threads);
  return out;
}

// Writes a Draco-decoded attribute as a plain accessor in its own format.
int add_decoded_accessor(Document& doc, const DecodedAttribute& a, std::size_t count) {
  static constexpr const char* kTypes[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
  Json acc = Json::object();
  acc["bufferView"] = add_buffer_view(doc, a.bytes);
  acc["componentType"] = a.component_type;
  if (a.normalized) acc["normalized"] = true;
  acc["count"] = count;
  acc["type"] = kTypes[a.components];
  doc.json["accessors"].push_back(std::move(acc));
  return static_cast<int>(doc.json["accessors"].size() - 1);
}

int add_index_accessor(Document& doc, const std::vector<std::uint32_t>& indices) {
  const std::uint32_t max_index = indices.empty() ? 0 : *std::max_element(indices.begin(), indices.end());
  const int type = max_index <= 0xFFFF ? kComponentUnsignedShort : kComponentUnsignedInt;
  const int size = component_size(type);
  Bytes bytes(indices.size() * size);
  for (std::size_t i = 0; i < indices.size(); ++i) std::memcpy(bytes.data() + i * size, &indices[i], size);  // little-endian
  Json acc = Json::object();
  acc["bufferView"] = add_buffer_view(doc, bytes);
  doc.json["bufferViews"].back()["target"] = 34963;
  acc["componentType"] = type;
  acc["count"] = indices.size();
  acc["type"] = "SCALAR";
  doc.json["accessors"].push_back(std::move(acc));
  return static_cast<int>(doc.json["accessors"].size() - 1);
}

// The primitive JSON of a plain baked primitive: skinned attributes replaced, influences and
// targets gone; a Draco input's other attributes and indices written out as plain accessors.
Json plain_primitive(Document& doc, const Json& original, const PrimitiveData& data, const Skinned& s) {
  Json prim = original;
  Json& attributes = prim["attributes"];
  for (auto it = attributes.begin(); it != attributes.end();)
    it = is_influence(it.key()) && data.skinned ? attributes.erase(it) : std::next(it);
  if (data.draco) {
    for (const DecodedAttribute& a : data.decoded.attributes)
      if (!is_influence(a.semantic) && !is_skinned_semantic(a.semantic))
        attributes[a.semantic] = add_decoded_accessor(doc, a, data.vertex_count);
    if (prim.contains("indices")) prim["indices"] = add_index_accessor(doc, data.decoded.indices);
    prim["extensions"].erase(kDraco);
    if (prim["extensions"].empty()) prim.erase("extensions");
  }
  attributes["POSITION"] = add_float_accessor(doc, s.positions, "VEC3", true);
  if (!s.normals.empty()) attributes["NORMAL"] = add_float_accessor(doc, s.normals, "VEC3", false);
  if (!s.tangents.empty()) attributes["TANGENT"] = add_float_accessor(doc, s.tangents, "VEC4", false);
  prim.erase("targets");
  return prim;
}

// The same primitive compressed with Draco: every attribute but the influences, as floats.
Result<Json> draco_primitive(Document& doc, const Json& original, const PrimitiveData& data, const Skinned& s,
                             const DracoEncodeOptions& options, const std::string& where) {
  if (original.value("mode", 4) != 4)
    return make_error(ErrorCode::kUnsupported, "--draco compresses triangle lists only (mode 4)", where + "/mode");
  DecodedMesh mesh;
  mesh.vertex_count = data.vertex_count;
  auto add = [&](const std::string& semantic, const std::vector<float>& values, int components) {
    DecodedAttribute a;
    a.semantic = semantic;
    a.components = components;
    a.bytes.resize(values.size() * sizeof(float));
    std::memcpy(a.bytes.data(), values.data(), a.bytes.size());
    mesh.attributes.push_back(std::move(a));
  };
  add("POSITION", s.positions, 3);
  if (!s.normals.empty()) add("NORMAL", s.normals, 3);
  if (!s.tangents.empty()) add("TANGENT", s.tangents, 4);
  if (data.draco) {
    for (const DecodedAttribute& a : data.decoded.attributes)
      if (!(is_influence(a.semantic) && data.skinned) && !is_skinned_semantic(a.semantic)) add(a.semantic, decoded_floats(a), a.components);
    mesh.indices = data.decoded.indices;
  } else {
    for (const auto& [semantic, acc] : original["attributes"].items()) {
      if ((is_influence(semantic) && data.skinned) || is_skinned_semantic(semantic)) continue;
      auto index = accessor_ref(doc, acc, {"SCALAR", "VEC2", "VEC3", "VEC4"}, semantic, where + "/attributes/" + semantic);
      if (!index) return index.error();
      auto values = read_accessor_floats(doc, *index);
      if (!values) return values.error();
      const std::size_t components = type_components(doc.json["accessors"][*index]["type"].get<std::string>());
      if (values->size() != data.vertex_count * components)
        return bad(semantic + " holds " + std::to_string(values->size() / components) + " elements, POSITION " +
                       std::to_string(data.vertex_count),
                   where + "/attributes/" + semantic);
      add(semantic, *values, static_cast<int>(components));
    }
    if (original.contains("indices")) {
      auto index = accessor_ref(doc, original["indices"], {"SCALAR"}, "indices", where + "/indices");
      if (!index) return index.error();
      auto indices = read_accessor_uints(doc, *index);
      if (!indices) return indices.error();
      for (const std::uint32_t i : *indices)
        if (i >= data.vertex_count)
          return bad("index " + std::to_string(i) + " names no vertex (POSITION has " + std::to_string(data.vertex_count) + ")",
                     where + "/indices");
      mesh.indices = std::move(*indices);
    } else {
      mesh.indices.resize(data.vertex_count);
      for (std::size_t i = 0; i < data.vertex_count; ++i) mesh.indices[i] = static_cast<std::uint32_t>(i);
    }
  }
  auto encoded = encode_draco_mesh(mesh, options);
  if (!encoded) return make_error(encoded.error().code, encoded.error().message, where);
  // The accessors must declare what a decoder produces, which Draco's vertex merging changes.
  std::vector<DracoAttributeRequest> requests;
  for (std::size_t i = 0; i < mesh.attributes.size(); ++i)
    requests.push_back({mesh.attributes[i].semantic, encoded->attribute_ids[i].second, kComponentFloat,
                        mesh.attributes[i].components, false});
  auto decoded = decode_draco_mesh(encoded->bytes, requests);
  if (!decoded) return make_error(ErrorCode::kInternal, "Draco output does not decode: " + decoded.error().message, where);
  static constexpr const char* kTypes[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
  Json prim = original;
  prim.erase("targets");
  prim["attributes"] = Json::object();
  Json ids = Json::object();
  for (std::size_t i = 0; i < decoded->attributes.size(); ++i) {
    const DecodedAttribute& a = decoded->attributes[i];
    Json acc = {{"componentType", kComponentFloat}, {"count", decoded->vertex_count}, {"type", kTypes[a.components]}};
    if (a.semantic == "POSITION") {
      const std::vector<float> v = decoded_floats(a);
      std::vector<float> lo(v.begin(), v.begin() + 3), hi = lo;
      for (std::size_t k = 0; k < v.size(); ++k) {
        lo[k % 3] = std::min(lo[k % 3], v[k]);
        hi[k % 3] = std::max(hi[k % 3], v[k]);
      }
      acc["max"] = hi;
      acc["min"] = lo;
    }
    doc.json["accessors"].push_back(std::move(acc));
    prim["attributes"][a.semantic] = doc.json["accessors"].size() - 1;
    ids[a.semantic] = encoded->attribute_ids[i].second;
  }
  const std::uint32_t max_index =
      decoded->indices.empty() ? 0 : *std::max_element(decoded->indices.begin(), decoded->indices.end());
  doc.json["accessors"].push_back({{"componentType", max_index <= 0xFFFF ? kComponentUnsignedShort : kComponentUnsignedInt},
                                   {"count", decoded->indices.size()},
                                   {"type", "SCALAR"}});
  prim["indices"] = doc.json["accessors"].size() - 1;
  if (!prim.contains("extensions") || !prim["extensions"].is_object()) prim["extensions"] = Json::object();
  prim["extensions"][kDraco] = {{"bufferView", add_buffer_view(doc, encoded->bytes)}, {"attributes", ids}};
  return prim;
}

void set_extension_listed(Json& json, const char* list, bool listed) {
  auto it = json.find(list);
  const bool present = it != json.end() && it->is_array() && std::find(it->begin(), it->end(), kDraco) != it->end();
  if (listed == present) return;
  if (listed) {
    if (it == json.end() || !it->is_array()) json[list] = Json::array();
    json[list].push_back(kDraco);
    return;
  }
  Json kept = Json::array();
  for (const auto& n : *it)
    if (n != kDraco) kept.push_back(n);
  if (kept.empty())
    json.erase(list);
  else
    *it = std::move(kept);
}

bool document_uses_draco(const Json& json) {
  for (std::size_t m = 0; m < count_of(json, "meshes"); ++m)
    if (json["meshes"][m].contains("primitives") && json["meshes"][m]["primitives"].is_array())
      for (const auto& p : json["meshes"][m]["primitives"])
        if (is_draco(p)) return true;
  return false;
}

// Channels that set the morph weights of baked nodes animate targets that no longer exist.
void remove_weight_channels(Json& json, const std::vector<char>& baked_node) {
  if (!json.contains("animations") || !json["animations"].is_array()) return;
  Json kept_animations = Json::array();
  for (Json& animation : json["animations"]) {
    if (!animation.is_object() || !animation.contains("channels") || !animation["channels"].is_array()) {
      kept_animations.push_back(std::move(animation));
      continue;
    }
    Json channels = Json::array();
    bool removed = false;
    for (Json& c : animation["channels"]) {
      const Json& target = c.contains("target") ? c["target"] : Json();
      const bool drop = target.is_object() && target.value("path", "") == "weights" && target.contains("node") &&
                        target["node"].is_number_integer() && target["node"].get<std::size_t>() < baked_node.size() &&
                        baked_node[target["node"].get<std::size_t>()];
      removed = removed || drop;
      if (!drop) channels.push_back(std::move(c));
    }
    if (!removed) {
      animation["channels"] = std::move(channels);
      kept_animations.push_back(std::move(animation));
      continue;
    }
    if (channels.empty()) continue;  // glTF requires at least one channel
    // Keep the samplers still referenced, in order.
    const Json samplers = animation.value("samplers", Json::array());
    std::vector<long long> new_index(samplers.size(), -1);
    for (const Json& c : channels)
      if (c.contains("sampler") && c["sampler"].is_number_integer() && c["sampler"].get<std::size_t>() < samplers.size())
        new_index[c["sampler"].get<std::size_t>()] = 0;
    Json kept_samplers = Json::array();
    for (std::size_t s = 0; s < samplers.size(); ++s)
      if (new_index[s] >= 0) {
        new_index[s] = static_cast<long long>(kept_samplers.size());
        kept_samplers.push_back(samplers[s]);
      }
    for (Json& c : channels)
      if (c.contains("sampler") && c["sampler"].is_number_integer() && c["sampler"].get<std::size_t>() < samplers.size())
        c["sampler"] = new_index[c["sampler"].get<std::size_t>()];
    animation["channels"] = std::move(channels);
    animation["samplers"] = std::move(kept_samplers);
    kept_animations.push_back(std::move(animation));
  }
  if (kept_animations.empty())
    json.erase("animations");
  else
    json["animations"] = std::move(kept_animations);
}

// Skins that the bake left without a node, dropped with their references renumbered.
void remove_orphaned_skins(Json& json, const std::vector<char>& used_before) {
  const std::size_t n = count_of(json, "skins");
  std::vector<char> used(n, 0);
  for (std::size_t i = 0; i < count_of(json, "nodes"); ++i)
    if (json["nodes"][i].contains("skin") && json["nodes"][i]["skin"].is_number_integer() &&
        json["nodes"][i]["skin"].get<std::size_t>() < n)
      used[json["nodes"][i]["skin"].get<std::size_t>()] = 1;
  std::vector<long long> new_index(n, -1);
  Json kept = Json::array();
  for (std::size_t s = 0; s < n; ++s)
    if (used[s] || !used_before[s]) {
      new_index[s] = static_cast<long long>(kept.size());
      kept.push_back(std::move(json["skins"][s]));
    }
  if (kept.size() == n) {
    for (std::size_t s = 0; s < n; ++s) json["skins"][s] = std::move(kept[s]);
    return;
  }
  for (std::size_t i = 0; i < count_of(json, "nodes"); ++i) {
    Json& node = json["nodes"][i];
    if (node.contains("skin") && node["skin"].is_number_integer() && node["skin"].get<std::size_t>() < n)
      node["skin"] = new_index[node["skin"].get<std::size_t>()];
  }
  if (kept.empty())
    json.erase("skins");
  else
    json["skins"] = std::move(kept);
}

// More threads than this only cost memory on any machine the tools run on (each holds a frame).
constexpr int kMaxBakeThreads = 256;

bool has_targets(const Json& mesh) {
  if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) return false;
  for (const Json& p : mesh["primitives"])
    if (p.is_object() && p.contains("targets") && p["targets"].is_array() && !p["targets"].empty()) return true;
  return false;
}

// Morph targets a primitive has (each a vertex-sized array read per frame).
std::size_t targets_of(const PrimitiveData& d) { return d.target_positions.size() + d.target_normals.size() + d.target_tangents.size(); }

std::string number_text(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

std::string bytes_text(double bytes) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3g GiB", bytes / double(std::size_t{1} << 30));
  return text;
}

Result<void> check_options(const BakeSkinOptions& o) {
  if (o.mode == BakeMode::kFrames) {
    if (!(std::isfinite(o.fps) && o.fps > 0 && o.fps <= 1000))
      return make_error(ErrorCode::kUsage, "--fps must be a number in (0, 1000], not " + std::to_string(o.fps));
    if (o.animation.empty()) return make_error(ErrorCode::kUsage, "--frames needs --anim (the animation to bake)");
    if (o.time_s) return make_error(ErrorCode::kUsage, "--frames bakes the whole animation: it cannot take --time");
    if (o.draco) return make_error(ErrorCode::kUsage, "--draco cannot compress --frames output (Draco reorders vertices, morph targets are not compressed)");
  }
  if (o.time_s && o.animation.empty()) return make_error(ErrorCode::kUsage, "--time needs --anim (without it the rest pose is baked)");
  if (o.time_s && !std::isfinite(*o.time_s)) return make_error(ErrorCode::kUsage, "--time must be a finite number");
  if (o.threads < 0 || o.threads > kMaxBakeThreads)
    return make_error(ErrorCode::kUsage, "--threads must be 0 (all cores) to " + std::to_string(kMaxBakeThreads) + ", not " +
                                             std::to_string(o.threads));
  return {};
}

}  // namespace

Result<BakeSkinReport> bake_skin(Document& doc, const BakeSkinOptions& options) {
  ANIM_TRY(check_options(options));
  BakeSkinReport report;
  auto tree = read_node_tree(doc);
  if (!tree) return tree.error();
  const std::size_t node_count = count_of(doc.json, "nodes");
  const std::size_t mesh_count = count_of(doc.json, "meshes");
  const std::size_t skin_count = count_of(doc.json, "skins");

  // Which nodes to bake.
  std::vector<NodeBake> bakes;
  std::vector<int> users(mesh_count, 0);
  std::string skinned_names;
  for (std::size_t i = 0; i < node_count; ++i) {
    const Json& node = doc.json["nodes"][i];
    if (!node.contains("mesh")) continue;
    const std::string where = pointer_to("nodes", i);
    if (!node["mesh"].is_number_integer() || node["mesh"].get<long long>() < 0 || node["mesh"].get<std::size_t>() >= mesh_count)
      return bad("mesh is not a mesh of this file", where + "/mesh");
    const int mesh = node["mesh"].get<int>();
    ++users[mesh];
    // A mesh with morph targets and no skin is baked by its weights alone.
    const bool skinned = node.contains("skin");
    if (!skinned && !has_targets(doc.json["meshes"][mesh])) continue;
    if (skinned && (!node["skin"].is_number_integer() || node["skin"].get<long long>() < 0 ||
                    node["skin"].get<std::size_t>() >= skin_count))
      return bad("skin is not a skin of this file", where + "/skin");
    const Json& mesh_json = doc.json["meshes"][mesh];
    const std::string name = mesh_json.is_object() && mesh_json.contains("name") && mesh_json["name"].is_string()
                                 ? mesh_json["name"].get<std::string>()
                                 : "";
    const std::string shown = name.empty() ? "#" + std::to_string(mesh) : "'" + name + "'";
    if (skinned_names.find(shown) == std::string::npos) skinned_names += (skinned_names.empty() ? "" : ", ") + shown;
    if (!options.mesh.empty() && name != options.mesh) continue;
    if (!skinned && options.mode == BakeMode::kFrames) {
      // Its weights animation is already vertex animation that every viewer plays: kept.
      report.warnings.push_back({"mesh " + shown + " has morph targets and no skin: its weights animation is already "
                                 "vertex animation, so --frames keeps it as it is", where});
      continue;
    }
    NodeBake b;
    b.node = static_cast<int>(i);
    b.mesh = mesh;
    b.skin = skinned ? node["skin"].get<int>() : -1;
    bakes.push_back(std::move(b));
  }
  if (skinned_names.empty())
    return make_error(ErrorCode::kUnsupported, "nothing to bake: no node has a skin or a mesh with morph targets", "/nodes");
  if (bakes.empty() && options.mode == BakeMode::kFrames && options.mesh.empty()) {
    ANIM_TRY(find_animation(doc, options.animation));
    return report;  // only morph-only meshes, kept as they are (see the warnings)
  }
  if (bakes.empty())
    return make_error(ErrorCode::kUsage, "no skinned or morphed mesh named '" + options.mesh + "' (have " + skinned_names + ")",
                      "/meshes");
  // Only skins the bake leaves unused are dropped, not those the input itself left unused.
  std::vector<char> skin_used_before(skin_count, 0);
  for (std::size_t i = 0; i < node_count; ++i)
    if (doc.json["nodes"][i].contains("mesh") && doc.json["nodes"][i].contains("skin"))
      skin_used_before[doc.json["nodes"][i]["skin"].get<std::size_t>()] = 1;  // range-checked above
  std::vector<int> baked_users(mesh_count, 0);
  for (const NodeBake& b : bakes) ++baked_users[b.mesh];
  std::vector<char> taken(mesh_count, 0);
  for (NodeBake& b : bakes)
    if (baked_users[b.mesh] == users[b.mesh] && !taken[b.mesh]) {
      b.in_place = true;
      taken[b.mesh] = 1;
    }

  // The instant(s) to bake.
  std::optional<Clip> clip;
  int animation = -1;
  if (!options.animation.empty()) {
    auto found = find_animation(doc, options.animation);
    if (!found) return found.error();
    animation = *found;
    auto read = read_clip(doc, animation);
    if (!read) return read.error();
    clip = std::move(*read);
  }
  std::vector<float> times;
  if (options.mode == BakeMode::kInstant) {
    double t = clip ? clip->start_s() : 0.0;
    if (options.time_s) {
      t = *options.time_s;
      const double lo = clip->start_s(), hi = clip->end_s();
      if (t < lo || t > hi) {
        const double clamped = std::clamp(t, lo, hi);
        char text[200];
        std::snprintf(text, sizeof text, "--time %.6g s is outside the animation (%.6g s to %.6g s): clamped, baking %.6g s", t, lo, hi, clamped);
        report.warnings.push_back({text, pointer_to("animations", animation)});
        t = clamped;
      }
    }
    report.time_s = t;
    times.push_back(static_cast<float>(t));
  } else {
    const double start = clip->start_s(), end = clip->end_s();
    // The frame count is checked as a double before it becomes an integer (key times may span
    // 3e38 s); the rest of the work is checked once the meshes are read.
    const double steps_d = std::floor((end - start) * options.fps + 1e-6);
    if (!(steps_d + 2 <= static_cast<double>(kMaxKeysPerTrack)))
      return make_error(ErrorCode::kUsage,
                        "--frames at " + number_text(options.fps) + " fps over " + number_text(end - start) +
                            " s would bake " + number_text(steps_d + 1) + " frames, more than the " +
                            std::to_string(kMaxKeysPerTrack) + " keys a track may have; lower --fps or bake --time instants",
                        pointer_to("animations", animation));
    const auto steps = static_cast<std::size_t>(steps_d);
    for (std::size_t k = 0; k <= steps; ++k) times.push_back(static_cast<float>(start + k / options.fps));
    if (times.back() < end - 1e-6) times.push_back(static_cast<float>(end));
    report.frame_count = times.size();
  }

  // Read each mesh and skin once, validate the influences against every skin that uses them.
  // Keyed by (mesh, skinned): a mesh used with and without a skin is read both ways.
  std::map<std::pair<int, bool>, std::vector<PrimitiveData>> meshes;
  std::map<int, SkinData> skins;
  for (NodeBake& b : bakes) {
    if (b.skin >= 0 && !skins.count(b.skin)) {
      auto s = read_skin(doc, b.skin);
      if (!s) return s.error();
      skins.emplace(b.skin, std::move(*s));
    }
    const bool first_use = !meshes.count({b.mesh, b.skin >= 0});
    if (first_use) {
      const Json& mesh = doc.json["meshes"][b.mesh];
      if (!mesh.contains("primitives") || !mesh["primitives"].is_array())
        return bad("a mesh needs 'primitives'", pointer_to("meshes", b.mesh));
      std::vector<PrimitiveData> prims;
      for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
        auto data = read_primitive(doc, b.mesh, p, b.skin >= 0);
        if (!data) return data.error();
        prims.push_back(std::move(*data));
      }
      meshes.emplace(std::make_pair(b.mesh, b.skin >= 0), std::move(prims));
    }
    const auto& prims = meshes.at({b.mesh, b.skin >= 0});
    if (b.skin < 0) continue;  // morph-only: no influences
    const SkinData& skin = skins.at(b.skin);
    for (std::size_t p = 0; p < prims.size(); ++p) {
      const PrimitiveData& d = prims[p];
      const std::string aw = primitive_pointer(b.mesh, p) + "/attributes/";
      Influences inf;
      inf.per_vertex = d.per_vertex;
      inf.joints.resize(d.joints.size());
      for (std::size_t i = 0; i < d.joints.size(); ++i) {
        if (d.joints[i] >= skin.joints.size())
          return bad("vertex " + std::to_string(i / d.per_vertex) + " names joint " + std::to_string(d.joints[i]) + " but " +
                         pointer_to("skins", b.skin) + " (of " + pointer_to("nodes", b.node) + ") has " +
                         std::to_string(skin.joints.size()) + " joints",
                     aw + "JOINTS_" + std::to_string((i % d.per_vertex) / 4));
        inf.joints[i] = static_cast<std::uint16_t>(d.joints[i]);
      }
      inf.weights = d.weights;
      const WeightNormalisation norm = normalise_weights(inf, skin.joints.size());
      if (norm.zero_sum_vertices > 0 && first_use)
        report.warnings.push_back({std::to_string(norm.zero_sum_vertices) + " vertices (the first is vertex " +
                                       std::to_string(norm.first_zero_sum_vertex) +
                                       ") have weights summing to 0; they keep their unskinned position",
                                   aw + "WEIGHTS_0"});
      b.influences.push_back(std::move(inf));
    }
  }

  // The work and the output the bake asks for, refused before anything is allocated for it:
  // every frame reads each primitive's vertices and morph targets and writes one morph target per
  // frame (positions, normals, tangents), plus the one-hot weights (frames x frames).
  {
    double vertex_work = 0, target_bytes = 0;
    std::size_t vertex_total = 0;
    for (const NodeBake& b : bakes)
      for (const PrimitiveData& d : meshes.at({b.mesh, b.skin >= 0})) {
        const double v = static_cast<double>(d.vertex_count);
        vertex_total += d.vertex_count;
        vertex_work += v * (1.0 + static_cast<double>(targets_of(d)));
        target_bytes += v * 4.0 * (3.0 + (d.normals.empty() ? 0.0 : 3.0) + (d.tangents.empty() ? 0.0 : 3.0));
      }
    const double frames = static_cast<double>(times.size());
    const double work = frames * vertex_work;
    const double bytes = options.mode == BakeMode::kFrames ? frames * target_bytes + frames * frames * 4.0 : 0.0;
    const std::string what = std::to_string(times.size()) + " frame" + (times.size() == 1 ? "" : "s") + " of " +
                             std::to_string(vertex_total) + " vertices";
    if (work > static_cast<double>(kMaxBakeVertexWork))
      return make_error(ErrorCode::kUsage,
                        "the bake would make " + number_text(work) + " vertex updates (" + what +
                            ", morph targets included), more than the " + number_text(double(kMaxBakeVertexWork)) +
                            " a bake may do; lower --fps or bake --time instants");
    if (bytes > static_cast<double>(kMaxBakeBytes))
      return make_error(ErrorCode::kUsage, "--frames would write " + bytes_text(bytes) + " of morph targets and weights (" +
                                               what + "), more than the " + bytes_text(double(kMaxBakeBytes)) +
                                               " a bake may write; lower --fps or bake --time instants");
  }

  // Pose and skin every node at every instant. Frames run in parallel; one instant splits vertices.
  const Clip* clip_ptr = clip ? &*clip : nullptr;
  std::vector<std::vector<std::vector<Skinned>>> results(times.size());  // [frame][bake][primitive]
  std::vector<Error> errors(times.size());
  std::vector<char> failed(times.size(), 0);
  const int vertex_threads = times.size() > 1 ? 1 : options.threads;
  parallel_for(times.size(), times.size() > 1 ? options.threads : 1, [&](std::size_t f) {
    const Posed posed = pose_at(*tree, clip_ptr, times[f]);
    results[f].resize(bakes.size());
    for (std::size_t b = 0; b < bakes.size() && !failed[f]; ++b) {
      const auto& prims = meshes.at({bakes[b].mesh, bakes[b].skin >= 0});
      for (std::size_t p = 0; p < prims.size(); ++p) {
        const bool skinned = bakes[b].skin >= 0;
        auto s = skin_primitive(doc, prims[p], skinned ? &bakes[b].influences[p] : nullptr,
                                skinned ? &skins.at(bakes[b].skin) : nullptr, posed, bakes[b], options.method,
                                vertex_threads);
        if (!s) {
          errors[f] = s.error();
          failed[f] = 1;
          break;
        }
        results[f][b].push_back(std::move(*s));
      }
    }
  });
  for (std::size_t f = 0; f < times.size(); ++f)
    if (failed[f]) return errors[f];

  // Write the results. The original meshes' JSON is read before any is replaced.
  const Json original_meshes = doc.json["meshes"];
  std::vector<char> baked_node(node_count, 0);
  int times_accessor = -1;
  for (std::size_t b = 0; b < bakes.size(); ++b) {
    const NodeBake& bake = bakes[b];
    const auto& prims = meshes.at({bake.mesh, bake.skin >= 0});
    Json mesh = original_meshes[bake.mesh];
    std::size_t vertices = 0;
    for (std::size_t p = 0; p < prims.size(); ++p) {
      const Json& original = original_meshes[bake.mesh]["primitives"][p];
      const Skinned& first = results[0][b][p];
      vertices += prims[p].vertex_count;
      if (options.draco) {
        auto prim = draco_primitive(doc, original, prims[p], first, *options.draco, primitive_pointer(bake.mesh, p));
        if (!prim) return prim.error();
        mesh["primitives"][p] = std::move(*prim);
        continue;
      }
      Json prim = plain_primitive(doc, original, prims[p], first);
      if (options.mode == BakeMode::kFrames) {
        // Frame k's target moves the frame-0 mesh to frame k.
        Json targets = Json::array();
        for (std::size_t f = 0; f < times.size(); ++f) {
          const Skinned& s = results[f][b][p];
          auto delta = [&](const std::vector<float>& now, const std::vector<float>& base, int stride) {
            std::vector<float> d(prims[p].vertex_count * 3);
            for (std::size_t v = 0; v < prims[p].vertex_count; ++v)
              for (int c = 0; c < 3; ++c) d[v * 3 + c] = now[v * stride + c] - base[v * stride + c];
            return d;
          };
          Json target = Json::object();
          target["POSITION"] = add_float_accessor(doc, delta(s.positions, first.positions, 3), "VEC3", true);
          if (!s.normals.empty()) target["NORMAL"] = add_float_accessor(doc, delta(s.normals, first.normals, 3), "VEC3", false);
          if (!s.tangents.empty()) target["TANGENT"] = add_float_accessor(doc, delta(s.tangents, first.tangents, 4), "VEC3", false);
          targets.push_back(std::move(target));
        }
        prim["targets"] = std::move(targets);
      }
      mesh["primitives"][p] = std::move(prim);
    }
    mesh.erase("weights");
    Json& node = doc.json["nodes"][bake.node];
    node.erase("weights");
    if (options.mode == BakeMode::kFrames) mesh["weights"] = std::vector<float>(times.size(), 0.0f);
    int index = bake.mesh;
    if (bake.in_place) {
      doc.json["meshes"][bake.mesh] = std::move(mesh);
    } else {
      doc.json["meshes"].push_back(std::move(mesh));
      index = static_cast<int>(doc.json["meshes"].size() - 1);
    }
    node.erase("skin");
    node["mesh"] = index;
    baked_node[bake.node] = 1;
    report.baked.push_back({bake.node, bake.mesh, index, vertices});
  }
  remove_weight_channels(doc.json, baked_node);
  if (options.mode == BakeMode::kFrames) {
    // One LINEAR weights channel per node: between keys k and k+1 the weights blend frames k and
    // k+1, which is the linear interpolation of the baked vertices.
    auto target = find_animation(doc, options.animation);  // the index may have moved
    if (!target) {
      doc.json["animations"].push_back({{"name", clip->name}, {"channels", Json::array()}, {"samplers", Json::array()}});
      target = static_cast<int>(doc.json["animations"].size() - 1);
    }
    Json& anim = doc.json["animations"][*target];
    std::vector<float> one_hot(times.size() * times.size(), 0.0f);
    for (std::size_t k = 0; k < times.size(); ++k) one_hot[k * times.size() + k] = 1.0f;
    times_accessor = add_float_accessor(doc, times, "SCALAR", true);
    const int values = add_float_accessor(doc, one_hot, "SCALAR", false);
    anim["samplers"].push_back({{"input", times_accessor}, {"output", values}});
    const int sampler = static_cast<int>(anim["samplers"].size() - 1);
    for (const NodeBake& bake : bakes)
      anim["channels"].push_back({{"sampler", sampler}, {"target", {{"node", bake.node}, {"path", "weights"}}}});
  }
  remove_orphaned_skins(doc.json, skin_used_before);
  const bool draco = document_uses_draco(doc.json);
  set_extension_listed(doc.json, "extensionsUsed", draco);
  const bool was_required = doc.json.contains("extensionsRequired") &&
                            std::find(doc.json["extensionsRequired"].begin(), doc.json["extensionsRequired"].end(),
                                      kDraco) != doc.json["extensionsRequired"].end();
  set_extension_listed(doc.json, "extensionsRequired", draco && (was_required || options.draco));
  return report;
}

}  // namespace anim
