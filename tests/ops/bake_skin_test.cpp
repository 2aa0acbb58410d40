// Document-level bake-skin on the shared assets: baked vertices against an independent double-precision
// evaluation of glTF's skinning formula, what is kept and dropped, mesh sharing, frames, Draco, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>
#include <thread>

#include <glm/gtc/quaternion.hpp>

#include "libanim/core/limits.h"
#include "libanim/gltf/accessor.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/draco_mesh.h"
#include "libanim/ops/bake_skin.h"
#include "libanim/ops/common.h"
#include "libanim/track/frame_grid.h"
#include "support/assets.h"
#include "support/morph_mesh.h"
#include "support/near.h"

namespace anim::test {
namespace {

// ---- the independent evaluation: glTF 2.0's skinning written out in doubles, straight from the JSON ----

glm::dmat4 node_matrix(const Json& node, const glm::dvec3* t_override, const glm::dquat* r_override,
                       const glm::dvec3* s_override) {
  if (node.contains("matrix")) {
    glm::dmat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = node["matrix"][c * 4 + r].get<double>();
    return m;
  }
  glm::dvec3 t(0), s(1);
  glm::dquat q(1, 0, 0, 0);
  if (node.contains("translation")) t = {node["translation"][0], node["translation"][1], node["translation"][2]};
  if (node.contains("rotation"))
    q = glm::dquat(node["rotation"][3].get<double>(), node["rotation"][0].get<double>(),
                   node["rotation"][1].get<double>(), node["rotation"][2].get<double>());
  if (node.contains("scale")) s = {node["scale"][0], node["scale"][1], node["scale"][2]};
  if (t_override) t = *t_override;
  if (r_override) q = *r_override;
  if (s_override) s = *s_override;
  glm::dmat4 m = glm::mat4_cast(glm::normalize(q));
  for (int c = 0; c < 3; ++c) m[c] *= s[c];
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

// Global matrices of every node with the animation's channels sampled at t (no clip: the rest pose).
std::vector<glm::dmat4> globals_at(const Document& doc, const Clip* clip, float t) {
  const std::size_t n = doc.json["nodes"].size();
  std::vector<int> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (doc.json["nodes"][i].contains("children"))
      for (const auto& c : doc.json["nodes"][i]["children"]) parent[c.get<std::size_t>()] = static_cast<int>(i);
  std::vector<std::optional<glm::dvec3>> tr(n), sc(n);
  std::vector<std::optional<glm::dquat>> ro(n);
  if (clip)
    for (const Channel& c : clip->channels) {
      if (c.node < 0) continue;
      float v[4];
      if (c.path == TrackPath::kTranslation)
        sample_track(clip->tracks[c.track], t, std::span<float>(v, 3)), tr[c.node] = glm::dvec3(v[0], v[1], v[2]);
      if (c.path == TrackPath::kScale)
        sample_track(clip->tracks[c.track], t, std::span<float>(v, 3)), sc[c.node] = glm::dvec3(v[0], v[1], v[2]);
      if (c.path == TrackPath::kRotation)
        sample_track(clip->tracks[c.track], t, std::span<float>(v, 4)), ro[c.node] = glm::dquat(v[3], v[0], v[1], v[2]);
    }
  std::vector<glm::dmat4> global(n);
  std::function<glm::dmat4(int)> g = [&](int i) -> glm::dmat4 {
    const glm::dmat4 local = node_matrix(doc.json["nodes"][i], tr[i] ? &*tr[i] : nullptr, ro[i] ? &*ro[i] : nullptr,
                                         sc[i] ? &*sc[i] : nullptr);
    return parent[i] < 0 ? local : g(parent[i]) * local;
  };
  for (std::size_t i = 0; i < n; ++i) global[i] = g(static_cast<int>(i));
  return global;
}

struct Reference {
  std::vector<glm::dvec3> positions, normals;
  std::vector<glm::dvec4> tangents;
};

std::vector<double> attribute_values(const Document& doc, int mesh, const Json& prim, const std::string& semantic) {
  if (prim.contains("extensions") && prim["extensions"].contains("KHR_draco_mesh_compression")) {
    auto decoded = decode_draco_primitive(doc, mesh, 0);
    EXPECT_TRUE(decoded.has_value());
    for (const DecodedAttribute& a : decoded->attributes) {
      if (a.semantic != semantic) continue;
      const int size = component_size(a.component_type);
      std::vector<double> out(a.bytes.size() / size);
      for (std::size_t i = 0; i < out.size(); ++i) {
        const std::uint8_t* p = a.bytes.data() + i * size;
        if (a.component_type == kComponentFloat) {
          float f;
          std::memcpy(&f, p, 4);
          out[i] = f;
        } else if (a.component_type == kComponentUnsignedShort) {
          std::uint16_t u;
          std::memcpy(&u, p, 2);
          out[i] = a.normalized ? u / 65535.0 : u;
        } else if (a.component_type == kComponentUnsignedByte)
          out[i] = a.normalized ? p[0] / 255.0 : p[0];
        else
          ADD_FAILURE() << "component type " << a.component_type;
      }
      return out;
    }
    return {};
  }
  if (!prim["attributes"].contains(semantic)) return {};
  auto v = read_accessor_floats(doc, prim["attributes"][semantic].get<int>());
  EXPECT_TRUE(v.has_value());
  if (semantic.rfind("JOINTS_", 0) == 0) {
    auto u = read_accessor_uints(doc, prim["attributes"][semantic].get<int>());
    return std::vector<double>(u->begin(), u->end());
  }
  return std::vector<double>(v->begin(), v->end());
}

// p' = sum_i w_i * (inverse(G_node) * G_joint_i * IBM_i) * p with weights normalised; normals by the
// inverse transposes; tangents by the matrices; morph targets added first.
Reference evaluate(const Document& doc, int node, const Clip* clip, float t, int primitive = 0) {
  const std::vector<glm::dmat4> global = globals_at(doc, clip, t);
  const Json& n = doc.json["nodes"][node];
  const int mesh = n["mesh"].get<int>();
  const Json& skin = doc.json["skins"][n["skin"].get<int>()];
  const Json& prim = doc.json["meshes"][mesh]["primitives"][primitive];
  std::vector<glm::dmat4> joint(skin["joints"].size());
  std::vector<float> ibm;
  if (skin.contains("inverseBindMatrices")) ibm = *read_accessor_floats(doc, skin["inverseBindMatrices"].get<int>());
  for (std::size_t j = 0; j < joint.size(); ++j) {
    glm::dmat4 inverse_bind(1.0);
    if (!ibm.empty())
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) inverse_bind[c][r] = ibm[j * 16 + c * 4 + r];
    joint[j] = glm::inverse(global[node]) * global[skin["joints"][j].get<int>()] * inverse_bind;
  }
  std::vector<double> pos = attribute_values(doc, mesh, prim, "POSITION");
  std::vector<double> nor = attribute_values(doc, mesh, prim, "NORMAL");
  std::vector<double> tan = attribute_values(doc, mesh, prim, "TANGENT");
  if (prim.contains("targets")) {
    const Json& weights = doc.json["meshes"][mesh]["weights"];
    for (std::size_t k = 0; k < prim["targets"].size(); ++k) {
      const double w = weights[k].get<double>();
      auto d = read_accessor_floats(doc, prim["targets"][k]["POSITION"].get<int>());
      for (std::size_t i = 0; i < pos.size(); ++i) pos[i] += w * (*d)[i];
    }
  }
  std::vector<std::vector<double>> joints, weights;
  for (int set = 0; set < 2; ++set) {
    auto j = attribute_values(doc, mesh, prim, "JOINTS_" + std::to_string(set));
    if (j.empty()) break;
    joints.push_back(j);
    weights.push_back(attribute_values(doc, mesh, prim, "WEIGHTS_" + std::to_string(set)));
  }
  Reference ref;
  for (std::size_t v = 0; v < pos.size() / 3; ++v) {
    double sum = 0;
    for (const auto& w : weights)
      for (int k = 0; k < 4; ++k) sum += w[v * 4 + k];
    glm::dmat4 m(0.0);
    glm::dmat3 nm(0.0);
    for (std::size_t s = 0; s < joints.size(); ++s)
      for (int k = 0; k < 4; ++k) {
        const double w = weights[s][v * 4 + k] / sum;
        const glm::dmat4& jm = joint[static_cast<std::size_t>(joints[s][v * 4 + k])];
        m += w * jm;
        nm += w * glm::transpose(glm::inverse(glm::dmat3(jm)));
      }
    ref.positions.push_back(glm::dvec3(m * glm::dvec4(pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2], 1.0)));
    if (!nor.empty())
      ref.normals.push_back(glm::normalize(nm * glm::dvec3(nor[v * 3], nor[v * 3 + 1], nor[v * 3 + 2])));
    if (!tan.empty())
      ref.tangents.push_back(glm::dvec4(
          glm::normalize(glm::dmat3(m) * glm::dvec3(tan[v * 4], tan[v * 4 + 1], tan[v * 4 + 2])), tan[v * 4 + 3]));
  }
  return ref;
}

double extent_of(const std::vector<glm::dvec3>& p) {
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const auto& v : p) lo = glm::min(lo, v), hi = glm::max(hi, v);
  return glm::length(hi - lo);
}

