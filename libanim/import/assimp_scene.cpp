// The FBX and Collada reader: assimp's aiScene into ImportedScene, in glTF's axes and metres.
#include "libanim/import/assimp_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/matrix_decompose.hpp>

#include "libanim/core/format.h"
#include "libanim/core/limits.h"

namespace anim {
namespace {

glm::dmat4 to_glm(const aiMatrix4x4& m) {
  glm::dmat4 out(1.0);  // assimp is row-major, glm column-major
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[c][r] = m[r][c];
  return out;
}

// The file's axes and units as one change of basis into glTF's: a rotation (rows: the file's right,
// up and front axes) times a uniform scale to metres. FBX keeps both in the scene's metadata
// (UnitScaleFactor is centimetres per unit); Collada's <unit> and <up_axis> assimp has already put
// into the root node's transform, which `root` is.
struct Basis {
  glm::dmat3 rotation{1.0};
  double scale = 1.0;
};

glm::dvec3 meta_axis(const aiMetadata* meta, const char* axis, const char* sign, int fallback) {
  int index = fallback, s = 1;
  if (meta) {
    meta->Get(axis, index);
    meta->Get(sign, s);
  }
  glm::dvec3 v(0.0);
  v[std::clamp(index, 0, 2)] = s < 0 ? -1.0 : 1.0;
  return v;
}

Result<Basis> file_basis(const aiScene& scene, SceneFormat format) {
  const aiMetadata* meta = scene.mMetaData;
  glm::dmat3 axes(1.0);
  double unit_m = 1.0;
  if (format == SceneFormat::kFbx) {
    const glm::dvec3 right = meta_axis(meta, "CoordAxis", "CoordAxisSign", 0);
    const glm::dvec3 up = meta_axis(meta, "UpAxis", "UpAxisSign", 1);
    const glm::dvec3 front = meta_axis(meta, "FrontAxis", "FrontAxisSign", 2);
    axes = glm::transpose(glm::dmat3(right, up, front));
    double cm = 1.0;
    if (meta && !meta->Get("UnitScaleFactor", cm)) {
      float f = 1.0F;
      if (meta->Get("UnitScaleFactor", f)) cm = f;
    }
    if (!(std::isfinite(cm) && cm > 0))
      return bad_input_error("UnitScaleFactor " + format_number(cm) + " is not positive");
    unit_m = cm * 0.01;
  }
  const glm::dmat4 root = to_glm(scene.mRootNode->mTransformation);
  const glm::dmat3 whole = axes * glm::dmat3(root) * unit_m;
  const double det = glm::determinant(whole);
  if (!(std::isfinite(det) && det > 0))
    return unsupported_error("the file's axis system mirrors (a left-handed basis): not converted");
  Basis basis;
  basis.scale = std::cbrt(det);
  basis.rotation = whole / basis.scale;
  if (glm::length(glm::dvec3(root[3])) > 0)
    return unsupported_error("the scene's root node is translated: not converted");
  return basis;
}

struct Walk {
  const aiScene& scene;
  Basis basis;
  ImportedScene out;
  std::map<std::string, int> by_name;  // first node of each name
  struct MeshNode {
    const aiNode* node;
    int index;
    glm::dmat4 global;  // in the file, below the root
  };
  std::vector<MeshNode> mesh_nodes;
  // FBX pivots: the helper nodes assimp puts above a node (X_$AssimpFbx$_Translation, _RotationPivot,
  // ...), outermost first, then the node itself, each with its local matrix; helper names to the node.
  struct Link {
    std::string name;
    glm::dmat4 local;
  };
  std::map<int, std::vector<Link>> chains;
  std::map<std::string, int> helper_of;
};

inline constexpr std::size_t kMaxPivotHelpers = 32;

bool is_pivot_helper(const std::string& name) { return name.find("_$AssimpFbx$_") != std::string::npos; }

void set_trs(SceneNode& node, const glm::dmat4& local, bool root, const Basis& basis) {
  glm::dvec3 scale(1.0), translation(0.0), skew(0.0);
  glm::dvec4 perspective(0, 0, 0, 1);
  glm::dquat rotation(1, 0, 0, 0);
  if (!glm::decompose(local, scale, rotation, translation, skew, perspective)) {
    translation = glm::dvec3(local[3]);  // a singular matrix (a zero scale): its translation only
    scale = glm::dvec3(1.0);
    rotation = glm::dquat(1, 0, 0, 0);
  }
  node.translation = translation * basis.scale;
  node.rotation = glm::normalize(rotation);
  node.scale = scale;
  if (root) {
    const glm::dquat r = glm::quat_cast(basis.rotation);
    node.translation = basis.rotation * node.translation;
    node.rotation = glm::normalize(r * node.rotation);
  }
}

// The nodes below the root, parent before child, with an explicit stack and bounded counts; pivot
// helpers folded into the node below them (their matrices multiplied into its own).
Result<void> walk_nodes(Walk& walk) {
  struct Item {
    const aiNode* node;
    int parent;
    std::size_t depth;
    glm::dmat4 parent_global;
    std::vector<Walk::Link> helpers;  // above this node, outermost first
  };
  std::vector<Item> stack;
  const aiNode* root = walk.scene.mRootNode;
  for (unsigned i = root->mNumChildren; i-- > 0;) stack.push_back({root->mChildren[i], -1, 1, glm::dmat4(1.0), {}});
  while (!stack.empty()) {
    Item item = std::move(stack.back());
    stack.pop_back();
    if (walk.out.nodes.size() >= kMaxImportJoints)
      return unsupported_error("more than " + std::to_string(kMaxImportJoints) + " nodes");
    if (item.depth > kMaxImportDepth)
      return unsupported_error("nodes nested deeper than " + std::to_string(kMaxImportDepth) + " levels");
    const std::string name = item.node->mName.C_Str();
    const glm::dmat4 local = to_glm(item.node->mTransformation);
    const glm::dmat4 global = item.parent_global * local;
    if (is_pivot_helper(name)) {  // (a helper is no level of the skeleton: the depth stays)
      // assimp makes at most 14 per node; a longer chain is a file naming its own nodes so.
      if (item.helpers.size() >= kMaxPivotHelpers)
        return unsupported_error("more than " + std::to_string(kMaxPivotHelpers) + " pivot helper nodes above '" +
                                 name + "'");
      item.helpers.push_back({name, local});
      for (unsigned i = item.node->mNumChildren; i-- > 0;)
        stack.push_back({item.node->mChildren[i], item.parent, item.depth, global, item.helpers});
      continue;
    }
    const int index = static_cast<int>(walk.out.nodes.size());
    SceneNode node;
    node.name = name;
    node.parent = item.parent;
    glm::dmat4 folded(1.0);
    for (const Walk::Link& link : item.helpers) folded *= link.local;
    set_trs(node, folded * local, item.parent < 0, walk.basis);
    walk.out.nodes.push_back(std::move(node));
    walk.by_name.emplace(name, index);
    if (!item.helpers.empty()) {
      for (const Walk::Link& link : item.helpers) walk.helper_of.emplace(link.name, index);
      item.helpers.push_back({name, local});
      walk.chains.emplace(index, std::move(item.helpers));
    }
    if (item.node->mNumMeshes > 0) walk.mesh_nodes.push_back({item.node, index, global});
    for (unsigned i = item.node->mNumChildren; i-- > 0;)
      stack.push_back({item.node->mChildren[i], index, item.depth + 1, global, {}});
  }
  return {};
}

// The four largest influences of each vertex, normalised; a vertex no bone holds goes to joint 0.
void set_weights(SceneMesh& mesh, const aiMesh& source, std::vector<std::string>& notes) {
  std::vector<std::array<std::pair<float, std::uint16_t>, 4>> best(mesh.vertex_count);
  for (auto& b : best) b.fill({0.0F, 0});
  for (unsigned j = 0; j < source.mNumBones; ++j) {
    const aiBone& bone = *source.mBones[j];
    for (unsigned w = 0; w < bone.mNumWeights; ++w) {
      const aiVertexWeight& vw = bone.mWeights[w];
      if (vw.mVertexId >= mesh.vertex_count || !(vw.mWeight > 0)) continue;
      auto& slots = best[vw.mVertexId];
      auto smallest = std::min_element(slots.begin(), slots.end());
      if (vw.mWeight > smallest->first) *smallest = {vw.mWeight, static_cast<std::uint16_t>(j)};
    }
  }
  std::size_t unweighted = 0;
  mesh.joints.resize(mesh.vertex_count * 4);
  mesh.weights.resize(mesh.vertex_count * 4);
  for (std::size_t v = 0; v < mesh.vertex_count; ++v) {
    auto& slots = best[v];
    std::sort(slots.begin(), slots.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    float sum = 0;
    for (const auto& s : slots) sum += s.first;
    if (!(sum > 0)) {
      ++unweighted;
      slots[0] = {1.0F, 0};
      sum = 1.0F;
    }
    for (int k = 0; k < 4; ++k) {
      mesh.joints[v * 4 + k] = slots[k].first > 0 ? slots[k].second : 0;
      mesh.weights[v * 4 + k] = slots[k].first / sum;
    }
  }
  if (unweighted > 0)
    notes.push_back("mesh '" + mesh.name + "': " + std::to_string(unweighted) +
                    " vertices no bone holds are bound to its first joint");
}

Result<void> set_skin(Walk& walk, SceneMesh& mesh, const aiMesh& source, const glm::dmat4& mesh_to_out) {
  const glm::dmat4 scale = glm::scale(glm::dmat4(1.0), glm::dvec3(walk.basis.scale));
  const glm::dmat4 out_to_mesh = glm::inverse(mesh_to_out);
  for (unsigned j = 0; j < source.mNumBones; ++j) {
    const aiBone& bone = *source.mBones[j];
    const auto found = walk.by_name.find(bone.mName.C_Str());
    if (found == walk.by_name.end())
      return bad_input_error("mesh '" + mesh.name + "': bone '" + std::string(bone.mName.C_Str()) + "' names no node");
    mesh.skin.joints.push_back(found->second);
    mesh.skin.inverse_bind.push_back(scale * to_glm(bone.mOffsetMatrix) * out_to_mesh);
  }
  set_weights(mesh, source, walk.out.notes);
  return {};
}

// Vertices through `to_out` (normals through its inverse transpose), v flipped to glTF's top-left origin.
void set_vertices(SceneMesh& mesh, const aiMesh& source, const glm::dmat4& to_out) {
  const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(to_out)));
  mesh.vertex_count = source.mNumVertices;
  for (unsigned v = 0; v < source.mNumVertices; ++v) {
    const aiVector3D& p = source.mVertices[v];
    const glm::dvec3 q = glm::dvec3(to_out * glm::dvec4(p.x, p.y, p.z, 1.0));
    for (int c = 0; c < 3; ++c) mesh.positions.push_back(static_cast<float>(q[c]));
    if (source.mNormals) {
      const aiVector3D& n = source.mNormals[v];
      glm::dvec3 m = normal_matrix * glm::dvec3(n.x, n.y, n.z);
      m = glm::length(m) > 0 ? glm::normalize(m) : glm::dvec3(0, 1, 0);
      for (int c = 0; c < 3; ++c) mesh.normals.push_back(static_cast<float>(m[c]));
    }
    if (source.mTextureCoords[0]) {
      mesh.uvs.push_back(source.mTextureCoords[0][v].x);
      mesh.uvs.push_back(1.0F - source.mTextureCoords[0][v].y);
    }
  }
  for (unsigned f = 0; f < source.mNumFaces; ++f) {
    const aiFace& face = source.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines (SortByPType keeps them apart)
    for (int k = 0; k < 3; ++k) mesh.indices.push_back(face.mIndices[k]);
  }
}

Result<void> add_meshes(Walk& walk) {
  const glm::dmat4 basis = glm::dmat4(walk.basis.rotation * walk.basis.scale);
  const glm::dmat4 scale = glm::scale(glm::dmat4(1.0), glm::dvec3(walk.basis.scale));
  std::size_t bytes = 0;
  for (const auto& [node, node_index, global] : walk.mesh_nodes) {
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const aiMesh& source = *walk.scene.mMeshes[node->mMeshes[i]];
      if (!(source.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
      bytes += std::size_t{source.mNumVertices} * 64;
      if (bytes > kMaxDecodedBytes)
        return unsupported_error("the meshes hold more than " + std::to_string(kMaxDecodedBytes) +
                                 " bytes of vertex data");
      SceneMesh mesh;
      mesh.name = source.mName.length > 0 ? source.mName.C_Str() : node->mName.C_Str();
      mesh.material = static_cast<int>(source.mMaterialIndex);
      mesh.skinned = source.mNumBones > 0;
      // Skinned: in the output's scene space (drawn at the root); otherwise in its node's space.
      const glm::dmat4 to_out = mesh.skinned ? basis * global : scale;
      set_vertices(mesh, source, to_out);
      if (mesh.skinned) ANIM_TRY(set_skin(walk, mesh, source, to_out));
      const int mesh_index = static_cast<int>(walk.out.meshes.size());
      walk.out.meshes.push_back(std::move(mesh));
      if (walk.out.meshes.back().skinned) continue;
      if (walk.out.nodes[static_cast<std::size_t>(node_index)].mesh < 0) {
        walk.out.nodes[static_cast<std::size_t>(node_index)].mesh = mesh_index;
        continue;
      }
      SceneNode extra;  // a second mesh of one node: a child node of its own
      extra.name = walk.out.meshes.back().name;
      extra.parent = node_index;
      extra.mesh = mesh_index;
      walk.out.nodes.push_back(std::move(extra));
    }
  }
  return {};
}

// PNG or JPEG, told by the bytes when there are any (writers name embedded pictures loosely: Blender
// gives "NAME.fbm", the folder it would unpack into), else by the hint or the path's extension.
std::string mime_of(const aiTexture& texture, const std::string& path) {
  if (texture.mHeight == 0 && texture.mWidth >= 4 && texture.pcData) {
    const auto* b = reinterpret_cast<const unsigned char*>(texture.pcData);
    if (b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') return "image/png";
    if (b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return "image/jpeg";
    return {};
  }
  std::string hint = texture.achFormatHint;
  if (hint.empty()) hint = path.substr(path.find_last_of('.') + 1);
  std::transform(hint.begin(), hint.end(), hint.begin(), [](unsigned char c) { return std::tolower(c); });
  if (hint == "png") return "image/png";
  if (hint == "jpg" || hint == "jpeg") return "image/jpeg";
  return {};
}

// The image of a texture path: embedded (its bytes) or a file inside the asset's folder; -1 with a
// note for anything else.
int add_image(Walk& walk, const std::string& path, std::map<std::string, int>& images) {
  if (const auto found = images.find(path); found != images.end()) return found->second;
  SceneImage image;
  if (const aiTexture* texture = walk.scene.GetEmbeddedTexture(path.c_str())) {
    image.mime_type = mime_of(*texture, path);
    if (texture->mHeight != 0 || image.mime_type.empty()) {
      walk.out.notes.push_back("texture '" + path + "' is embedded as " +
                               (texture->mHeight != 0 ? "raw pixels" : "a picture") +
                               " that is not PNG or JPEG: left out");
      return images[path] = -1;
    }
    const auto* data = reinterpret_cast<const std::uint8_t*>(texture->pcData);
    image.bytes.assign(data, data + texture->mWidth);
  } else {
    std::string relative = path;
    std::replace(relative.begin(), relative.end(), '\\', '/');
    const bool outside = relative.empty() || relative.front() == '/' || relative.find(':') != std::string::npos ||
                         relative == ".." || relative.starts_with("../") || relative.find("/../") != std::string::npos;
    image.mime_type = mime_of(aiTexture(), relative);
    if (outside || image.mime_type.empty()) {
      walk.out.notes.push_back("texture '" + path + "' is " +
                               (outside ? "outside the asset's folder" : "not PNG or JPEG") + ": left out");
      return images[path] = -1;
    }
    image.external_path = relative;
  }
  walk.out.images.push_back(std::move(image));
  return images[path] = static_cast<int>(walk.out.images.size() - 1);
}

void add_materials(Walk& walk) {
  std::map<std::string, int> images;
  for (unsigned m = 0; m < walk.scene.mNumMaterials; ++m) {
    const aiMaterial& source = *walk.scene.mMaterials[m];
    SceneMaterial material;
    material.name = source.GetName().C_Str();
    aiColor4D color(1, 1, 1, 1);
    if (source.Get(AI_MATKEY_BASE_COLOR, color) == AI_SUCCESS ||
        source.Get(AI_MATKEY_COLOR_DIFFUSE, color) == AI_SUCCESS)
      material.base_color = glm::clamp(glm::dvec4(color.r, color.g, color.b, color.a), 0.0, 1.0);
    float opacity = 1.0F;
    if (source.Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS && opacity >= 0 && opacity < 1)
      material.base_color.a = opacity;
    aiString path;
    if (source.GetTexture(aiTextureType_BASE_COLOR, 0, &path) == AI_SUCCESS ||
        source.GetTexture(aiTextureType_DIFFUSE, 0, &path) == AI_SUCCESS)
      material.base_color_image = add_image(walk, path.C_Str(), images);
    walk.out.materials.push_back(std::move(material));
  }
}

// Keys in seconds, strictly increasing (a key at the time of the one before replaces it).
template <typename Key, typename Value>
Result<SceneTrack> make_track(const Key* keys, unsigned count, double ticks_per_s, Value&& value) {
  if (count > kMaxKeysPerTrack)
    return unsupported_error(std::to_string(count) + " keys in one track, more than " +
                             std::to_string(kMaxKeysPerTrack));
  SceneTrack track;
  for (unsigned k = 0; k < count; ++k) {
    const double t = keys[k].mTime / ticks_per_s;
    if (!std::isfinite(t)) return bad_input_error("a key time is not a number");
    const auto values = value(keys[k].mValue);
    const auto time = static_cast<float>(t);
    if (!track.times_s.empty() && !(time > track.times_s.back())) {
      if (time < track.times_s.back()) return bad_input_error("key times go backwards");
      track.values.resize(track.values.size() - values.size());
      track.times_s.pop_back();
    }
    track.times_s.push_back(time);
    track.values.insert(track.values.end(), values.begin(), values.end());
  }
  return track;
}

Result<void> add_channel(Walk& walk, SceneAnimation& animation, const aiNodeAnim& channel, double ticks_per_s) {
  const std::string name = channel.mNodeName.C_Str();
  const auto found = walk.by_name.find(name);
  if (found == walk.by_name.end())
    return bad_input_error("animation '" + animation.name + "' keys '" + name + "', which names no node");
  const int node = found->second;
  const bool root = walk.out.nodes[static_cast<std::size_t>(node)].parent < 0;
  const Basis& b = walk.basis;
  const glm::dquat r = glm::quat_cast(b.rotation);
  const auto position = [&](const aiVector3D& v) {
    glm::dvec3 p = glm::dvec3(v.x, v.y, v.z) * b.scale;
    if (root) p = b.rotation * p;
    return std::array<float, 3>{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
  };
  glm::dquat previous(1, 0, 0, 0);
  const auto rotation = [&](const aiQuaternion& q) {
    glm::dquat g = glm::normalize(glm::dquat(q.w, q.x, q.y, q.z));
    if (root) g = glm::normalize(r * g);
    if (glm::dot(g, previous) < 0) g = -g;
    previous = g;
    return std::array<float, 4>{static_cast<float>(g.x), static_cast<float>(g.y), static_cast<float>(g.z),
                                static_cast<float>(g.w)};
  };
  const auto scale = [](const aiVector3D& v) { return std::array<float, 3>{v.x, v.y, v.z}; };
  using Path = SceneTrack::Path;
  const auto add = [&](Result<SceneTrack> track, Path path) -> Result<void> {
    if (!track) return track.error();
    if (track->times_s.empty()) return {};
    track->node = node;
    track->path = path;
    animation.tracks.push_back(std::move(*track));
    return {};
  };
  ANIM_TRY(add(make_track(channel.mPositionKeys, channel.mNumPositionKeys, ticks_per_s, position), Path::kTranslation));
  ANIM_TRY(add(make_track(channel.mRotationKeys, channel.mNumRotationKeys, ticks_per_s, rotation), Path::kRotation));
  ANIM_TRY(add(make_track(channel.mScalingKeys, channel.mNumScalingKeys, ticks_per_s, scale), Path::kScale));
  return {};
}

// assimp's keys of one kind at `t` ticks: interpolated between the two around it, held past the ends,
// `fallback` when there are none.
template <typename Key, typename Value, typename Mix>
Value sample_keys(const Key* keys, unsigned count, double t, const Value& fallback, Mix&& mix) {
  if (count == 0) return fallback;
  const Key* end = keys + count;
  const Key* after = std::upper_bound(keys, end, t, [](double time, const Key& key) { return time < key.mTime; });
  if (after == keys) return keys[0].mValue;
  if (after == end) return keys[count - 1].mValue;
  const Key& before = *(after - 1);
  const double span = after->mTime - before.mTime;
  return mix(before.mValue, after->mValue, span > 0 ? (t - before.mTime) / span : 0.0);
}

// The node's local matrix at `t` ticks: its pivot chain multiplied out, each link keyed or as it rests.
glm::dmat4 chain_at(const std::vector<Walk::Link>& chain, const std::map<std::string, const aiNodeAnim*>& channels,
                    double t) {
  glm::dmat4 m(1.0);
  for (const Walk::Link& link : chain) {
    const auto found = channels.find(link.name);
    if (found == channels.end()) {
      m *= link.local;
      continue;
    }
    const aiNodeAnim& c = *found->second;
    aiVector3D s0, t0;
    aiQuaternion r0;
    aiMatrix4x4 rest;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) rest[i][j] = static_cast<ai_real>(link.local[j][i]);
    rest.Decompose(s0, r0, t0);
    const auto lerp = [](const aiVector3D& a, const aiVector3D& b, double f) {
      return a + (b - a) * static_cast<ai_real>(f);
    };
    const auto slerp = [](const aiQuaternion& a, const aiQuaternion& b, double f) {
      aiQuaternion out;
      aiQuaternion::Interpolate(out, a, b, static_cast<ai_real>(f));
      return out;
    };
    const aiVector3D p = sample_keys(c.mPositionKeys, c.mNumPositionKeys, t, t0, lerp);
    const aiQuaternion r = sample_keys(c.mRotationKeys, c.mNumRotationKeys, t, r0, slerp);
    const aiVector3D sc = sample_keys(c.mScalingKeys, c.mNumScalingKeys, t, s0, lerp);
    m = m * glm::translate(glm::dmat4(1.0), glm::dvec3(p.x, p.y, p.z)) *
        glm::mat4_cast(glm::normalize(glm::dquat(r.w, r.x, r.y, r.z))) *
        glm::scale(glm::dmat4(1.0), glm::dvec3(sc.x, sc.y, sc.z));
  }
  return m;
}

// A node below pivot helpers, keyed on any link of its chain: the chain multiplied out at the union of
// the links' key times, as translation, rotation and scale keys of the node.
Result<void> add_folded(Walk& walk, SceneAnimation& animation, int node,
                        const std::map<std::string, const aiNodeAnim*>& channels, double ticks_per_s) {
  std::vector<double> ticks;
  for (const auto& [name, c] : channels) {
    for (unsigned k = 0; k < c->mNumPositionKeys; ++k) ticks.push_back(c->mPositionKeys[k].mTime);
    for (unsigned k = 0; k < c->mNumRotationKeys; ++k) ticks.push_back(c->mRotationKeys[k].mTime);
    for (unsigned k = 0; k < c->mNumScalingKeys; ++k) ticks.push_back(c->mScalingKeys[k].mTime);
  }
  std::sort(ticks.begin(), ticks.end());
  ticks.erase(std::unique(ticks.begin(), ticks.end()), ticks.end());
  if (ticks.size() > kMaxKeysPerTrack)
    return unsupported_error(std::to_string(ticks.size()) + " keys in one track, more than " +
                             std::to_string(kMaxKeysPerTrack));
  using Path = SceneTrack::Path;
  SceneTrack tracks[3] = {
      {node, Path::kTranslation, {}, {}}, {node, Path::kRotation, {}, {}}, {node, Path::kScale, {}, {}}};
  const bool root = walk.out.nodes[static_cast<std::size_t>(node)].parent < 0;
  const std::vector<Walk::Link>& chain = walk.chains.at(node);
  glm::dquat previous(1, 0, 0, 0);
  for (const double t : ticks) {
    const double seconds = t / ticks_per_s;
    if (!std::isfinite(seconds)) return bad_input_error("a key time is not a number");
    const auto time = static_cast<float>(seconds);
    if (!tracks[0].times_s.empty() && !(time > tracks[0].times_s.back())) continue;
    SceneNode pose;
    set_trs(pose, chain_at(chain, channels, t), root, walk.basis);
    glm::dquat q = pose.rotation;
    if (glm::dot(q, previous) < 0) q = -q;
    previous = q;
    for (SceneTrack& track : tracks) track.times_s.push_back(time);
    for (int c = 0; c < 3; ++c) tracks[0].values.push_back(static_cast<float>(pose.translation[c]));
    for (const double v : {q.x, q.y, q.z, q.w}) tracks[1].values.push_back(static_cast<float>(v));
    for (int c = 0; c < 3; ++c) tracks[2].values.push_back(static_cast<float>(pose.scale[c]));
  }
  for (SceneTrack& track : tracks)
    if (!track.times_s.empty()) animation.tracks.push_back(std::move(track));
  return {};
}

Result<void> add_animations(Walk& walk) {
  std::size_t total = 0;
  for (unsigned a = 0; a < walk.scene.mNumAnimations; ++a) {
    const aiAnimation& source = *walk.scene.mAnimations[a];
    SceneAnimation animation;
    animation.name = source.mName.C_Str();
    // assimp's FBX reader names a stack "AnimStack::NAME" in some versions.
    if (animation.name.starts_with("AnimStack::")) animation.name.erase(0, 11);
    const double ticks_per_s = source.mTicksPerSecond > 0 ? source.mTicksPerSecond : 25.0;
    // A node below pivot helpers: assimp keys its whole local transform in a channel of its own name
    // (pre- and post-rotations only), or keys the helpers (X_$AssimpFbx$_Translation, ...) when the
    // chain has pivots or offsets; the latter are multiplied out here, with the node's own channel (if
    // any) as the chain's last link.
    std::map<int, std::map<std::string, const aiNodeAnim*>> chained;
    for (unsigned c = 0; c < source.mNumChannels; ++c)
      if (const auto helper = walk.helper_of.find(source.mChannels[c]->mNodeName.C_Str());
          helper != walk.helper_of.end())
        chained[helper->second];
    for (unsigned c = 0; c < source.mNumChannels; ++c) {
      const aiNodeAnim& channel = *source.mChannels[c];
      total += std::size_t{channel.mNumPositionKeys} + channel.mNumRotationKeys + channel.mNumScalingKeys;
      if (total > kMaxTotalKeys)
        return unsupported_error("more than " + std::to_string(kMaxTotalKeys) + " keys in all");
      const std::string name = channel.mNodeName.C_Str();
      const auto helper = walk.helper_of.find(name);
      const auto own = walk.by_name.find(name);
      if (helper != walk.helper_of.end())
        chained[helper->second].emplace(name, &channel);
      else if (own != walk.by_name.end() && chained.count(own->second) > 0)
        chained[own->second].emplace(name, &channel);
      else
        ANIM_TRY(add_channel(walk, animation, channel, ticks_per_s));
    }
    for (const auto& [node, channels] : chained) ANIM_TRY(add_folded(walk, animation, node, channels, ticks_per_s));
    if (source.mNumMorphMeshChannels > 0 || source.mNumMeshChannels > 0)
      walk.out.notes.push_back("animation '" + animation.name + "': morph and mesh channels are left out");
    walk.out.animations.push_back(std::move(animation));
  }
  return {};
}

Result<ImportedScene> convert(const aiScene& scene, SceneFormat format) {
  ANIM_TRY_ASSIGN(const Basis basis, file_basis(scene, format));
  Walk walk{scene, basis, {}, {}, {}, {}, {}};
  ANIM_TRY(walk_nodes(walk));
  ANIM_TRY(add_meshes(walk));
  add_materials(walk);
  ANIM_TRY(add_animations(walk));
  for (SceneMesh& mesh : walk.out.meshes)
    if (mesh.material >= static_cast<int>(walk.out.materials.size())) mesh.material = -1;
  if (walk.out.meshes.empty() && walk.out.animations.empty())
    return bad_input_error("no skeleton and no mesh: the file has no mesh and no animation");
  return std::move(walk.out);
}

}  // namespace

Result<ImportedScene> read_assimp_scene(std::span<const std::uint8_t> bytes, SceneFormat format) {
  try {
    Assimp::Importer importer;
    // Pivots, pre- and post-rotations kept as assimp's helper nodes ($AssimpFbx$_Translation, ...),
    // which walk_nodes and add_folded multiply into their node: assimp 5.2.5's own folding
    // (PRESERVE_PIVOTS false) still names the helpers in the animation of a keyed node.
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, true);
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                           aiProcess_GenSmoothNormals | aiProcess_ValidateDataStructure;
    const aiScene* scene =
        importer.ReadFileFromMemory(bytes.data(), bytes.size(), flags, format == SceneFormat::kFbx ? "fbx" : "dae");
    if (!scene || !scene->mRootNode) return bad_input_error(std::string("assimp: ") + importer.GetErrorString());
    // (AI_SCENE_FLAGS_INCOMPLETE is set for a scene without meshes: an animation-only take, read.)
    return convert(*scene, format);
  } catch (const std::exception& e) {
    return bad_input_error(std::string("assimp: ") + e.what());
  }
}

}  // namespace anim
