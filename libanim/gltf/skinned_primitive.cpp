// Skinned primitives and skins read for a bake: influences, morph targets, Draco-decoded attributes.
#include "libanim/gltf/skinned_primitive.h"

#include <algorithm>
#include <cstring>

#include "libanim/gltf/accessor.h"
#include "libanim/gltf/draco_mesh.h"

namespace anim {
namespace {

// JOINTS_s/WEIGHTS_s of every influence set, before they are interleaved per vertex.
struct InfluenceSets {
  std::vector<std::vector<std::uint32_t>> joints;
  std::vector<std::vector<float>> weights;
  int count() const { return static_cast<int>(joints.size()); }
};

std::string set_name(const char* prefix, int set) { return prefix + std::to_string(set); }

// How many influence sets (0 for a morph-only read, 1 or 2) the attributes carry.
Result<InfluenceSets> influence_sets(const Json& attributes, bool skinned, const std::string& aw) {
  if (!attributes.contains("POSITION"))
    return bad_input_error(std::string("a ") + (skinned ? "skinned" : "morphed") + " primitive needs POSITION", aw);
  if (!skinned) return InfluenceSets{};
  if (!attributes.contains("JOINTS_0") || !attributes.contains("WEIGHTS_0"))
    return bad_input_error("a primitive of a skinned mesh needs JOINTS_0 and WEIGHTS_0", aw);
  const bool second_set = attributes.contains("JOINTS_1") || attributes.contains("WEIGHTS_1");
  if (second_set && !(attributes.contains("JOINTS_1") && attributes.contains("WEIGHTS_1")))
    return bad_input_error("JOINTS_1 and WEIGHTS_1 must come together", aw);
  if (attributes.contains("JOINTS_2") || attributes.contains("WEIGHTS_2"))
    return unsupported_error("more than 8 influences per vertex (JOINTS_2) are not supported", aw);
  InfluenceSets sets;
  sets.joints.resize(second_set ? 2 : 1);
  sets.weights.resize(second_set ? 2 : 1);
  return sets;
}

Result<std::vector<float>> read_floats(const Document& doc, const Json& attributes, const std::string& semantic,
                                       std::size_t components, std::size_t vertex_count, const std::string& where) {
  const std::string at = where + "/" + semantic;
  static constexpr const char* kTypeOf[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
  ANIM_TRY_ASSIGN(const int index, accessor_reference(doc, attributes[semantic], {kTypeOf[components]}, semantic, at));
  auto values = read_accessor_floats(doc, index);
  if (!values)
    return make_error(values.error().code, values.error().message,
                      values.error().pointer.empty() ? at : values.error().pointer);
  if (vertex_count != 0 && values->size() != vertex_count * components)
    return bad_input_error(semantic + " holds " +
                               std::to_string(values->size() / std::max<std::size_t>(1, components)) + " elements of " +
                               std::to_string(components) + ", POSITION " + std::to_string(vertex_count),
                           at);
  return values;
}

Result<void> read_draco_attributes(const Document& doc, int mesh, std::size_t index, SkinnedPrimitive& data,
                                   InfluenceSets& sets) {
  const std::string where = primitive_pointer(mesh, index);
  const Json& prim = doc.json["meshes"][mesh]["primitives"][index];
  if (prim.contains("targets"))
    return unsupported_error("Draco-compressed primitives with morph targets are not supported", where);
  ANIM_TRY_ASSIGN(DecodedMesh decoded, decode_draco_primitive(doc, mesh, static_cast<int>(index)));
  data.draco = true;
  data.vertex_count = decoded.vertex_count;
  for (const DecodedAttribute& a : decoded.attributes) {
    if (a.semantic == "POSITION") data.positions = decode_components(a.bytes, a.component_type, a.normalized);
    if (a.semantic == "NORMAL") data.normals = decode_components(a.bytes, a.component_type, a.normalized);
    if (a.semantic == "TANGENT") data.tangents = decode_components(a.bytes, a.component_type, a.normalized);
    for (int s = 0; s < sets.count(); ++s) {
      if (a.semantic == set_name("WEIGHTS_", s))
        sets.weights[s] = decode_components(a.bytes, a.component_type, a.normalized);
      if (a.semantic == set_name("JOINTS_", s)) sets.joints[s] = decode_uint_components(a.bytes, a.component_type);
    }
  }
  // Attributes outside the Draco data keep their own accessors in glTF, but Draco reorders
  // vertices, so they could not line up with the decoded ones.
  for (const auto& [semantic, acc] : prim["attributes"].items()) {
    const bool compressed = std::any_of(decoded.attributes.begin(), decoded.attributes.end(),
                                        [&name = semantic](const DecodedAttribute& a) { return a.semantic == name; });
    if (!compressed)
      return unsupported_error(semantic + " is not in the Draco data", where + "/attributes/" + semantic);
  }
  data.decoded = std::move(decoded);
  return {};
}

// Morph target k's POSITION, NORMAL and TANGENT (zeros for one it lacks while the base has it).
Result<void> read_morph_targets(const Document& doc, const Json& targets, const std::string& where,
                                SkinnedPrimitive& data) {
  if (!targets.is_array()) return bad_input_error("'targets' must be an array", where + "/targets");
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const Json& target = targets[k];
    const std::string tw = where + "/targets/" + std::to_string(k);
    if (!target.is_object()) return bad_input_error("a morph target must be an object", tw);
    auto read_target = [&](const char* semantic, std::vector<std::vector<float>>& into, bool wanted) -> Result<void> {
      if (!target.contains(semantic)) {
        if (wanted) into.emplace_back(data.vertex_count * 3, 0.0f);
        return {};
      }
      ANIM_TRY_ASSIGN(std::vector<float> v, read_floats(doc, target, semantic, 3, data.vertex_count, tw));
      into.push_back(std::move(v));
      return {};
    };
    ANIM_TRY(read_target("POSITION", data.target_positions, true));
    ANIM_TRY(read_target("NORMAL", data.target_normals, !data.normals.empty()));
    ANIM_TRY(read_target("TANGENT", data.target_tangents, !data.tangents.empty()));
  }
  return {};
}

Result<void> read_plain_attributes(const Document& doc, const Json& prim, const std::string& where,
                                   SkinnedPrimitive& data, InfluenceSets& sets) {
  const Json& attributes = prim["attributes"];
  const std::string aw = where + "/attributes";
  ANIM_TRY_ASSIGN(data.positions, read_floats(doc, attributes, "POSITION", 3, 0, aw));
  data.vertex_count = data.positions.size() / 3;
  if (attributes.contains("NORMAL")) {
    ANIM_TRY_ASSIGN(data.normals, read_floats(doc, attributes, "NORMAL", 3, data.vertex_count, aw));
  }
  if (attributes.contains("TANGENT")) {
    ANIM_TRY_ASSIGN(data.tangents, read_floats(doc, attributes, "TANGENT", 4, data.vertex_count, aw));
  }
  for (int s = 0; s < sets.count(); ++s) {
    const std::string js = set_name("JOINTS_", s), ws = set_name("WEIGHTS_", s);
    ANIM_TRY_ASSIGN(sets.weights[s], read_floats(doc, attributes, ws, 4, data.vertex_count, aw));
    ANIM_TRY_ASSIGN(const int joints_index, accessor_reference(doc, attributes[js], {"VEC4"}, js, aw + "/" + js));
    ANIM_TRY_ASSIGN(sets.joints[s], read_accessor_uints(doc, joints_index));
  }
  if (prim.contains("targets")) ANIM_TRY(read_morph_targets(doc, prim["targets"], where, data));
  return {};
}

// The sets' joints and weights, checked for 4 per vertex, interleaved per vertex into `data`.
Result<void> interleave_influences(const InfluenceSets& sets, const std::string& aw, SkinnedPrimitive& data) {
  for (int s = 0; s < sets.count(); ++s) {
    const std::string js = set_name("JOINTS_", s), ws = set_name("WEIGHTS_", s);
    if (sets.joints[s].size() != data.vertex_count * 4)
      return bad_input_error(js + " must hold 4 joints per vertex", aw + "/" + js);
    if (sets.weights[s].size() != data.vertex_count * 4)
      return bad_input_error(ws + " must hold 4 weights per vertex", aw + "/" + ws);
  }
  data.per_vertex = sets.count() == 2 ? 8 : 4;
  data.joints.resize(data.vertex_count * data.per_vertex);
  data.weights.resize(data.vertex_count * data.per_vertex);
  for (std::size_t v = 0; v < data.vertex_count; ++v)
    for (int s = 0; s < sets.count(); ++s)
      for (int k = 0; k < 4; ++k) {
        data.joints[v * data.per_vertex + s * 4 + k] = sets.joints[s][v * 4 + k];
        data.weights[v * data.per_vertex + s * 4 + k] = sets.weights[s][v * 4 + k];
      }
  return {};
}

}  // namespace

std::size_t target_array_count(const SkinnedPrimitive& primitive) {
  return primitive.target_positions.size() + primitive.target_normals.size() + primitive.target_tangents.size();
}

std::string primitive_pointer(int mesh, std::size_t primitive) {
  return pointer_to("meshes", mesh) + "/primitives/" + std::to_string(primitive);
}

bool is_influence(const std::string& semantic) {
  return semantic.rfind("JOINTS_", 0) == 0 || semantic.rfind("WEIGHTS_", 0) == 0;
}

bool is_skinned_semantic(const std::string& semantic) {
  return semantic == "POSITION" || semantic == "NORMAL" || semantic == "TANGENT";
}

Result<SkinnedPrimitive> read_skinned_primitive(const Document& doc, int mesh, std::size_t primitive,
                                                PrimitiveUse use) {
  const std::string where = primitive_pointer(mesh, primitive);
  const Json& prim = doc.json["meshes"][mesh]["primitives"][primitive];
  if (!prim.contains("attributes") || !prim["attributes"].is_object())
    return bad_input_error("missing 'attributes'", where);
  const std::string aw = where + "/attributes";
  SkinnedPrimitive data;
  data.skinned = use == PrimitiveUse::kSkinned;
  ANIM_TRY_ASSIGN(InfluenceSets sets, influence_sets(prim["attributes"], data.skinned, aw));
  data.per_vertex = sets.count() == 2 ? 8 : 4;
  if (is_draco_primitive(prim))
    ANIM_TRY(read_draco_attributes(doc, mesh, primitive, data, sets));
  else
    ANIM_TRY(read_plain_attributes(doc, prim, where, data, sets));
  ANIM_TRY(interleave_influences(sets, aw, data));
  return data;
}

Result<SkinInfluences> read_influences(const SkinnedPrimitive& d, std::size_t joint_count, const std::string& where,
                                       const std::string& skin) {
  SkinInfluences out;
  Influences& inf = out.influences;
  inf.per_vertex = d.per_vertex;
  inf.joints.resize(d.joints.size());
  for (std::size_t i = 0; i < d.joints.size(); ++i) {
    if (d.joints[i] >= joint_count)
      return bad_input_error("vertex " + std::to_string(i / d.per_vertex) + " names joint " +
                                 std::to_string(d.joints[i]) + " but " + skin + " has " + std::to_string(joint_count) +
                                 " joints",
                             where + "/attributes/JOINTS_" + std::to_string((i % d.per_vertex) / 4));
    inf.joints[i] = static_cast<std::uint16_t>(d.joints[i]);
  }
  inf.weights = d.weights;
  out.normalisation = normalise_weights(inf, joint_count);
  return out;
}

Result<SkinBinding> read_skin_binding(const Document& doc, int index) {
  const std::string where = pointer_to("skins", index);
  const Json& skin = doc.json["skins"][index];
  if (!skin.is_object() || !skin.contains("joints") || !skin["joints"].is_array() || skin["joints"].empty())
    return bad_input_error("a skin needs a non-empty 'joints' array", where);
  SkinBinding data;
  const std::size_t nodes = count_of(doc.json, "nodes");
  for (std::size_t k = 0; k < skin["joints"].size(); ++k) {
    const Json& j = skin["joints"][k];
    if (!j.is_number_integer() || j.get<long long>() < 0 || j.get<std::size_t>() >= nodes)
      return bad_input_error("joint is not a node of this file", where + "/joints/" + std::to_string(k));
    data.joints.push_back(j.get<int>());
  }
  if (data.joints.size() >= 0xFFFF)
    return unsupported_error("skins of 65535 joints or more are not supported", where + "/joints");
  data.inverse_binds.assign(data.joints.size(), glm::mat4(1.0f));
  if (skin.contains("inverseBindMatrices")) {
    const std::string iw = where + "/inverseBindMatrices";
    ANIM_TRY_ASSIGN(const int acc,
                    accessor_reference(doc, skin["inverseBindMatrices"], {"MAT4"}, "inverseBindMatrices", iw));
    ANIM_TRY_ASSIGN(const std::vector<float> m, read_accessor_floats(doc, acc));
    if (m.size() < data.joints.size() * 16) return bad_input_error("fewer inverse bind matrices than joints", iw);
    for (std::size_t k = 0; k < data.joints.size(); ++k)
      std::memcpy(&data.inverse_binds[k][0][0], m.data() + k * 16, 64);
  }
  return data;
}

}  // namespace anim