std::vector<float> baked_attribute(const Document& doc, int node, const char* semantic, int primitive = 0) {
  const Json& prim = doc.json["meshes"][doc.json["nodes"][node]["mesh"].get<int>()]["primitives"][primitive];
  if (!prim["attributes"].contains(semantic)) return {};
  auto v = read_accessor_floats(doc, prim["attributes"][semantic].get<int>());
  EXPECT_TRUE(v.has_value());
  return v ? *v : std::vector<float>{};
}

void expect_matches(const Reference& ref, const Document& baked, int node, const std::string& what) {
  const double tol = 1e-5 * extent_of(ref.positions);
  const std::vector<float> p = baked_attribute(baked, node, "POSITION");
  ASSERT_EQ(p.size(), ref.positions.size() * 3) << what;
  double worst = 0;
  for (std::size_t v = 0; v < ref.positions.size(); ++v)
    worst = std::max(worst, glm::length(glm::dvec3(p[v * 3], p[v * 3 + 1], p[v * 3 + 2]) - ref.positions[v]));
  EXPECT_LE(worst, tol) << what << ": worst position error " << worst;
  const std::vector<float> n = baked_attribute(baked, node, "NORMAL");
  ASSERT_EQ(n.size(), ref.normals.size() * 3) << what;
  for (std::size_t v = 0; v < ref.normals.size(); ++v)
    ASSERT_LE(glm::length(glm::dvec3(n[v * 3], n[v * 3 + 1], n[v * 3 + 2]) - ref.normals[v]), 1e-5)
        << what << " normal " << v;
  const std::vector<float> t = baked_attribute(baked, node, "TANGENT");
  ASSERT_EQ(t.size(), ref.tangents.size() * 4) << what;
  for (std::size_t v = 0; v < ref.tangents.size(); ++v)
    ASSERT_LE(glm::length(glm::dvec4(t[v * 4], t[v * 4 + 1], t[v * 4 + 2], t[v * 4 + 3]) - ref.tangents[v]), 1e-5)
        << what;
}

std::vector<int> skinned_nodes(const Document& doc) {
  std::vector<int> out;
  for (std::size_t i = 0; i < doc.json["nodes"].size(); ++i)
    if (doc.json["nodes"][i].contains("skin") && doc.json["nodes"][i].contains("mesh"))
      out.push_back(static_cast<int>(i));
  return out;
}

Document baked(Document doc, const BakeSkinOptions& options, BakeSkinReport* report = nullptr) {
  auto r = bake_skin(doc, options);
  EXPECT_TRUE(r.has_value()) << (r ? "" : r.error().pointer + ": " + r.error().message);
  if (r && report) *report = *r;
  return doc;
}

// ---- baked positions against the independent evaluation ----

struct AssetCase {
  const char* file;
  int animation;
};

TEST(BakeSkin, BakedVerticesEqualTheGltfFormulaOnTheSharedAssetsAtSeveralTimes) {
  const AssetCase cases[] = {{"CesiumMan/glTF/CesiumMan.gltf", 0},
                             {"CesiumMan/glTF-Draco/CesiumMan.gltf", 0},
                             {"RiggedSimple/glTF-Embedded/RiggedSimple.gltf", 0},
                             {"RiggedFigure/glTF-Binary/RiggedFigure.glb", 0},
                             {"Fox/glTF/Fox.gltf", 0},
                             {"Fox/glTF-Binary/Fox.glb", 1},
                             {"Fox/glTF/Fox.gltf", 2},
                             {"RecursiveSkeletons/glTF/RecursiveSkeletons.gltf", 0},
                             {"SimpleSkin/glTF-Embedded/SimpleSkin.gltf", 0}};
  for (const AssetCase& c : cases) {
    const Document original = load_asset(asset(c.file));
    const Clip clip = *read_clip(original, c.animation);
    const std::vector<int> nodes = skinned_nodes(original);
    ASSERT_FALSE(nodes.empty()) << c.file;
    for (const double u : {0.0, 0.37, 1.0}) {
      const float t = static_cast<float>(clip.start_s() + u * clip.duration_s());
      BakeSkinOptions options;
      options.animation = std::to_string(c.animation);
      options.time_s = t;
      const Document out = baked(original, options);
      for (const int node : nodes)
        expect_matches(evaluate(original, node, &clip, t), out, node,
                       std::string(c.file) + " t=" + std::to_string(t) + " node " + std::to_string(node));
    }
    // The rest pose, without --anim.
    const Document rest = baked(original, {});
    for (const int node : nodes)
      expect_matches(evaluate(original, node, nullptr, 0), rest, node, std::string(c.file) + " rest");
  }
}

// What a renderer draws: a skinned mesh at sum w G_j IBM_j p (its node's transform ignored), the baked
// mesh at G_node * p'. The two must coincide at the baked instant.
TEST(BakeSkin, BakedMeshRendersWhereTheSkinnedMeshRendered) {
  for (const char* file :
       {"RiggedSimple/glTF-Embedded/RiggedSimple.gltf", "RecursiveSkeletons/glTF/RecursiveSkeletons.gltf",
        "SimpleSkin/glTF-Embedded/SimpleSkin.gltf"}) {
    const Document original = load_asset(asset(file));
    const Clip clip = *read_clip(original, 0);
    const float t = clip.start_s() + 0.6f * clip.duration_s();
    BakeSkinOptions options;
    options.animation = "0";
    options.time_s = t;
    const Document out = baked(original, options);
    const std::vector<glm::dmat4> before = globals_at(original, &clip, t), after = globals_at(out, &clip, t);
    for (const int node : skinned_nodes(original)) {
      const Json& skin = original.json["skins"][original.json["nodes"][node]["skin"].get<int>()];
      const Json& prim = original.json["meshes"][original.json["nodes"][node]["mesh"].get<int>()]["primitives"][0];
      const std::vector<float> p = *read_accessor_floats(original, prim["attributes"]["POSITION"].get<int>());
      const std::vector<std::uint32_t> j = *read_accessor_uints(original, prim["attributes"]["JOINTS_0"].get<int>());
      const std::vector<float> w = *read_accessor_floats(original, prim["attributes"]["WEIGHTS_0"].get<int>());
      const std::vector<float> ibm = *read_accessor_floats(original, skin["inverseBindMatrices"].get<int>());
      const std::vector<float> q = baked_attribute(out, node, "POSITION");
      std::vector<glm::dvec3> drawn;
      for (std::size_t v = 0; v < p.size() / 3; ++v) {
        glm::dvec4 world(0.0);
        double sum = 0;
        for (int k = 0; k < 4; ++k) sum += w[v * 4 + k];
        for (int k = 0; k < 4; ++k) {
          glm::dmat4 inverse_bind;
          for (int c = 0; c < 16; ++c) inverse_bind[c / 4][c % 4] = ibm[j[v * 4 + k] * 16 + c];
          world += (w[v * 4 + k] / sum) * (before[skin["joints"][j[v * 4 + k]].get<int>()] * inverse_bind *
                                           glm::dvec4(p[v * 3], p[v * 3 + 1], p[v * 3 + 2], 1.0));
        }
        drawn.push_back(glm::dvec3(world));
      }
      const double tol = 1e-5 * extent_of(drawn);
      for (std::size_t v = 0; v < drawn.size(); ++v) {
        const glm::dvec3 baked_world(after[node] * glm::dvec4(q[v * 3], q[v * 3 + 1], q[v * 3 + 2], 1.0));
        ASSERT_LE(glm::length(baked_world - drawn[v]), tol) << file << " node " << node << " vertex " << v;
      }
    }
  }
}

TEST(BakeSkin, MorphTargetsAreAppliedBeforeSkinningAndTangentsKeepW) {
  Document doc = load_asset(asset("RiggedSimple/glTF-Embedded/RiggedSimple.gltf"));
  Json& prim = doc.json["meshes"][0]["primitives"][0];
  const std::size_t count = doc.json["accessors"][prim["attributes"]["POSITION"].get<int>()]["count"];
  std::vector<float> delta(count * 3), tangents(count * 4);
  for (std::size_t v = 0; v < count; ++v) {
    delta[v * 3] = 0.1f * std::sin(0.3f * v);
    delta[v * 3 + 2] = 0.05f;
    tangents[v * 4] = 1.0f;
    tangents[v * 4 + 3] = v % 3 ? 1.0f : -1.0f;
  }
  prim["targets"] = Json::array({{{"POSITION", add_float_accessor(doc, delta, "VEC3", true)}}});
  prim["attributes"]["TANGENT"] = add_float_accessor(doc, tangents, "VEC4", false);
  doc.json["meshes"][0]["weights"] = {0.7};
  const Clip clip = *read_clip(doc, 0);
  BakeSkinOptions options;
  options.animation = "0";
  options.time_s = 1.0;
  const Document out = baked(doc, options);
  expect_matches(evaluate(doc, 2, &clip, 1.0f), out, 2, "morphed RiggedSimple");
  EXPECT_FALSE(out.json["meshes"][0]["primitives"][0].contains("targets"));
  EXPECT_FALSE(out.json["meshes"][0].contains("weights"));
}

TEST(BakeSkin, EightInfluencesUseJointsAndWeightsOne) {
  // Split each vertex's influences over both sets: the same skinning, so the same result.
  Document doc = load_asset(asset("RiggedSimple/glTF-Embedded/RiggedSimple.gltf"));
  Json& attributes = doc.json["meshes"][0]["primitives"][0]["attributes"];
  std::vector<float> w0 = *read_accessor_floats(doc, attributes["WEIGHTS_0"].get<int>());
  std::vector<float> w1(w0.size(), 0.0f);
  for (std::size_t i = 0; i < w0.size(); i += 4) {
    w1[i] = 0.5f * w0[i];
    w0[i] *= 0.5f;
  }
  attributes["WEIGHTS_0"] = add_float_accessor(doc, w0, "VEC4", false);
  attributes["WEIGHTS_1"] = add_float_accessor(doc, w1, "VEC4", false);
  attributes["JOINTS_1"] = attributes["JOINTS_0"];
  const Clip clip = *read_clip(doc, 0);
  BakeSkinOptions options;
  options.animation = "0";
  options.time_s = 1.5;
  const Document out = baked(doc, options);
  expect_matches(evaluate(doc, 2, &clip, 1.5f), out, 2, "two sets");
  const Document reference = baked(load_asset(asset("RiggedSimple/glTF-Embedded/RiggedSimple.gltf")), options);
  const auto a = baked_attribute(out, 2, "POSITION"), b = baked_attribute(reference, 2, "POSITION");
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-5) << i;
  EXPECT_FALSE(out.json["meshes"][0]["primitives"][0]["attributes"].contains("JOINTS_1"));
}

// ---- what is kept and dropped ----

TEST(BakeSkin, DropsSkinsAndInfluencesAndKeepsEverythingElse) {
  const Document original = load_asset(asset("CesiumMan/glTF/CesiumMan.gltf"));
  BakeSkinOptions options;
  options.animation = "0";
  options.time_s = 0.5;
  const Document out = baked(original, options);
  EXPECT_FALSE(out.json.contains("skins"));
  EXPECT_FALSE(out.json["nodes"][2].contains("skin"));
  EXPECT_EQ(out.json["nodes"][2]["mesh"], 0);
  const Json& attributes = out.json["meshes"][0]["primitives"][0]["attributes"];
  EXPECT_FALSE(attributes.contains("JOINTS_0"));
  EXPECT_FALSE(attributes.contains("WEIGHTS_0"));
  EXPECT_EQ(attributes["TEXCOORD_0"], original.json["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"]);
  EXPECT_EQ(out.json["meshes"][0]["primitives"][0]["material"],
            original.json["meshes"][0]["primitives"][0]["material"]);
  for (const char* kept : {"materials", "textures", "images", "samplers", "animations", "scenes"})
    EXPECT_EQ(out.json[kept], original.json[kept]) << kept;
  EXPECT_EQ(out.image_bytes, original.image_bytes);
  for (std::size_t i = 0; i < original.json["nodes"].size(); ++i)
    if (i != 2) {
      EXPECT_EQ(out.json["nodes"][i], original.json["nodes"][i]) << i;
    }
  Json node = out.json["nodes"][2], before = original.json["nodes"][2];
  before.erase("skin");
  EXPECT_EQ(node, before) << "the baked node keeps its transform and name";
}

TEST(BakeSkin, SharedMeshIsBakedOncePerNodeOnRecursiveSkeletons) {
  const Document original = load_asset(asset("RecursiveSkeletons/glTF/RecursiveSkeletons.gltf"));
  const std::vector<int> nodes = skinned_nodes(original);
  ASSERT_EQ(nodes.size(), 84u);
  BakeSkinOptions options;
  options.animation = "0";
  options.time_s = 1.0;
  BakeSkinReport report;
  const Document out = baked(original, options, &report);
  ASSERT_EQ(report.baked.size(), 84u);
  std::vector<int> meshes;
  for (const int node : nodes) meshes.push_back(out.json["nodes"][node]["mesh"].get<int>());
  std::sort(meshes.begin(), meshes.end());
  EXPECT_EQ(std::unique(meshes.begin(), meshes.end()) - meshes.begin(), 84) << "one mesh per baked node";
  EXPECT_EQ(out.json["meshes"].size(), 84u) << "the original mesh is reused, not left behind";
  EXPECT_EQ(meshes.front(), 0);
  EXPECT_FALSE(out.json.contains("skins"));
  // Every node was posed differently: the nested skeletons move with their parents.
  EXPECT_NE(baked_attribute(out, nodes[0], "POSITION"), baked_attribute(out, nodes[83], "POSITION"));
}

TEST(BakeSkin, MeshAlsoUsedByAnUnskinnedNodeIsLeftAsItWas) {
  Document doc = load_asset(asset("RiggedSimple/glTF-Embedded/RiggedSimple.gltf"));
  doc.json["nodes"].push_back({{"name", "static copy"}, {"mesh", 0}});
  doc.json["scenes"][0]["nodes"].push_back(doc.json["nodes"].size() - 1);
  const Json mesh_before = doc.json["meshes"][0];
  const Document out = baked(doc, {});
  EXPECT_EQ(out.json["meshes"][0], mesh_before);
  EXPECT_EQ(out.json["meshes"].size(), 2u);
  EXPECT_EQ(out.json["nodes"][2]["mesh"], 1);
  EXPECT_EQ(out.json["nodes"].back()["mesh"], 0);
}

TEST(BakeSkin, MeshOptionBakesOnlyThatMesh) {
  Document doc = load_asset(asset("RiggedSimple/glTF-Embedded/RiggedSimple.gltf"));
  const std::string name = doc.json["meshes"][0].value("name", "");
  ASSERT_FALSE(name.empty());
  BakeSkinOptions options;
  options.mesh = name;
  const Document out = baked(doc, options);
  EXPECT_FALSE(out.json["nodes"][2].contains("skin"));
  options.mesh = "no such mesh";
  auto r = bake_skin(doc, options);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_NE(r.error().message.find(name), std::string::npos) << "lists the skinned meshes: " << r.error().message;
}

// ---- methods ----

TEST(BakeSkin, DualQuaternionEqualsLinearBlendOnSingleInfluenceVerticesOfCesiumMan) {
  const Document original = load_asset(asset("CesiumMan/glTF/CesiumMan.gltf"));
  BakeSkinOptions options;
  options.animation = "0";
  options.time_s = 0.8;
  const Document lbs = baked(original, options);
  options.method = SkinMethod::kDualQuaternion;
  const Document dqs = baked(original, options);
  const Json& prim = original.json["meshes"][0]["primitives"][0];
  const std::vector<float> w = *read_accessor_floats(original, prim["attributes"]["WEIGHTS_0"].get<int>());
  const auto a = baked_attribute(lbs, 2, "POSITION"), b = baked_attribute(dqs, 2, "POSITION");
  std::size_t single = 0, blended_differ = 0;
  for (std::size_t v = 0; v < a.size() / 3; ++v) {
    const double d =
        glm::length(glm::dvec3(a[v * 3] - b[v * 3], a[v * 3 + 1] - b[v * 3 + 1], a[v * 3 + 2] - b[v * 3 + 2]));
    if (w[v * 4] >= 0.99999f) {
      ++single;
      ASSERT_LE(d, 1e-5) << "vertex " << v;
    } else if (d > 1e-4) {
      ++blended_differ;
    }
  }
  EXPECT_GT(single, 100u);
  EXPECT_GT(blended_differ, 0u) << "DQS must differ from LBS somewhere";
}

// ---- vertex animation ----

// Options of a --frames bake of `animation` at `fps`.
BakeSkinOptions frames_options(const std::string& animation, double fps = 30) {
  BakeSkinOptions options;
  options.animation = animation;
  options.mode = BakeMode::kFrames;
  options.fps = fps;
  return options;
}

// A --frames bake read back as a viewer plays it: the base POSITION, the targets' POSITION deltas and
// the node's weights channel (sampled with libanim's own sampler, LINEAR as written).
struct PlayedBake {
  std::vector<float> base;
  std::vector<std::vector<float>> targets;
  std::vector<float> key_times;
  Track weights;

  PlayedBake(const Document& out, int node, int animation = 0) {
    const Json& mesh = out.json["meshes"][out.json["nodes"][node]["mesh"].get<int>()];
    base = baked_attribute(out, node, "POSITION");
    const Json& prim = mesh["primitives"][0];
    if (prim.contains("targets"))
      for (const Json& t : prim["targets"]) targets.push_back(*read_accessor_floats(out, t["POSITION"].get<int>()));
    const Clip clip = *read_clip(out, animation);
    for (const Channel& c : clip.channels)
      if (c.node == node && c.path == TrackPath::kWeights) weights = clip.tracks[c.track];
    key_times = weights.times;
  }
  // The weights in effect at t (the mesh's zeros when the node has no channel).
  std::vector<float> weights_at(float t) const {
    std::vector<float> w(targets.size(), 0.0f);
    if (!targets.empty()) sample_track(weights, t, w);
    return w;
  }
  // base + sum of w_k x target_k.
  std::vector<double> positions_at(float t) const {
    const std::vector<float> w = weights_at(t);
    std::vector<double> p(base.begin(), base.end());
    for (std::size_t k = 0; k < targets.size(); ++k)
      for (std::size_t i = 0; i < p.size(); ++i) p[i] += double(w[k]) * targets[k][i];
    return p;
  }
};

double worst_error(const std::vector<double>& p, const std::vector<glm::dvec3>& ref) {
  double worst = 0;
  for (std::size_t v = 0; v < ref.size(); ++v)
    worst = std::max(worst, glm::length(glm::dvec3(p[v * 3], p[v * 3 + 1], p[v * 3 + 2]) - ref[v]));
  return worst;
}

TEST(BakeSkin, FramesBecomeMorphTargetsThatReproduceEachInstant) {
  const Document original = load_asset(asset("CesiumMan/glTF/CesiumMan.gltf"));
  BakeSkinOptions options = frames_options("0", 10);
  BakeSkinReport report;
  const Document out = baked(original, options, &report);
  const Clip clip = *read_clip(original, 0);
  const std::size_t expected_frames = static_cast<std::size_t>(std::floor(clip.duration_s() * 10 + 1e-6)) + 1 +
                                      (std::fmod(clip.duration_s() * 10, 1.0) > 1e-4 ? 1 : 0);
  ASSERT_EQ(report.frame_count, expected_frames);
  ASSERT_EQ(report.baked.size(), 1u);
  const Json& mesh = out.json["meshes"][0];
  const Json& prim = mesh["primitives"][0];
  // Every frame but the first (the base) differs from the base on this walk: one target each.
  ASSERT_EQ(prim["targets"].size(), report.frame_count - 1);
  EXPECT_EQ(report.baked[0].targets, report.frame_count - 1);
  EXPECT_EQ(mesh["weights"].size(), prim["targets"].size());
  ASSERT_EQ(mesh["extras"]["targetNames"].size(), prim["targets"].size());
  EXPECT_EQ(mesh["extras"]["targetNames"][0], "frame_0001_0.142s");  // CesiumMan starts at 1/24 s
  // The weights channel: one key per frame, all zeros at the base, then one-hot on frame k's target.
  const Json& anim = out.json["animations"][0];
  const Json& channel = anim["channels"].back();
  EXPECT_EQ(channel["target"]["node"], 2);
  EXPECT_EQ(channel["target"]["path"], "weights");
  const Json& sampler = anim["samplers"][channel["sampler"].get<int>()];
  const std::vector<float> times = *read_accessor_floats(out, sampler["input"].get<int>());
  const std::vector<float> values = *read_accessor_floats(out, sampler["output"].get<int>());
  const std::size_t targets = prim["targets"].size();
  ASSERT_EQ(times.size(), report.frame_count);
  ASSERT_EQ(values.size(), report.frame_count * targets);
  EXPECT_NEAR(times.back(), clip.end_s(), 1e-6);
  for (std::size_t f = 0; f < times.size(); ++f)
    for (std::size_t k = 0; k < targets; ++k) ASSERT_EQ(values[f * targets + k], f == k + 1 ? 1.0f : 0.0f);
  // As played: at every key the frame's pose, halfway between keys the mean of the two frames.
  const PlayedBake played(out, 2);
  ASSERT_EQ(played.key_times, times);
  for (std::size_t f = 0; f < times.size(); ++f) {
    const Reference ref = evaluate(original, 2, &clip, times[f]);
    const double tol = 1e-5 * extent_of(ref.positions);
    EXPECT_LE(worst_error(played.positions_at(times[f]), ref.positions), tol) << "frame " << f;
    if (f + 1 == times.size()) continue;
    const Reference next = evaluate(original, 2, &clip, times[f + 1]);
    std::vector<glm::dvec3> mean(ref.positions.size());
    for (std::size_t v = 0; v < mean.size(); ++v) mean[v] = 0.5 * (ref.positions[v] + next.positions[v]);
    EXPECT_LE(worst_error(played.positions_at(0.5f * (times[f] + times[f + 1])), mean), tol) << "after frame " << f;
  }
}

// RiggedSimple with every sampler's last key set to its first: a loop whose end pose is the start pose.
Document looped(const char* file) {
  Document doc = load_asset(asset(file));
  for (Json& sampler : doc.json["animations"][0]["samplers"]) {
    std::vector<float> v = *read_accessor_floats(doc, sampler["output"].get<int>());
    const std::size_t keys = read_accessor_floats(doc, sampler["input"].get<int>())->size();
    const std::size_t width = v.size() / keys;
    std::copy(v.begin(), v.begin() + width, v.end() - width);
    sampler["output"] = add_float_accessor(doc, v, width == 4 ? "VEC4" : "VEC3", false);
  }
  return doc;
}

TEST(BakeSkin, AFrameEqualToTheBaseGetsNoTargetAndAllZeroWeightsAndStillPlaysTheSame) {
  const Document original = looped("RiggedSimple/glTF-Embedded/RiggedSimple.gltf");
  const Clip clip = *read_clip(original, 0);
  BakeSkinOptions options = frames_options("0", 4);
  BakeSkinReport report;
  const Document out = baked(original, options, &report);
  const int node = skinned_nodes(original)[0];
  const PlayedBake played(out, node);
  // The first frame is the base and the last equals it: neither has a target.
  ASSERT_EQ(played.key_times.size(), report.frame_count);
  ASSERT_EQ(played.targets.size(), report.frame_count - 2);
  for (const auto& t : played.targets)
    EXPECT_TRUE(std::any_of(t.begin(), t.end(), [](float d) { return d != 0.0f; })) << "an all-zero target";
  const Json& mesh = out.json["meshes"][out.json["nodes"][node]["mesh"].get<int>()];
  ASSERT_EQ(mesh["extras"]["targetNames"].size(), played.targets.size());
  char last_name[64];  // the last target is the frame before the end
  std::snprintf(last_name, sizeof last_name, "frame_%04zu_%.3fs", report.frame_count - 2,
                double(played.key_times[report.frame_count - 2]));
  EXPECT_EQ(mesh["extras"]["targetNames"].back(), last_name);
  const std::vector<float> last = played.weights_at(played.key_times.back());
  EXPECT_TRUE(std::all_of(last.begin(), last.end(), [](float w) { return w == 0.0f; }));
  for (const float t : played.key_times) {
    const Reference ref = evaluate(original, node, &clip, t);
    EXPECT_LE(worst_error(played.positions_at(t), ref.positions), 1e-5 * extent_of(ref.positions)) << "t " << t;
  }
}

TEST(BakeSkin, FramesFromToBakeOnlyThatSpanOnTheOneGrid) {
  const Document original = load_asset(asset("CesiumMan/glTF/CesiumMan.gltf"));
  const Clip clip = *read_clip(original, 0);
  BakeSkinOptions options = frames_options("0", 10);
  options.from_s = 0.5;
  options.to_s = 1.25;
  BakeSkinReport report;
  const Document out = baked(original, options, &report);
  const std::vector<double> grid = frame_times(0.5, 1.25, 10);
  ASSERT_EQ(report.frame_count, grid.size());
  const PlayedBake played(out, 2);
  ASSERT_EQ(played.key_times.size(), grid.size());
  for (std::size_t f = 0; f < grid.size(); ++f) EXPECT_FLOAT_EQ(played.key_times[f], float(grid[f]));
  EXPECT_EQ(played.key_times.front(), 0.5f);
  EXPECT_EQ(played.key_times.back(), 1.25f);
  // The base is the pose at --from; every key plays its instant.
  expect_matches(evaluate(original, 2, &clip, 0.5f), out, 2, "base at from");
  for (const float t : played.key_times) {
    const Reference ref = evaluate(original, 2, &clip, t);
    EXPECT_LE(worst_error(played.positions_at(t), ref.positions), 1e-5 * extent_of(ref.positions)) << "t " << t;
  }
  // Only one end given: the other is the animation's.
  options.to_s.reset();
  const Document tail = baked(original, options, &report);
  EXPECT_EQ(report.frame_count, frame_times(0.5, clip.end_s(), 10).size());
  options.from_s.reset();
  options.to_s = 0.5;
  const Document head = baked(original, options, &report);
  EXPECT_EQ(report.frame_count, frame_times(clip.start_s(), 0.5, 10).size());
}

TEST(BakeSkin, FramesFromToOutsideTheAnimationOrReversedAreUsageErrorsNamingTheFields) {
  const Document original = load_asset(asset("CesiumMan/glTF/CesiumMan.gltf"));
  struct Case {
    std::optional<double> from_s, to_s;
    std::string message;
  };
  const std::vector<Case> cases = {
      {3.0, {}, "`from_s` 3 s is outside the animation (0.0416666"},
      {{}, 2.5, "`to_s` 2.5 s is outside the animation"},
      {0.0, {}, "`from_s` 0 s is outside the animation"},  // before the first key (1/24 s)
      {1.0, 0.5, "`from_s` (1 s) must be before `to_s` (0.5 s)"},
      {1.0, 1.0, "`from_s` (1 s) must be before `to_s` (1 s)"},
      {2.0, {}, "must be before `to_s` (2 s)"},  // from at the end: nothing left to bake
  };
  for (const Case& c : cases) {
    Document doc = original;
    const Json before = doc.json;
    BakeSkinOptions options = frames_options("0");
    options.from_s = c.from_s;
    options.to_s = c.to_s;
    auto r = bake_skin(doc, options);
    ASSERT_FALSE(r) << c.message;
    EXPECT_EQ(r.error().code, ErrorCode::kUsage);
    EXPECT_EQ(r.error().pointer, "/animations/0") << c.message;
    EXPECT_NE(r.error().message.find(c.message), std::string::npos) << r.error().message;
    EXPECT_EQ(doc.json, before);
  }
  // The bounds as printed (9 digits) are inside: a user can copy them from the message.
  Document doc = original;
  BakeSkinOptions options = frames_options("0");
  options.from_s = 0.0416666195;
  options.to_s = 2.0;
  auto r = bake_skin(doc, options);
  ASSERT_TRUE(r) << r.error().message;
}

TEST(BakeSkin, NoNormalsWritesPositionOnlyTargetsAndKeepsTheBaseNormals) {
  const Document original = load_asset(asset("CesiumMan/glTF/CesiumMan.gltf"));
  BakeSkinOptions options = frames_options("0", 5);
  const Document full = baked(original, options);
  options.no_normals = true;
  const Document lean = baked(original, options);
  const Json& prim = lean.json["meshes"][0]["primitives"][0];
  ASSERT_FALSE(prim["targets"].empty());
  EXPECT_EQ(prim["targets"].size(), full.json["meshes"][0]["primitives"][0]["targets"].size());
  for (const Json& t : prim["targets"]) EXPECT_EQ(t, Json({{"POSITION", t["POSITION"]}}));
  EXPECT_TRUE(full.json["meshes"][0]["primitives"][0]["targets"][0].contains("NORMAL"));
  // The base keeps the first frame's normals; the positions are those of the full bake.
  EXPECT_EQ(baked_attribute(lean, 2, "NORMAL"), baked_attribute(full, 2, "NORMAL"));
  const PlayedBake a(full, 2), b(lean, 2);
  for (const float t : a.key_times) EXPECT_EQ(a.positions_at(t), b.positions_at(t)) << t;
}

TEST(BakeSkin, TargetNamesJoinTheMeshsOtherExtrasAndOldNamesGoWithTheirTargets) {
  Document doc = load_asset(asset("CesiumMan/glTF/CesiumMan.gltf"));
  doc.json["meshes"][0]["extras"] = {{"author", "someone"}, {"targetNames", {"old"}}, {"lod", 2}};
  BakeSkinOptions options = frames_options("0", 5);
  const Document out = baked(doc, options);
  const Json& mesh = out.json["meshes"][0];
  EXPECT_EQ(mesh["extras"]["author"], "someone");
  EXPECT_EQ(mesh["extras"]["lod"], 2);
  EXPECT_EQ(mesh["extras"]["targetNames"].size(), mesh["primitives"][0]["targets"].size());
  EXPECT_EQ(mesh["extras"].size(), 3u);
  // One pose: the mesh has no targets any more, so neither names; the other extras stay.
  options.mode = BakeMode::kInstant;
  options.time_s = 1.0;
  const Document still = baked(doc, options);
  EXPECT_EQ(still.json["meshes"][0]["extras"], Json({{"author", "someone"}, {"lod", 2}}));
  // A morph-only mesh frozen at a time loses the names of its targets, and empty extras go too.
  Document morph = MorphMesh().document();
  morph.json["meshes"][0]["extras"] = {{"targetNames", {"smile", "frown"}}};
  BakeSkinOptions at;
  at.animation = "Morph";
  at.time_s = 0.5;
  const Document frozen = baked(morph, at);
  EXPECT_FALSE(frozen.json["meshes"][0].contains("extras"));
  // Extras that are no object are kept, and the names left out with a warning.
  doc.json["meshes"][0]["extras"] = "a note";
  options.mode = BakeMode::kFrames;
  options.time_s.reset();
  BakeSkinReport report;
  const Document noted = baked(doc, options, &report);
  EXPECT_EQ(noted.json["meshes"][0]["extras"], "a note");
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_EQ(report.warnings[0].pointer, "/meshes/0/extras");
  EXPECT_NE(report.warnings[0].message.find("targetNames"), std::string::npos);
}

TEST(BakeSkin, FramesReportProgressFromTheCallingThreadUpToTheTotal) {
  const Document original = load_asset(asset("CesiumMan/glTF/CesiumMan.gltf"));
  for (const int threads : {1, 2, 3}) {
    BakeSkinOptions options = frames_options("0", 30);
    options.threads = threads;
    std::vector<std::pair<std::size_t, std::size_t>> calls;
    const std::thread::id caller = std::this_thread::get_id();
    bool other_thread = false;
    options.progress = [&](std::size_t done, std::size_t total) {
      calls.emplace_back(done, total);
      other_thread |= std::this_thread::get_id() != caller;
    };
    BakeSkinReport report;
    baked(original, options, &report);
    ASSERT_FALSE(calls.empty());
    EXPECT_FALSE(other_thread);
    EXPECT_EQ(calls.back(), std::make_pair(report.frame_count, report.frame_count));
    for (std::size_t i = 1; i < calls.size(); ++i) EXPECT_GT(calls[i].first, calls[i - 1].first);
    EXPECT_GE(calls.size(), 2u) << "a bake of " << report.frame_count << " frames reports more than once";
  }
  // One pose reports nothing.
  BakeSkinOptions once;
  once.animation = "0";
  once.time_s = 0.5;
  std::size_t calls = 0;
  once.progress = [&](std::size_t, std::size_t) { ++calls; };
  baked(original, once);
  EXPECT_EQ(calls, 0u);
}

TEST(BakeSkin, MaxSizeRefusesWithTheEstimateBeforeWritingAndTheDefaultBakes) {
  const Document original = load_asset(asset("CesiumMan/glTF/CesiumMan.gltf"));
  BakeSkinOptions options = frames_options("0", 30);
  BakeSkinReport report;
  baked(original, options, &report);  // the default 256 MB: about 4.6 MB here
  ASSERT_EQ(report.frame_count, 60u);
  options.max_size_bytes = 1000000;
  Document doc = original;
  const Json before = doc.json;
  auto r = bake_skin(doc, options);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().pointer, "/animations/0");
  // 59 targets x 3273 vertices x 24 bytes (POSITION, NORMAL) = 4634568, and 60 x 59 x 4 + 60 x 4 = 14400
  // bytes of weights: 4648968 bytes.
  for (const char* part :
       {"`frames` would write about 4.65 MB", "59 morph targets x 3273 vertices x 24 bytes",
        "14.4 kB of weights for 60 frames", "more than `max_size_bytes` 1 MB",
        "use a lower `fps`, a shorter `from_s`/`to_s` span, `no_normals` or a larger `max_size_bytes`"})
    EXPECT_NE(r.error().message.find(part), std::string::npos) << part << " in " << r.error().message;
  EXPECT_EQ(doc.json, before);
  // Positions only halve the targets: 59 x 3273 x 12 + 14400 = 2331684 bytes.
  options.no_normals = true;
  r = bake_skin(doc, options);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("about 2.33 MB (59 morph targets x 3273 vertices x 12 bytes"), std::string::npos)
      << r.error().message;
  options.max_size_bytes = 2331683;  // one byte short of the estimate: refused
  EXPECT_FALSE(bake_skin(doc, options).has_value());
  EXPECT_EQ(doc.json, before);
  options.max_size_bytes = 2331684;  // exactly the estimate: accepted
  EXPECT_TRUE(bake_skin(doc, options).has_value());
  // The option is a lower bound under the stated ceiling, never above it.
  for (const std::size_t bad : {std::size_t{0}, kMaxBakeBytes + 1}) {
    Document d = original;
    options.max_size_bytes = bad;
    auto refused = bake_skin(d, options);
    ASSERT_FALSE(refused);
    EXPECT_NE(refused.error().message.find("`max_size_bytes` must be 1 to 1073741824 bytes"), std::string::npos)
        << refused.error().message;
  }
}

TEST(BakeSkin, FramesOnOneThreadAndManyAreIdentical) {
  const Document original = load_asset(asset("Fox/glTF/Fox.gltf"));
  BakeSkinOptions options;
  options.animation = "Walk";
  options.mode = BakeMode::kFrames;
  options.threads = 1;
  const Document one = baked(original, options);
  options.threads = 4;
  const Document many = baked(original, options);
  EXPECT_EQ(one.json, many.json);
  ASSERT_EQ(one.buffers.size(), many.buffers.size());
  for (std::size_t b = 0; b < one.buffers.size(); ++b) EXPECT_EQ(one.buffers[b], many.buffers[b]);
}

// ---- Draco ----

TEST(BakeSkin, DracoOutputDecodesToTheBakedPositionsWithinTheQuantisationStep) {
  for (const char* file :
       {"CesiumMan/glTF/CesiumMan.gltf", "Fox/glTF/Fox.gltf", "CesiumMan/glTF-Draco/CesiumMan.gltf"}) {
    const Document original = load_asset(asset(file));
    BakeSkinOptions options;
    options.animation = "0";
    options.time_s = 0.5;
    const Document plain = baked(original, options);
    options.draco = DracoEncodeOptions{};
    options.draco->position_bits = 12;
    const Document compressed = baked(original, options);
    const int mesh = compressed.json["nodes"][skinned_nodes(original)[0]]["mesh"].get<int>();
    ASSERT_TRUE(compressed.json["meshes"][mesh]["primitives"][0]["extensions"].contains("KHR_draco_mesh_compression"))
        << file;
    auto decoded = decode_draco_primitive(compressed, mesh, 0);
    ASSERT_TRUE(decoded.has_value()) << file << ": " << decoded.error().message;
    const std::vector<float> p = baked_attribute(plain, skinned_nodes(original)[0], "POSITION");
    std::vector<float> q(decoded->vertex_count * 3);
    ASSERT_EQ(decoded->attributes[0].semantic, "POSITION");
    std::memcpy(q.data(), decoded->attributes[0].bytes.data(), q.size() * 4);
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (std::size_t v = 0; v < p.size() / 3; ++v) {
      lo = glm::min(lo, glm::vec3(p[v * 3], p[v * 3 + 1], p[v * 3 + 2]));
      hi = glm::max(hi, glm::vec3(p[v * 3], p[v * 3 + 1], p[v * 3 + 2]));
    }
    const float extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    const float step = extent / (std::exp2(12.0f) - 1.0f);
    // Draco reorders and merges vertices: every decoded vertex lies within a step of a baked one.
    for (std::size_t v = 0; v < decoded->vertex_count; ++v) {
      float best = 1e30f;
      for (std::size_t u = 0; u < p.size() / 3; ++u)
        best = std::min(best, glm::length(glm::vec3(q[v * 3] - p[u * 3], q[v * 3 + 1] - p[u * 3 + 1],
                                                    q[v * 3 + 2] - p[u * 3 + 2])));
      ASSERT_LE(best, step * std::sqrt(3.0f)) << file << " vertex " << v;
    }
    const Json& used = compressed.json["extensionsUsed"];
    EXPECT_NE(std::find(used.begin(), used.end(), "KHR_draco_mesh_compression"), used.end());
  }
}

TEST(BakeSkin, DracoInputBakedPlainDropsTheExtension) {
  const Document out = baked(load_asset(asset("RiggedSimple/glTF-Draco/RiggedSimple.gltf")), {});
  EXPECT_FALSE(out.json.contains("extensionsUsed"));
  EXPECT_FALSE(out.json.contains("extensionsRequired"));
  EXPECT_FALSE(out.json["meshes"][0]["primitives"][0].contains("extensions"));
}

// ---- bad input and options ----

TEST(BakeSkin, NothingToBakeIsUnsupported) {
  // Valid glTF (a node animation, no skin, no morph targets) that bake-skin has no work for.
  Document doc = load_asset(asset("AnimatedCube/glTF/AnimatedCube.gltf"));
  auto r = bake_skin(doc, {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUnsupported);
  EXPECT_EQ(r.error().pointer, "/nodes");
  EXPECT_NE(r.error().message.find("nothing to bake"), std::string::npos) << r.error().message;
}

// ---- morph-only meshes (no skin) ----

TEST(BakeSkin, AMorphOnlyMeshIsBakedByItsWeightsAtTheTime) {
  const MorphMesh morph;
  for (const float t : {0.0f, 0.5f, 1.0f, 1.5f, 2.0f}) {
    BakeSkinOptions options;
    options.animation = "Morph";
    options.time_s = t;
    BakeSkinReport report;
    const Document out = baked(morph.document(), options, &report);
    EXPECT_TRUE(report.warnings.empty());
    ASSERT_EQ(report.baked.size(), 1u);
    const std::vector<float> expected = morph.morphed_positions(morph.weights_at(t));
    const std::vector<float> p = baked_attribute(out, 0, "POSITION");
    ASSERT_EQ(p.size(), expected.size());
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(p[i], expected[i], 1e-6f) << "t " << t << " component " << i;
    // Normals are morphed and renormalised, as skinning leaves them.
    const std::vector<float> n = baked_attribute(out, 0, "NORMAL");
    ASSERT_EQ(n.size(), morph.normals.size());
    const float w0 = morph.weights_at(t)[0];
    for (std::size_t v = 0; v < 6; ++v) {
      const glm::vec3 expect =
          glm::normalize(glm::vec3(morph.normals[v * 3] + w0 * morph.target0_normals[v * 3],
                                   morph.normals[v * 3 + 1] + w0 * morph.target0_normals[v * 3 + 1],
                                   morph.normals[v * 3 + 2] + w0 * morph.target0_normals[v * 3 + 2]));
      EXPECT_TRUE(vec_near(glm::vec3(n[v * 3], n[v * 3 + 1], n[v * 3 + 2]), expect, 1e-6f)) << "vertex " << v;
    }
    const Json& mesh = out.json["meshes"][out.json["nodes"][0]["mesh"].get<int>()];
    EXPECT_FALSE(mesh["primitives"][0].contains("targets"));
    EXPECT_FALSE(mesh.contains("weights"));
    EXPECT_EQ(out.json["nodes"][0]["translation"], Json({2, 0, 0}));  // the node keeps its transform
    EXPECT_FALSE(out.json.contains("animations"));                    // its only channel animated the baked weights
  }
}

TEST(BakeSkin, AMorphOnlyMeshAtRestUsesItsDefaultWeights) {
  const MorphMesh morph;
  const Document out = baked(morph.document(), {});
  const std::vector<float> expected = morph.morphed_positions({0.1f, 0.2f});
  const std::vector<float> p = baked_attribute(out, 0, "POSITION");
  ASSERT_EQ(p.size(), expected.size());
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(p[i], expected[i], 1e-6f) << i;
}

TEST(BakeSkin, FramesKeepAMorphOnlyMeshAsItIsWithAWarning) {
  const MorphMesh morph;
  Document doc = morph.document();
  const Json before = doc.json;
  BakeSkinOptions options;
  options.animation = "Morph";
  options.mode = BakeMode::kFrames;
  auto r = bake_skin(doc, options);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_TRUE(r->baked.empty());
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_EQ(r->warnings[0].pointer, "/nodes/0");
  EXPECT_NE(r->warnings[0].message.find("already vertex animation"), std::string::npos) << r->warnings[0].message;
  EXPECT_EQ(doc.json, before);
  // Nothing is baked, but a span outside the animation is still refused.
  options.from_s = 5.0;
  auto refused = bake_skin(doc, options);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().pointer, "/animations/0");
  EXPECT_NE(refused.error().message.find("`from_s` 5 s is outside the animation (0 s to 2 s)"), std::string::npos)
      << refused.error().message;
}

TEST(BakeSkin, AMorphWeightBeyondFloatRangeIsBadInput) {
  Document doc = MorphMesh().document();
  doc.json["meshes"][0]["weights"][1] = 1e300;
  auto r = bake_skin(doc, {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
  EXPECT_EQ(r.error().pointer, "/meshes/0/weights/1");
  EXPECT_NE(r.error().message.find("finite"), std::string::npos) << r.error().message;
}

// ---- bounds: the work a --frames bake asks for is refused with the estimate ----

// RiggedSimple with its animation's key times multiplied by `factor`.
Document stretched(const char* file, float factor) {
  Document doc = load_asset(asset(file));
  for (Json& sampler : doc.json["animations"][0]["samplers"]) {
    std::vector<float> times = *read_accessor_floats(doc, sampler["input"].get<int>());
    for (float& t : times) t *= factor;
    sampler["input"] = add_float_accessor(doc, times, "SCALAR", true);
  }
  return doc;
}

TEST(BakeSkin, FramesThatAskForAbsurdWorkAreRefusedWithTheEstimate) {
  struct Case {
    const char* file;
    float factor;
    double fps;
    std::string mentions;
    std::string advice;
  };
  const std::string less_work = "lower `fps`, bake a shorter `from_s`/`to_s` span or bake `time_s` instants";
  const std::vector<Case> cases = {
      {"RiggedSimple/glTF-Embedded/RiggedSimple.gltf", 3e30f, 1, "keys a track may have", less_work},  // 3e30 frames
      {"RiggedSimple/glTF-Embedded/RiggedSimple.gltf", 5000, 30, "`frames` would write about",
       "more than `max_size_bytes` 256 MB"},                                             // frames x targets
      {"CesiumMan/glTF-Binary/CesiumMan.glb", 1000, 1000, "vertex updates", less_work},  // frames x vertices
  };
  for (const Case& c : cases) {
    Document doc = stretched(c.file, c.factor);
    const Json before = doc.json;
    BakeSkinOptions options;
    options.animation = "0";
    options.mode = BakeMode::kFrames;
    options.fps = c.fps;
    auto r = bake_skin(doc, options);
    ASSERT_FALSE(r) << c.mentions;
    EXPECT_EQ(r.error().code, ErrorCode::kUsage) << r.error().message;
    EXPECT_NE(r.error().message.find(c.mentions), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("frames"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(c.advice), std::string::npos) << r.error().message;
    EXPECT_EQ(doc.json, before) << "a refused bake leaves the document as it was";
  }
}

TEST(BakeSkin, DanglingOrMistypedAccessorsAreBadInputNotReadsOffTheEnd) {
  const char* plain = "RiggedSimple/glTF-Embedded/RiggedSimple.gltf";
  const std::string prim = "/meshes/0/primitives/0";
  auto attributes = [](Document& d) -> Json& { return d.json["meshes"][0]["primitives"][0]["attributes"]; };
  struct Case {
    const char* name;
    std::function<void(Document&)> mutate;
    std::string pointer;
    std::string mentions;
  };
  const std::vector<Case> cases = {
      {"POSITION past the end", [&](Document& d) { attributes(d)["POSITION"] = 9999; }, prim + "/attributes/POSITION",
       "accessor 9999"},
      {"POSITION negative", [&](Document& d) { attributes(d)["POSITION"] = -1; }, prim + "/attributes/POSITION",
       "accessor -1"},
      {"POSITION huge", [&](Document& d) { attributes(d)["POSITION"] = std::uint64_t{1} << 40; },
       prim + "/attributes/POSITION", "accessors"},
      {"JOINTS_0 past the end", [&](Document& d) { attributes(d)["JOINTS_0"] = 9999; }, prim + "/attributes/JOINTS_0",
       "accessor 9999"},
      {"WEIGHTS_0 a string", [&](Document& d) { attributes(d)["WEIGHTS_0"] = "2"; }, prim + "/attributes/WEIGHTS_0",
       "accessor index"},
      {"JOINTS_0 of MAT4", [&](Document& d) { attributes(d)["JOINTS_0"] = d.json["skins"][0]["inverseBindMatrices"]; },
       prim + "/attributes/JOINTS_0", "VEC4"},
      {"inverseBindMatrices past the end", [](Document& d) { d.json["skins"][0]["inverseBindMatrices"] = 9999; },
       "/skins/0/inverseBindMatrices", "accessor 9999"},
      {"target POSITION past the end",
       [](Document& d) {
         d.json["meshes"][0]["primitives"][0]["targets"] = Json::array({{{"POSITION", 9999}}});
       },
       prim + "/targets/0/POSITION", "accessor 9999"},
      {"target POSITION a SCALAR",
       [](Document& d) {
         d.json["meshes"][0]["primitives"][0]["targets"] =
             Json::array({{{"POSITION", d.json["animations"][0]["samplers"][0]["input"]}}});
       },
       prim + "/targets/0/POSITION", "VEC3"},
  };
  for (const Case& c : cases) {
    Document doc = load_asset(asset(plain));
    c.mutate(doc);
    auto r = bake_skin(doc, {});
    ASSERT_FALSE(r) << c.name;
    EXPECT_EQ(r.error().code, ErrorCode::kBadInput) << c.name << ": " << r.error().message;
    EXPECT_EQ(r.error().pointer, c.pointer) << c.name << ": " << r.error().message;
    EXPECT_NE(r.error().message.find(c.mentions), std::string::npos) << c.name << ": " << r.error().message;
  }
}

TEST(BakeSkin, JointIndexOutOfRangeIsBadInputNamingTheAttribute) {
  Document doc = load_asset(asset("RiggedSimple/glTF-Embedded/RiggedSimple.gltf"));
  doc.json["skins"][0]["joints"].erase(doc.json["skins"][0]["joints"].size() - 1);
  auto r = bake_skin(doc, {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
  EXPECT_EQ(r.error().pointer, "/meshes/0/primitives/0/attributes/JOINTS_0");
  EXPECT_NE(r.error().message.find("joint 1"), std::string::npos) << r.error().message;
}

TEST(BakeSkin, WeightsSummingToZeroWarnAndKeepTheUnskinnedPosition) {
  Document doc = load_asset(asset("RiggedSimple/glTF-Embedded/RiggedSimple.gltf"));
  Json& attributes = doc.json["meshes"][0]["primitives"][0]["attributes"];
  std::vector<float> w = *read_accessor_floats(doc, attributes["WEIGHTS_0"].get<int>());
  std::fill(w.begin() + 12, w.begin() + 16, 0.0f);  // vertex 3
  attributes["WEIGHTS_0"] = add_float_accessor(doc, w, "VEC4", false);
  const std::vector<float> rest = *read_accessor_floats(doc, attributes["POSITION"].get<int>());
  BakeSkinOptions options;
  options.animation = "0";
  options.time_s = 1.0;
  BakeSkinReport report;
  const Document out = baked(doc, options, &report);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_EQ(report.warnings[0].pointer, "/meshes/0/primitives/0/attributes/WEIGHTS_0");
  EXPECT_NE(report.warnings[0].message.find("vertex 3"), std::string::npos) << report.warnings[0].message;
  const std::vector<float> p = baked_attribute(out, 2, "POSITION");
  for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(p[9 + c], rest[9 + c]);
}

TEST(BakeSkin, TimeOutsideTheAnimationIsClampedWithAWarning) {
  const Document original = load_asset(asset("RiggedSimple/glTF-Embedded/RiggedSimple.gltf"));
  const Clip clip = *read_clip(original, 0);
  BakeSkinOptions options;
  options.animation = "0";
  options.time_s = 99.0;
  BakeSkinReport report;
  const Document late = baked(original, options, &report);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_EQ(report.warnings[0].pointer, "/animations/0");
  EXPECT_NEAR(report.time_s, clip.end_s(), 1e-6);
  expect_matches(evaluate(original, 2, &clip, clip.end_s()), late, 2, "clamped to the end");
  options.time_s = -5.0;
  baked(original, options, &report);
  EXPECT_NEAR(report.time_s, clip.start_s(), 1e-6);
}

struct Rejection {
  const char* name;
  const char* file;
  std::function<void(Document&)> mutate;
  ErrorCode code;
  std::string pointer;
  std::string message;  // a fragment only this rejection produces
  bool draco_output = false;
};

TEST(BakeSkin, EveryMalformedSkinOrMeshIsRejectedNamingWhere) {
  const char* plain = "RiggedSimple/glTF-Embedded/RiggedSimple.gltf";
  const char* draco = "RiggedSimple/glTF-Draco/RiggedSimple.gltf";
  for (const char* file : {plain, draco}) {
    Document doc = load_asset(asset(file));
    auto baseline = bake_skin(doc, BakeSkinOptions{});
    ASSERT_TRUE(baseline) << file << " unchanged bakes: " << baseline.error().message;
  }
  const std::string prim = "/meshes/0/primitives/0";
  auto attributes = [](Document& d) -> Json& { return d.json["meshes"][0]["primitives"][0]["attributes"]; };
  const std::vector<Rejection> cases = {
      {"no POSITION", plain, [&](Document& d) { attributes(d).erase("POSITION"); }, ErrorCode::kBadInput,
       prim + "/attributes", "a skinned primitive needs POSITION"},
      {"no WEIGHTS_0", plain, [&](Document& d) { attributes(d).erase("WEIGHTS_0"); }, ErrorCode::kBadInput,
       prim + "/attributes", "needs JOINTS_0 and WEIGHTS_0"},
      {"JOINTS_1 alone", plain, [&](Document& d) { attributes(d)["JOINTS_1"] = attributes(d)["JOINTS_0"]; },
       ErrorCode::kBadInput, prim + "/attributes", "JOINTS_1 and WEIGHTS_1 must come together"},
      {"JOINTS_2", plain, [&](Document& d) { attributes(d)["JOINTS_2"] = attributes(d)["JOINTS_0"]; },
       ErrorCode::kUnsupported, prim + "/attributes", "more than 8 influences"},
      {"NORMAL count", plain, [&](Document& d) { attributes(d)["NORMAL"] = d.json["skins"][0]["inverseBindMatrices"]; },
       ErrorCode::kBadInput, prim + "/attributes/NORMAL", "NORMAL must be a VEC3 accessor, not 'MAT4'"},
      {"WEIGHTS_0 count", plain,
       [&](Document& d) {
         attributes(d)["WEIGHTS_0"] = add_float_accessor(d, std::vector<float>(8, 0.25f), "VEC4", false);
       },
       ErrorCode::kBadInput, prim + "/attributes/WEIGHTS_0", "WEIGHTS_0 holds 2 elements of 4"},
      {"empty joints", plain, [](Document& d) { d.json["skins"][0]["joints"] = Json::array(); }, ErrorCode::kBadInput,
       "/skins/0", "a non-empty 'joints' array"},
      {"joint not a node", plain, [](Document& d) { d.json["skins"][0]["joints"][0] = 999; }, ErrorCode::kBadInput,
       "/skins/0/joints/0", "joint is not a node of this file"},
      {"IBM not MAT4", plain,
       [&](Document& d) { d.json["skins"][0]["inverseBindMatrices"] = attributes(d)["POSITION"]; },
       ErrorCode::kBadInput, "/skins/0/inverseBindMatrices", "inverseBindMatrices must be a MAT4 accessor"},
      {"fewer IBMs than joints", plain, [](Document& d) { d.json["skins"][0]["joints"].push_back(0); },
       ErrorCode::kBadInput, "/skins/0/inverseBindMatrices", "fewer inverse bind matrices than joints"},
      {"singular mesh node", plain,
       [](Document& d) {
         d.json["nodes"][2]["scale"] = {0, 1, 1};
       },
       ErrorCode::kBadInput, "/nodes/2", "global transform is singular"},
      {"no primitives", plain, [](Document& d) { d.json["meshes"][0].erase("primitives"); }, ErrorCode::kBadInput,
       "/meshes/0", "a mesh needs 'primitives'"},
      {"Draco with targets", draco,
       [](Document& d) {
         d.json["meshes"][0]["primitives"][0]["targets"] = Json::array({{{"POSITION", 0}}});
       },
       ErrorCode::kUnsupported, prim, "Draco-compressed primitives with morph targets"},
      {"attribute outside the Draco data", draco,
       [&](Document& d) { attributes(d)["TEXCOORD_5"] = attributes(d)["POSITION"]; }, ErrorCode::kUnsupported,
       prim + "/attributes/TEXCOORD_5", "TEXCOORD_5 is not in the Draco data"},
      {"--draco on lines", plain, [](Document& d) { d.json["meshes"][0]["primitives"][0]["mode"] = 1; },
       ErrorCode::kUnsupported, prim + "/mode", "compresses triangle lists only (mode 4)", true},
  };
  for (const Rejection& c : cases) {
    Document doc = load_asset(asset(c.file));
    c.mutate(doc);
    BakeSkinOptions options;
    if (c.draco_output) options.draco = DracoEncodeOptions{};
    auto r = bake_skin(doc, options);
    ASSERT_FALSE(r) << c.name;
    EXPECT_EQ(r.error().code, c.code) << c.name << ": " << r.error().message;
    EXPECT_EQ(r.error().pointer, c.pointer) << c.name << ": " << r.error().message;
    EXPECT_NE(r.error().message.find(c.message), std::string::npos) << c.name << ": " << r.error().message;
  }
}

// --time and --frames need an animation: left out, the op takes the file's only one; with none or
// several it must be named, and the error lists them.
TEST(BakeSkin, TimeAndFramesTakeTheOnlyAnimation) {
  const Document original = load_asset(asset("RiggedSimple/glTF-Embedded/RiggedSimple.gltf"));
  for (const BakeMode mode : {BakeMode::kInstant, BakeMode::kFrames}) {
    BakeSkinOptions o;
    o.mode = mode;
    if (mode == BakeMode::kInstant) o.time_s = 0.5;
    Document taken = original;
    auto r = bake_skin(taken, o);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->animation, 0);
    EXPECT_EQ(r->animation_label, animation_label(original, 0));
    o.animation = "0";
    Document named = original;
    ASSERT_TRUE(bake_skin(named, o));
    EXPECT_EQ(taken.json, named.json);
  }
  // The rest pose needs none, and names none.
  Document rest = original;
  auto r = bake_skin(rest, BakeSkinOptions{});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->animation, -1);

  Document none = original;
  none.json.erase("animations");
  BakeSkinOptions at;
  at.time_s = 1.0;
  auto no_animation = bake_skin(none, at);
  ASSERT_FALSE(no_animation);
  EXPECT_EQ(no_animation.error().code, ErrorCode::kUsage);
  EXPECT_EQ(no_animation.error().pointer, "/animations");
  EXPECT_EQ(no_animation.error().message,
            "`time_s` needs `animation` (without it the rest pose is baked), and the file has no animations");
  Document fox = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  BakeSkinOptions frames;
  frames.mode = BakeMode::kFrames;
  auto several = bake_skin(fox, frames);
  ASSERT_FALSE(several);
  EXPECT_EQ(several.error().message,
            "`frames` needs `animation` (the animation to bake): the file has 3 animations (#0 'Survey', #1 'Walk', "
            "#2 'Run')");
}

TEST(BakeSkin, BadOptionsAreUsageErrors) {
  const Document original = load_asset(asset("RiggedSimple/glTF-Embedded/RiggedSimple.gltf"));
  auto expect_usage = [&](const BakeSkinOptions& o, const std::string& mentions) {
    Document doc = original;
    auto r = bake_skin(doc, o);
    ASSERT_FALSE(r) << mentions;
    EXPECT_EQ(r.error().code, ErrorCode::kUsage) << mentions;
    EXPECT_NE(r.error().message.find(mentions), std::string::npos) << r.error().message;
  };
  {
    Document doc = original;
    BakeSkinOptions baseline;
    baseline.animation = "0";
    baseline.mode = BakeMode::kFrames;
    auto r = bake_skin(doc, baseline);
    ASSERT_TRUE(r) << "the baseline options bake: " << r.error().message;
  }
  BakeSkinOptions o;
  o.mode = BakeMode::kFrames;
  o.animation = "0";
  o.fps = 0;
  expect_usage(o, "`fps` must be a number in (0, 1000]");
  o.fps = 30;
  o.draco = DracoEncodeOptions{};
  expect_usage(o, "`draco` cannot compress `frames` output");
  o.draco.reset();
  o.time_s = 1.0;
  expect_usage(o, "it cannot take `time_s`");
  o = {};
  o.animation = "NoSuchAnimation";
  expect_usage(o, "no animation");
  o = {};
  o.threads = 100000;
  expect_usage(o, "`threads` must be 0 (all cores) to 256");
  // The options that shape a vertex animation, on one pose.
  o = {};
  o.animation = "0";
  o.from_s = 0.5;
  expect_usage(o, "`from_s` needs `frames`");
  o.from_s.reset();
  o.to_s = 0.5;
  expect_usage(o, "`to_s` needs `frames`");
  o.to_s.reset();
  o.no_normals = true;
  expect_usage(o, "`no_normals` needs `frames`");
  o = {};
  o.animation = "0";
  o.mode = BakeMode::kFrames;
  o.from_s = std::nan("");
  expect_usage(o, "`from_s` must be a finite number");
  o.from_s.reset();
  o.to_s = HUGE_VAL;
  expect_usage(o, "`to_s` must be a finite number");
  o = {};
  o.draco = DracoEncodeOptions{};
  o.draco->position_bits = 99;
  expect_usage(o, "position_bits is 99");
}

}  // namespace
}  // namespace anim::test
