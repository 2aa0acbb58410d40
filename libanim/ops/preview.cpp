// The preview op: choose the instants, read every mesh and skin once, pose and skin each instant with
// libanim's own sampling, FK and skinning, frame one camera on all of them, rasterise and encode.
#include "libanim/ops/preview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include "libanim/core/limits.h"
#include "libanim/gltf/accessor.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/scene_pose.h"
#include "libanim/gltf/skinned_primitive.h"
#include "libanim/gltf/uri.h"
#include "libanim/ops/common.h"
#include "libanim/render/font.h"
#include "libanim/render/image_decode.h"
#include "libanim/render/png.h"
#include "libanim/render/raster.h"
#include "libanim/render/texture.h"
#include "libanim/skin/skin.h"
#include "libanim/track/frame_grid.h"

namespace anim {
namespace {

using render::Image;
using render::OrthoCamera;
using render::Rect;
using render::Rgba;
using render::ScreenBounds;

constexpr Rgba kBackground{244, 244, 240, 255};
constexpr Rgba kCellBorder{200, 200, 196, 255};
constexpr Rgba kGrid{212, 212, 206, 255};
constexpr Rgba kMeshColour{150, 172, 204, 255};
constexpr Rgba kBoneColour{235, 120, 30, 255};
constexpr Rgba kJointColour{180, 40, 40, 255};
constexpr Rgba kRootColour{30, 140, 50, 255};
constexpr Rgba kEndColour{40, 80, 220, 255};
constexpr Rgba kLabelColour{40, 40, 40, 255};
constexpr Rgba kTransparent{0, 0, 0, 0};
constexpr float kMarginFraction = 0.06f;  // of the cell's smaller side, kept free on every edge
constexpr int kGridLines = 8;             // about this many lines across the ground's larger side
constexpr float kStripSpacing = 0.5f;     // strip poses at least this fraction of a pose's width apart

std::string number_text(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// One mesh primitive to draw: its bind-space positions, triangles and, when skinned, influences.
struct DrawPrimitive {
  std::vector<float> positions;
  std::vector<std::vector<float>> targets;
  std::vector<std::uint32_t> triangles;  // 3 vertex indices each
  Influences influences;
  // Per triangle, linear: the base colour factor times the vertices' mean COLOR_0 (empty: kMeshColour
  // untextured, white under a texture).
  std::vector<glm::vec3> tints;
  std::vector<Rgba> colours;   // the tints in sRGB, drawn where there is no texture
  int texture = -1;            // the base-colour texture (SceneParts::textures), -1: none drawn
  std::vector<glm::vec2> uvs;  // with a texture: each vertex's texture coordinates (transform applied)
};

struct DrawMesh {
  int node = -1, mesh = -1, skin = -1;
  std::vector<DrawPrimitive> primitives;
};

Result<void> check_options(const PreviewOptions& o) {
  auto in_range = [](int v) { return v >= kMinPreviewCellPixels && v <= kMaxPreviewCellPixels; };
  if (!in_range(o.width) || !in_range(o.height))
    return usage_error("`size` must be WxH with each side in " + std::to_string(kMinPreviewCellPixels) + ".." +
                       std::to_string(kMaxPreviewCellPixels) + " pixels, not " + std::to_string(o.width) + "x" +
                       std::to_string(o.height));
  if (o.frames && !o.times_s.empty()) return usage_error("`frames` and `times_s` cannot be combined");
  if ((o.from_s || o.to_s) && !o.times_s.empty())
    return usage_error(std::string(o.from_s ? "`from_s`" : "`to_s`") + " and `times_s` cannot be combined");
  if (o.frames && (*o.frames < 1 || *o.frames > kMaxPreviewFrames))
    return usage_error("`frames` must be in 1.." + std::to_string(kMaxPreviewFrames) + ", not " +
                       std::to_string(*o.frames));
  if (o.times_s.size() > static_cast<std::size_t>(kMaxPreviewFrames))
    return usage_error("`times_s` lists " + std::to_string(o.times_s.size()) + " instants, more than " +
                       std::to_string(kMaxPreviewFrames));
  for (const double t : o.times_s)
    if (!std::isfinite(t) || std::fabs(t) > 1e9)
      return usage_error("`times_s` must be finite numbers of seconds, not " + number_text(t));
  if (!(o.fps >= 0.1 && o.fps <= 100)) return usage_error("`fps` must be in 0.1..100, not " + number_text(o.fps));
  if (o.columns < 1 || o.columns > kMaxPreviewFrames)
    return usage_error("`columns` must be in 1.." + std::to_string(kMaxPreviewFrames) + ", not " +
                       std::to_string(o.columns));
  if (o.view_direction) {
    const glm::vec3 d = *o.view_direction;
    if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z) || !(glm::length(d) > 1e-6f))
      return usage_error("`view_direction` must be a non-zero direction X,Y,Z");
  }
  return {};
}

// The instants to draw, and the clip they sample (none: the rest pose).
struct Instants {
  int animation = -1;
  std::optional<Clip> clip;
  std::vector<double> times_s;  // empty: the rest pose, drawn once
};

Result<Instants> choose_instants(const Document& doc, const PreviewOptions& o, std::vector<Warning>& warnings) {
  Instants in;
  if (o.animation.empty() && count_of(doc.json, "animations") == 0) {
    if (!o.times_s.empty()) return usage_error("`times_s` needs an animation, and the file has none");
    if (o.from_s || o.to_s)
      return usage_error(std::string(o.from_s ? "`from_s`" : "`to_s`") + " needs an animation, and the file has none");
    return in;
  }
  ANIM_TRY_ASSIGN(in.animation, resolve_animation(doc, o.animation, "`animation`"));
  ANIM_TRY_ASSIGN(Clip clip, read_clip(doc, in.animation));
  double start = clip.start_s(), end = clip.end_s();
  if (o.from_s || o.to_s) {
    ANIM_TRY_ASSIGN(const auto span, clip_span(clip, o.from_s, o.to_s, pointer_to("animations", in.animation)));
    std::tie(start, end) = span;
  }
  in.clip = std::move(clip);
  if (!o.times_s.empty()) {
    for (const double t : o.times_s) {
      if (t < start || t > end)
        warnings.push_back({"the instant " + number_text(t) + " s is outside the animation (" + number_text(start) +
                                " to " + number_text(end) + " s): drawn at its nearest end",
                            pointer_to("animations", in.animation),
                            {}});
      in.times_s.push_back(std::clamp(t, start, end));
    }
    return in;
  }
  if (o.layout == PreviewLayout::kAnimated && !o.frames) {
    const std::vector<double> grid = frame_times(start, end, o.fps);
    if (grid.size() > static_cast<std::size_t>(kMaxPreviewFrames))
      return usage_error("`fps` " + number_text(o.fps) + " over " + number_text(end - start) + " s makes " +
                         std::to_string(grid.size()) + " frames, more than " + std::to_string(kMaxPreviewFrames) +
                         ": lower `fps`, draw a shorter `from_s`/`to_s` span or give `frames`");
    in.times_s = grid;
    return in;
  }
  const int n = o.frames.value_or(kDefaultPreviewFrames);
  for (int i = 0; i < n; ++i)
    in.times_s.push_back(n == 1 ? start : start + (end - start) * static_cast<double>(i) / (n - 1));
  return in;
}

// The joints drawn, of the selected nodes: every skin's joints; without skins, the nodes whose mesh
// is drawn and their ancestors (an empty node, a light or a camera draws nothing, so it is no joint);
// every node when no mesh is. Each has the nearest drawn ancestor as its parent (-1: a root).
// A root marker is a root whose joints down to the first that branches have one child each (Fox's
// _rootJoint and b_Root_00 on the ground under b_Hip_01): beside a mesh it is drawn as its square
// alone, without the long bones down to it from the hips or the dots between.
struct JointSet {
  std::vector<int> nodes;
  std::vector<int> parent;  // index into nodes
  std::vector<bool> is_end;
  std::vector<bool> marker_bone;  // the bone from this joint's parent is part of a root marker
  std::vector<bool> marker_dot;   // a joint inside a root marker (between its root and the branching joint)
};

void find_root_markers(JointSet& set) {
  std::vector<std::vector<int>> children(set.nodes.size());
  for (std::size_t i = 0; i < set.nodes.size(); ++i)
    if (set.parent[i] >= 0) children[set.parent[i]].push_back(static_cast<int>(i));
  set.marker_bone.assign(set.nodes.size(), false);
  set.marker_dot.assign(set.nodes.size(), false);
  for (std::size_t root = 0; root < set.nodes.size(); ++root) {
    if (set.parent[root] >= 0) continue;
    std::vector<int> chain;
    for (int j = static_cast<int>(root); children[j].size() == 1;) chain.push_back(j = children[j].front());
    if (chain.empty() || children[chain.back()].size() < 2) continue;  // a plain chain: a tail, an arm
    for (std::size_t k = 0; k < chain.size(); ++k) {
      set.marker_bone[chain[k]] = true;
      set.marker_dot[chain[k]] = k + 1 < chain.size();
    }
  }
}

JointSet joint_set(const NodeTree& tree, const std::map<int, SkinBinding>& skins, const std::vector<bool>& selected,
                   const std::vector<bool>& mesh_drawn) {
  std::set<int> chosen;
  for (const auto& [index, binding] : skins)
    for (const int j : binding.joints)
      if (selected[j]) chosen.insert(j);
  if (skins.empty())
    for (std::size_t n = 0; n < tree.parents.size(); ++n)
      if (mesh_drawn[n])
        // read_node_tree refused cycles, so this walk ends.
        for (int a = static_cast<int>(n); a >= 0 && selected[a] && chosen.insert(a).second;) a = tree.parents[a];
  if (skins.empty() && std::find(mesh_drawn.begin(), mesh_drawn.end(), true) == mesh_drawn.end())
    for (std::size_t n = 0; n < tree.parents.size(); ++n)
      if (selected[n]) chosen.insert(static_cast<int>(n));
  JointSet set;
  set.nodes.assign(chosen.begin(), chosen.end());
  std::map<int, int> index_of;
  for (std::size_t i = 0; i < set.nodes.size(); ++i) index_of[set.nodes[i]] = static_cast<int>(i);
  set.parent.assign(set.nodes.size(), -1);
  set.is_end.assign(set.nodes.size(), true);
  for (std::size_t i = 0; i < set.nodes.size(); ++i) {
    for (int p = tree.parents[set.nodes[i]]; p >= 0; p = tree.parents[p])
      if (auto it = index_of.find(p); it != index_of.end()) {
        set.parent[i] = it->second;
        set.is_end[it->second] = false;
        break;
      }
  }
  find_root_markers(set);
  return set;
}

Result<std::vector<std::uint32_t>> triangles_of(const Document& doc, const Json& prim, const SkinnedPrimitive& data,
                                                const std::string& where) {
  std::vector<std::uint32_t> indices;
  if (data.draco) {
    indices = data.decoded.indices;
  } else if (prim.contains("indices")) {
    ANIM_TRY_ASSIGN(const int accessor, accessor_reference(doc, prim["indices"], {"SCALAR"}, "indices", where));
    ANIM_TRY_ASSIGN(indices, read_accessor_uints(doc, accessor));
  } else {
    indices.resize(data.vertex_count);
    for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<std::uint32_t>(i);
  }
  indices.resize(indices.size() / 3 * 3);
  for (const std::uint32_t i : indices)
    if (i >= data.vertex_count)
      return bad_input_error("an index names vertex " + std::to_string(i) + " of " + std::to_string(data.vertex_count),
                             where + "/indices");
  return indices;
}

// Each triangle's base colour in linear RGB: the material's baseColorFactor times the mean of its
// three vertices' COLOR_0 (flat, as the shading). Empty when the primitive has neither (kMeshColour,
// or the texture alone). Draco primitives take the factor only.
Result<std::vector<glm::vec3>> triangle_tints(const Document& doc, const Json& prim, const SkinnedPrimitive& data,
                                              const std::vector<std::uint32_t>& triangles, const std::string& where) {
  std::optional<glm::vec3> factor;
  if (prim.contains("material") && prim["material"].is_number_unsigned() &&
      prim["material"].get<std::size_t>() < count_of(doc.json, "materials")) {
    const Json& material = doc.json["materials"][prim["material"].get<std::size_t>()];
    const Json* pbr = material.contains("pbrMetallicRoughness") ? &material["pbrMetallicRoughness"] : nullptr;
    if (pbr && pbr->contains("baseColorFactor") && (*pbr)["baseColorFactor"].is_array() &&
        (*pbr)["baseColorFactor"].size() >= 3) {
      glm::vec3 f;
      for (int c = 0; c < 3; ++c) {
        const Json& v = (*pbr)["baseColorFactor"][c];
        f[c] = v.is_number() ? v.get<float>() : 1.0f;
      }
      factor = f;
    }
  }
  std::vector<float> rgb;
  int components = 0;
  const Json* attributes = prim.contains("attributes") ? &prim["attributes"] : nullptr;
  if (!data.draco && attributes && attributes->contains("COLOR_0")) {
    ANIM_TRY_ASSIGN(const int accessor,
                    accessor_reference(doc, (*attributes)["COLOR_0"], {"VEC3", "VEC4"}, "COLOR_0", where));
    ANIM_TRY_ASSIGN(rgb, read_accessor_floats(doc, accessor));
    components = doc.json["accessors"][accessor]["type"] == "VEC3" ? 3 : 4;
    if (rgb.size() != data.vertex_count * static_cast<std::size_t>(components))
      return bad_input_error("COLOR_0 has " + std::to_string(rgb.size() / components) + " colours for " +
                                 std::to_string(data.vertex_count) + " vertices",
                             where + "/attributes/COLOR_0");
  }
  std::vector<glm::vec3> out;
  if (!factor && rgb.empty()) return out;
  const glm::vec3 f = factor.value_or(glm::vec3(1.0f));
  for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
    glm::vec3 c = f;
    if (!rgb.empty()) {
      glm::vec3 mean(0.0f);
      for (int k = 0; k < 3; ++k)
        for (int ch = 0; ch < 3; ++ch) mean[ch] += rgb[triangles[t + k] * components + ch] / 3.0f;
      c *= mean;
    }
    out.push_back(c);
  }
  return out;
}

// The textures drawn, each image decoded once per sampler; an image that cannot be drawn is said once
// (a warning, or a note for -v) and remembered as -1.
struct TextureCache {
  std::vector<render::Texture> textures;
  std::map<std::pair<int, int>, int> index;  // (image, sampler) -> textures index, -1: not drawn
  std::size_t pixels = 0;                    // decoded so far, at most kMaxTextureTotalPixels
};

int integer_or(const Json& object, const char* key, int fallback) {
  const auto it = object.find(key);
  return it != object.end() && it->is_number_integer() ? it->get<int>() : fallback;
}

// glTF's sampler `index` (-1: none, the defaults: repeat, linear, mipmaps).
render::TextureSampler sampler_of(const Document& doc, int index) {
  using render::TextureFilter;
  using render::TextureWrap;
  render::TextureSampler s;
  if (index < 0) return s;
  const Json& j = doc.json["samplers"][index];
  auto wrap = [&](const char* key) {
    const int v = integer_or(j, key, 10497);
    return v == 33071 ? TextureWrap::kClampToEdge : v == 33648 ? TextureWrap::kMirroredRepeat : TextureWrap::kRepeat;
  };
  s.wrap_s = wrap("wrapS");
  s.wrap_t = wrap("wrapT");
  s.mag = integer_or(j, "magFilter", 9729) == 9728 ? TextureFilter::kNearest : TextureFilter::kLinear;
  const int min = integer_or(j, "minFilter", 9987);
  s.min = min == 9728 || min == 9984 || min == 9986 ? TextureFilter::kNearest : TextureFilter::kLinear;
  s.mipmaps = min != 9728 && min != 9729;
  return s;
}

// Texture `index` decoded (its textures index in the cache), or -1 when it is not drawn: no PNG or
// JPEG source, a remote image, a KTX2 or WebP image (notes), a damaged or oversized one (warnings).
int texture_of(const Document& doc, int index, TextureCache& cache, PreviewReport& report) {
  const Json& texture = doc.json["textures"][index];
  if (!texture.contains("source")) {
    report.notes.push_back(pointer_to("textures", index) +
                           " has no PNG or JPEG source (KTX2 or WebP only): its primitives are drawn in their factor "
                           "colour");
    return -1;
  }
  const int image = texture["source"].get<int>(), sampler = integer_or(texture, "sampler", -1);
  const auto [slot, added] = cache.index.emplace(std::pair(image, sampler), -1);
  if (!added) return slot->second;
  const std::string where = pointer_to("images", image);
  const std::span<const std::uint8_t> bytes = image_data(doc, static_cast<std::size_t>(image));
  const Json& json = doc.json["images"][image];
  const std::string mime = image_mime(bytes, json.contains("uri") ? json["uri"].get<std::string>() : std::string());
  if (bytes.empty() || mime == "image/ktx2" || mime == "image/webp") {
    report.notes.push_back(where + (bytes.empty() ? " is not read (a remote URL)" : " is " + mime + ", not decoded") +
                           ": its primitives are drawn in their factor colour");
    return -1;
  }
  auto decoded = render::decode_image(bytes, render::texture_bounds());
  if (decoded && static_cast<std::size_t>(decoded->width) * decoded->height > kMaxTextureTotalPixels - cache.pixels)
    decoded = unsupported_error("the preview's textures would pass " + std::to_string(kMaxTextureTotalPixels) +
                                " pixels in all");
  if (!decoded) {
    report.warnings.push_back(
        {"the texture image is not drawn (" + decoded.error().message + "): its primitives take their factor colour",
         where,
         {}});
    return -1;
  }
  cache.pixels += static_cast<std::size_t>(decoded->width) * decoded->height;
  cache.textures.push_back(render::make_texture(std::move(*decoded), sampler_of(doc, sampler)));
  slot->second = static_cast<int>(cache.textures.size() - 1);
  return slot->second;
}

// KHR_texture_transform of a texture info: uv' = offset + rotation(scale * uv), as the extension
// defines it (rotation counter-clockwise in uv space), and the texCoord it may override.
struct UvTransform {
  glm::vec2 offset{0}, scale{1};
  float rotation = 0;
  int tex_coord = 0;
  glm::vec2 operator()(glm::vec2 uv) const {
    const glm::vec2 s = scale * uv;
    const float c = std::cos(rotation), n = std::sin(rotation);
    return offset + glm::vec2(c * s.x + n * s.y, -n * s.x + c * s.y);
  }
};

UvTransform uv_transform(const Json& info) {
  UvTransform t;
  t.tex_coord = integer_or(info, "texCoord", 0);
  if (!info.contains("extensions") || !info["extensions"].contains("KHR_texture_transform")) return t;
  const Json& x = info["extensions"]["KHR_texture_transform"];
  // Numbers past 1e6 are clamped there (a float cannot hold every double; the texture repeats long
  // before).
  auto number = [](const Json& v) { return static_cast<float>(std::clamp(v.get<double>(), -1e6, 1e6)); };
  auto pair_at = [&](const char* key, glm::vec2& v) {
    if (x.contains(key) && x[key].is_array() && x[key].size() == 2 && x[key][0].is_number() && x[key][1].is_number())
      v = {number(x[key][0]), number(x[key][1])};
  };
  pair_at("offset", t.offset);
  pair_at("scale", t.scale);
  if (x.contains("rotation") && x["rotation"].is_number()) t.rotation = number(x["rotation"]);
  t.tex_coord = integer_or(x, "texCoord", t.tex_coord);
  return t;
}

// The base-colour texture a primitive draws with, and its vertices' texture coordinates.
struct PrimitiveTexture {
  int texture = -1;  // in TextureCache::textures; -1: none drawn
  std::vector<glm::vec2> uvs;
};

Result<PrimitiveTexture> primitive_texture(const Document& doc, const Json& prim, const SkinnedPrimitive& data,
                                           const std::string& where, TextureCache& cache, PreviewReport& report) {
  PrimitiveTexture out;
  if (!prim.contains("material") || !prim["material"].is_number_unsigned() ||
      prim["material"].get<std::size_t>() >= count_of(doc.json, "materials"))
    return out;
  const Json& material = doc.json["materials"][prim["material"].get<std::size_t>()];
  if (!material.contains("pbrMetallicRoughness") || !material["pbrMetallicRoughness"].contains("baseColorTexture"))
    return out;
  const Json& info = material["pbrMetallicRoughness"]["baseColorTexture"];
  const int texture = texture_of(doc, info["index"].get<int>(), cache, report);
  if (texture < 0) return out;
  const UvTransform transform = uv_transform(info);
  const std::string semantic = "TEXCOORD_" + std::to_string(transform.tex_coord);
  const Json& attributes = prim.contains("attributes") ? prim["attributes"] : Json::object();
  if (transform.tex_coord < 0 || !attributes.contains(semantic)) {
    report.warnings.push_back({"its base-colour texture reads " + semantic +
                                   ", which the primitive does not have: drawn in its factor colour",
                               where + "/attributes",
                               {}});
    return out;
  }
  std::vector<float> uv;
  if (data.draco) {
    // Draco's decoded attribute: floats are used as they are; quantised integers are not drawn.
    const auto decoded = std::find_if(data.decoded.attributes.begin(), data.decoded.attributes.end(),
                                      [&](const DecodedAttribute& a) { return a.semantic == semantic; });
    if (decoded == data.decoded.attributes.end() || decoded->component_type != kComponentFloat ||
        decoded->components != 2 || decoded->bytes.size() != data.vertex_count * 8) {
      report.notes.push_back("the base-colour texture of the Draco primitive " + where + " is not drawn (its " +
                             semantic + " is not 2 floats a vertex): it takes its factor colour");
      return out;
    }
    uv.resize(data.vertex_count * 2);
    std::memcpy(uv.data(), decoded->bytes.data(), decoded->bytes.size());
  } else {
    ANIM_TRY_ASSIGN(const int accessor, accessor_reference(doc, attributes[semantic], {"VEC2"}, semantic, where));
    ANIM_TRY_ASSIGN(uv, read_accessor_floats(doc, accessor));
  }
  if (uv.size() != data.vertex_count * 2)
    return bad_input_error(semantic + " has " + std::to_string(uv.size() / 2) + " coordinates for " +
                               std::to_string(data.vertex_count) + " vertices",
                           where + "/attributes/" + semantic);
  out.uvs.reserve(data.vertex_count);
  for (std::size_t v = 0; v < data.vertex_count; ++v) out.uvs.push_back(transform({uv[2 * v], uv[2 * v + 1]}));
  out.texture = texture;
  return out;
}

// Every mesh node's primitives, read once per node (triangles only).
Result<std::vector<DrawMesh>> read_meshes(const Document& doc, const std::map<int, SkinBinding>& skins,
                                          const std::vector<bool>& selected, TextureCache& textures,
                                          PreviewReport& report) {
  std::vector<DrawMesh> meshes;
  const Json& nodes = doc.json.contains("nodes") ? doc.json["nodes"] : Json::array();
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    if (!nodes[n].contains("mesh") || !selected[n]) continue;
    DrawMesh m;
    m.node = static_cast<int>(n);
    m.mesh = nodes[n]["mesh"].get<int>();
    m.skin = nodes[n].contains("skin") ? nodes[n]["skin"].get<int>() : -1;
    const Json& mesh = doc.json["meshes"][m.mesh];
    if (!mesh.contains("primitives") || !mesh["primitives"].is_array())
      return bad_input_error("a mesh needs 'primitives'", pointer_to("meshes", m.mesh));
    const Json& prims = mesh["primitives"];
    for (std::size_t p = 0; p < prims.size(); ++p) {
      const std::string where = primitive_pointer(m.mesh, p);
      if (!prims[p].is_object()) return bad_input_error("a primitive must be an object", where);
      const Json* mode = prims[p].contains("mode") ? &prims[p]["mode"] : nullptr;
      if (mode && !mode->is_number_integer()) return bad_input_error("'mode' must be an integer", where + "/mode");
      if (mode && mode->get<std::int64_t>() != 4) {
        report.warnings.push_back({"only triangle primitives are drawn: this one is skipped", where, {}});
        continue;
      }
      ANIM_TRY_ASSIGN(
          SkinnedPrimitive data,
          read_skinned_primitive(doc, m.mesh, p, m.skin >= 0 ? PrimitiveUse::kSkinned : PrimitiveUse::kMorphOnly));
      DrawPrimitive d;
      ANIM_TRY_ASSIGN(d.triangles, triangles_of(doc, prims[p], data, where));
      ANIM_TRY_ASSIGN(d.tints, triangle_tints(doc, prims[p], data, d.triangles, where));
      ANIM_TRY_ASSIGN(PrimitiveTexture texture, primitive_texture(doc, prims[p], data, where, textures, report));
      d.texture = texture.texture;
      d.uvs = std::move(texture.uvs);
      for (const glm::vec3& c : d.tints)
        d.colours.push_back({render::srgb_byte(c.r), render::srgb_byte(c.g), render::srgb_byte(c.b), 255});
      if (m.skin >= 0) {
        ANIM_TRY_ASSIGN(SkinInfluences read,
                        read_influences(data, skins.at(m.skin).joints.size(), where, pointer_to("skins", m.skin)));
        d.influences = std::move(read.influences);
      }
      d.positions = std::move(data.positions);
      d.targets = std::move(data.target_positions);
      m.primitives.push_back(std::move(d));
    }
    meshes.push_back(std::move(m));
  }
  return meshes;
}

// One pose, in world space.
struct PosedFrame {
  std::vector<glm::vec3> nodes;                         // every node's origin
  std::vector<glm::vec3> joints;                        // per JointSet entry
  std::vector<std::vector<std::vector<float>>> meshes;  // [mesh][primitive] positions, 3 floats a vertex
};

Result<PosedFrame> pose_frame(const Document& doc, const ScenePose& posed, const std::vector<DrawMesh>& meshes,
                              const std::map<int, SkinBinding>& skins, bool with_meshes) {
  PosedFrame f;
  for (const glm::mat4& w : posed.world) f.nodes.emplace_back(w[3]);
  if (!with_meshes) return f;
  for (const DrawMesh& m : meshes) {
    SkinPalette palette;
    if (m.skin >= 0) {
      // Joint matrices without the mesh node's inverse: the skinned vertices come out in world space.
      const SkinBinding& skin = skins.at(m.skin);
      std::vector<glm::mat4> globals(skin.joints.size()), matrices(skin.joints.size());
      for (std::size_t k = 0; k < skin.joints.size(); ++k) globals[k] = posed.world[skin.joints[k]];
      joint_matrices(glm::mat4(1.0f), globals, skin.inverse_binds, matrices);
      palette = SkinPalette(matrices, SkinMethod::kLinear);
    }
    auto& out = f.meshes.emplace_back();
    for (const DrawPrimitive& p : m.primitives) {
      std::vector<float> base = p.positions;
      if (!p.targets.empty()) {
        ANIM_TRY_ASSIGN(const std::vector<float> w,
                        morph_weights_at(doc, posed.pose, m.node, m.mesh, p.targets.size()));
        const std::vector<std::span<const float>> spans(p.targets.begin(), p.targets.end());
        apply_morph_targets(base, spans, w);
      }
      std::vector<float>& world = out.emplace_back(base.size());
      if (m.skin >= 0) {
        skin_vertices(SkinInput{base, {}, {}, &p.influences}, palette, SkinOutput{world, {}, {}}, 0, base.size() / 3);
      } else {
        const glm::mat4& g = posed.world[m.node];
        for (std::size_t v = 0; v + 2 < base.size(); v += 3) {
          const glm::vec3 w = glm::vec3(g * glm::vec4(base[v], base[v + 1], base[v + 2], 1.0f));
          world[v] = w.x;
          world[v + 1] = w.y;
          world[v + 2] = w.z;
        }
      }
    }
  }
  return f;
}

using Ground = PreviewGround;

float nice_step(float extent) {
  const float raw = extent / kGridLines;
  if (!(raw > 0)) return 1;
  const float decade = std::pow(10.0f, std::floor(std::log10(raw)));
  for (const float m : {1.0f, 2.0f, 5.0f})
    if (raw <= m * decade) return m * decade;
  return 10 * decade;
}

// What is drawn counts for the framing and the ground: the meshes' vertices, and the joints when the
// skeleton is drawn (or when there is no mesh to frame).
template <typename Fn>
void for_each_point(const PosedFrame& f, bool with_joints, Fn&& fn) {
  bool any_vertex = false;
  for (const auto& mesh : f.meshes)
    for (const auto& prim : mesh) {
      for (std::size_t v = 0; v + 2 < prim.size(); v += 3) fn(glm::vec3(prim[v], prim[v + 1], prim[v + 2]));
      any_vertex = any_vertex || prim.size() >= 3;
    }
  if (with_joints || !any_vertex)
    for (const glm::vec3& j : f.joints) fn(j);
}

// The ground: a grid at the lowest point's height under everything drawn (clipped to the cell: it
// takes no part in the framing, so the subject fills the cell).
Ground ground_under(const std::vector<PosedFrame>& frames) {
  Ground g;
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const PosedFrame& f : frames)
    for_each_point(f, true, [&](const glm::vec3& p) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return;
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    });
  if (!(lo.x <= hi.x)) return g;
  const float extent = std::max({hi.x - lo.x, hi.z - lo.z, hi.y - lo.y, 1e-3f});
  g.step = nice_step(extent * 1.2f);
  g.y = lo.y;
  g.x0 = std::floor(lo.x / g.step) * g.step;
  g.x1 = std::ceil(hi.x / g.step) * g.step;
  g.z0 = std::floor(lo.z / g.step) * g.step;
  g.z1 = std::ceil(hi.z / g.step) * g.step;
  g.present = true;
  return g;
}

ScreenBounds bounds_of(const render::ViewBasis& basis, const PosedFrame& f, bool with_joints) {
  ScreenBounds b;
  for_each_point(f, with_joints, [&](const glm::vec3& p) {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) b.add(basis, p);
  });
  return b;
}

// Projection into the image: the cell's camera, then the cell's corner and the strip offset.
struct Placement {
  const OrthoCamera* camera = nullptr;
  glm::vec2 offset{0, 0};  // pixels
  glm::vec3 operator()(const glm::vec3& p) const { return camera->project(p) + glm::vec3(offset, 0); }
};

void draw_ground(Image& image, const Rect& cell, const Ground& g, const Placement& place, float width_px) {
  if (!g.present) return;
  const int nx = static_cast<int>(std::lround((g.x1 - g.x0) / g.step));
  const int nz = static_cast<int>(std::lround((g.z1 - g.z0) / g.step));
  for (int i = 0; i <= nx && i <= 4 * kGridLines; ++i) {
    const float x = g.x0 + static_cast<float>(i) * g.step;
    render::draw_line(image, cell, glm::vec2(place({x, g.y, g.z0})), glm::vec2(place({x, g.y, g.z1})), width_px, kGrid);
  }
  for (int i = 0; i <= nz && i <= 4 * kGridLines; ++i) {
    const float z = g.z0 + static_cast<float>(i) * g.step;
    render::draw_line(image, cell, glm::vec2(place({g.x0, g.y, z})), glm::vec2(place({g.x1, g.y, z})), width_px, kGrid);
  }
}

// The pixel and texel areas of a triangle decide which mip level it reads.
float triangle_area(glm::vec2 a, glm::vec2 b, glm::vec2 c) {
  return 0.5f * std::fabs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

void draw_meshes(Image& image, render::DepthBuffer& depth, const Rect& cell, const PosedFrame& f,
                 const std::vector<DrawMesh>& meshes, const std::vector<render::Texture>& textures,
                 const Placement& place) {
  const render::ViewBasis& basis = place.camera->basis;
  for (std::size_t m = 0; m < meshes.size(); ++m)
    for (std::size_t p = 0; p < meshes[m].primitives.size(); ++p) {
      const std::vector<float>& v = f.meshes[m][p];
      const DrawPrimitive& prim = meshes[m].primitives[p];
      const std::vector<std::uint32_t>& tri = prim.triangles;
      std::vector<glm::vec3> projected(v.size() / 3);
      for (std::size_t i = 0; i < projected.size(); ++i) projected[i] = place({v[3 * i], v[3 * i + 1], v[3 * i + 2]});
      const render::Texture* texture = prim.texture >= 0 ? &textures[prim.texture] : nullptr;
      const float texels = texture ? static_cast<float>(texture->levels[0].width) * texture->levels[0].height : 0;
      for (std::size_t t = 0; t + 2 < tri.size(); t += 3) {
        const glm::vec3 a(v[3 * tri[t]], v[3 * tri[t] + 1], v[3 * tri[t] + 2]);
        const glm::vec3 b(v[3 * tri[t + 1]], v[3 * tri[t + 1] + 1], v[3 * tri[t + 1] + 2]);
        const glm::vec3 c(v[3 * tri[t + 2]], v[3 * tri[t + 2] + 1], v[3 * tri[t + 2] + 2]);
        const glm::vec3 n = glm::cross(b - a, c - a);
        const float len = glm::length(n);
        if (!(len > 0)) continue;
        const glm::vec3 world_n = n / len;
        const float shade = render::shade_factor(
            {glm::dot(world_n, basis.right), glm::dot(world_n, basis.up), glm::dot(world_n, basis.back)});
        const glm::vec3 &pa = projected[tri[t]], &pb = projected[tri[t + 1]], &pc = projected[tri[t + 2]];
        if (!texture) {
          const Rgba base = prim.colours.empty() ? kMeshColour : prim.colours[t / 3];
          render::fill_triangle(image, depth, cell, pa, pb, pc, render::shade(base, shade));
          continue;
        }
        const glm::vec2 &ua = prim.uvs[tri[t]], &ub = prim.uvs[tri[t + 1]], &uc = prim.uvs[tri[t + 2]];
        const render::TexturedPaint paint{
            render::texture_read(*texture, triangle_area(ua, ub, uc) * texels, triangle_area(pa, pb, pc)),
            prim.tints.empty() ? glm::vec3(1.0f) : prim.tints[t / 3], shade};
        render::fill_textured_triangle(image, depth, cell, {pa, ua}, {pb, ub}, {pc, uc}, paint);
      }
    }
}

// How a skeleton is drawn: alone (every bone), or over the meshes (root markers as their squares).
enum class SkeletonDraw { kNone, kAlone, kOverMeshes };

std::vector<glm::vec2> draw_skeleton(Image& image, const Rect& cell, const PosedFrame& f, const JointSet& joints,
                                     const Placement& place, float scale_px, SkeletonDraw draw) {
  std::vector<glm::vec2> at(joints.nodes.size());
  for (std::size_t i = 0; i < at.size(); ++i) at[i] = glm::vec2(place(f.joints[i]));
  if (draw == SkeletonDraw::kNone) return at;
  const bool markers = draw == SkeletonDraw::kOverMeshes;
  for (std::size_t i = 0; i < at.size(); ++i)
    if (joints.parent[i] >= 0 && !(markers && joints.marker_bone[i]))
      render::draw_line(image, cell, at[joints.parent[i]], at[i], 1.5f * scale_px, kBoneColour);
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (markers && joints.marker_dot[i]) continue;
    if (joints.parent[i] < 0)
      render::draw_square(image, cell, at[i], 2.5f * scale_px, kRootColour);
    else if (joints.is_end[i])
      render::draw_disc(image, cell, at[i], 2.2f * scale_px, kEndColour);
    else
      render::draw_disc(image, cell, at[i], 1.5f * scale_px, kJointColour);
  }
  return at;
}

std::string time_label(double t_s) {
  char text[64];
  std::snprintf(text, sizeof text, "t=%.3fs", t_s);
  return text;
}

void draw_border(Image& image, const Rect& cell) {
  for (int x = cell.x; x < cell.x + cell.width; ++x) image.set(x, cell.y + cell.height - 1, kCellBorder);
  for (int y = cell.y; y < cell.y + cell.height; ++y) image.set(cell.x + cell.width - 1, y, kCellBorder);
}

}  // namespace

render::Rect preview_cell(const PreviewOptions& options, int columns, std::size_t index) {
  const int col = static_cast<int>(index % static_cast<std::size_t>(columns));
  const int row = static_cast<int>(index / static_cast<std::size_t>(columns));
  return {col * options.width, row * options.height, options.width, options.height};
}

namespace {

// The sheet's columns and rows for `poses`, refused when the image would pass kMaxPreviewPixels (an
// animation holds every frame until it is encoded: the same pixel budget as a sheet).
Result<void> plan_layout(const PreviewOptions& options, std::size_t poses, PreviewReport& report) {
  const bool one_cell = options.layout != PreviewLayout::kSheet;
  const bool animated = options.layout == PreviewLayout::kAnimated;
  report.columns = one_cell ? 1 : static_cast<int>(std::min<std::size_t>(options.columns, poses));
  report.rows = one_cell ? 1 : static_cast<int>((poses + report.columns - 1) / report.columns);
  const double pixels = static_cast<double>(options.width) * options.height *
                        (animated ? static_cast<double>(poses) : static_cast<double>(report.columns) * report.rows);
  if (pixels > static_cast<double>(kMaxPreviewPixels) && animated) {
    // What was asked, and the options that lower it.
    const bool at_fps = !options.frames && options.times_s.empty();
    return usage_error("an animated PNG of " + std::to_string(poses) + " frames of " + std::to_string(options.width) +
                       "x" + std::to_string(options.height) +
                       (at_fps ? " at " + number_text(options.fps) + " fps" : std::string()) + " would hold " +
                       std::to_string(static_cast<long long>(pixels)) + " pixels (every frame is kept until it is " +
                       "encoded), more than " + std::to_string(kMaxPreviewPixels) + ": " +
                       (at_fps           ? "lower `fps`, draw a shorter `from_s`/`to_s` span or a smaller `size`"
                        : options.frames ? "ask for fewer `frames`, or a smaller `size`"
                                         : "give fewer `times_s`, or a smaller `size`"));
  }
  if (pixels > static_cast<double>(kMaxPreviewPixels))
    return usage_error("a sheet of " + std::to_string(report.columns) + " x " + std::to_string(report.rows) +
                       " cells of `size` " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                       " would have " + number_text(pixels) + " pixels, more than " +
                       std::to_string(kMaxPreviewPixels) + ": ask for fewer `frames` or a smaller `size`");
  return {};
}

// What is drawn, read once: every skin, the joints, the meshes (unless only the skeleton is drawn).
struct SceneParts {
  std::map<int, SkinBinding> skins;
  JointSet joints;
  std::vector<DrawMesh> meshes;
  std::vector<render::Texture> textures;  // the meshes' base-colour textures
};

// Reads the parts, refused when skinning them at every pose would pass kMaxPreviewVertexWork.
Result<SceneParts> read_parts(const Document& doc, const std::vector<bool>& selected, const PreviewOptions& options,
                              std::size_t poses, PreviewReport& report) {
  SceneParts parts;
  for (std::size_t s = 0; s < count_of(doc.json, "skins"); ++s) {
    ANIM_TRY_ASSIGN(SkinBinding b, read_skin_binding(doc, static_cast<int>(s)));
    parts.skins.emplace(static_cast<int>(s), std::move(b));
  }
  if (options.draw != PreviewDraw::kSkeleton) {
    TextureCache textures;
    ANIM_TRY_ASSIGN(parts.meshes, read_meshes(doc, parts.skins, selected, textures, report));
    parts.textures = std::move(textures.textures);
  }
  double vertices = 0;
  for (const DrawMesh& m : parts.meshes)
    for (const DrawPrimitive& p : m.primitives) {
      const std::size_t count = p.positions.size() / 3;
      vertices += static_cast<double>(count) * (1.0 + static_cast<double>(p.targets.size()));
      report.triangles += p.triangles.size() / 3;
    }
  if (vertices * static_cast<double>(poses) > kMaxPreviewVertexWork)
    return usage_error("the preview would skin " + number_text(vertices * static_cast<double>(poses)) + " vertices (" +
                       std::to_string(poses) + " poses), more than " + number_text(kMaxPreviewVertexWork) +
                       ": ask for fewer `frames`");
  return parts;
}

// Every pose first: one camera frames them all. The clip is played through a ScenePoser
// (ClipSampler), pose_scene's result bit for bit.
Result<std::vector<PosedFrame>> pose_frames(const Document& doc, const NodeTree& tree, const Instants& instants,
                                            std::size_t poses, const SceneParts& parts, bool with_meshes) {
  std::optional<ScenePoser> poser;
  if (instants.clip) poser.emplace(tree, *instants.clip);
  const ScenePose rest = poser ? ScenePose{} : pose_scene(tree, nullptr, 0.0f);
  std::vector<PosedFrame> frames;
  for (std::size_t i = 0; i < poses; ++i) {
    const double t = instants.times_s.empty() ? 0.0 : instants.times_s[i];
    const ScenePose& posed = poser ? poser->at(static_cast<float>(t)) : rest;
    ANIM_TRY_ASSIGN(PosedFrame f, pose_frame(doc, posed, parts.meshes, parts.skins, with_meshes));
    frames.push_back(std::move(f));
  }
  return frames;
}

// The nodes drawn: none that a `hide` pattern or an ancestor's matches; with `only`, those it or an
// ancestor's matches. `named` marks the nodes an `only` pattern names itself.
struct Selection {
  std::vector<bool> selected, named;
};

Result<Selection> select_nodes(const Document& doc, const NodeTree& tree, const PreviewOptions& options) {
  ANIM_TRY_ASSIGN(const std::vector<bool> hidden, match_joints(doc, options.hide, "`hide`", "node"));
  ANIM_TRY_ASSIGN(const std::vector<bool> only, match_joints(doc, options.only, "`only`", "node"));
  Selection s;
  s.selected.assign(tree.parents.size(), false);
  s.named.assign(tree.parents.size(), false);
  for (std::size_t n = 0; n < tree.parents.size(); ++n) {
    bool is_hidden = false, in_only = options.only.empty();
    for (int a = static_cast<int>(n); a >= 0; a = tree.parents[a]) {
      is_hidden = is_hidden || (static_cast<std::size_t>(a) < hidden.size() && hidden[a]);
      in_only = in_only || (static_cast<std::size_t>(a) < only.size() && only[a]);
    }
    s.selected[n] = !is_hidden && in_only;
    s.named[n] = n < only.size() && only[n];
  }
  return s;
}

struct Box {
  glm::vec3 lo{INFINITY}, hi{-INFINITY};
  bool empty() const { return !(lo.x <= hi.x); }
  void add(const glm::vec3& p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return;
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void add(const Box& b) {
    if (!b.empty()) add(b.lo), add(b.hi);
  }
  // `inner` lies inside with kPreviewEnclosingGap of this box's extent to spare on every side.
  bool encloses(const Box& inner) const {
    const glm::vec3 gap = kPreviewEnclosingGap * (hi - lo);
    return !empty() && !inner.empty() && glm::all(glm::greaterThanEqual(inner.lo, lo + gap)) &&
           glm::all(glm::lessThanEqual(inner.hi, hi - gap));
  }
};

// Leaves out, largest first, each mesh whose bounds over every pose enclose those of the rest (the
// other meshes, at least one, and the skins' joints): a sky box hides the scene. The joints count even
// when they are not drawn, so that a character's body is never taken for the sky of its own eyes.
// A mesh node an `only` pattern names is kept.
void leave_out_enclosing(SceneParts& parts, std::vector<PosedFrame>& frames, const Selection& selection,
                         PreviewReport& report) {
  std::vector<Box> boxes(parts.meshes.size());
  Box joints;
  for (const PosedFrame& f : frames) {
    for (std::size_t m = 0; m < f.meshes.size(); ++m)
      for (const auto& prim : f.meshes[m])
        for (std::size_t v = 0; v + 2 < prim.size(); v += 3) boxes[m].add(glm::vec3(prim[v], prim[v + 1], prim[v + 2]));
    for (const auto& [index, binding] : parts.skins)
      for (const int j : binding.joints)
        if (selection.selected[j]) joints.add(f.nodes[j]);
  }
  std::vector<bool> gone(boxes.size(), false);
  for (;;) {
    std::size_t largest = boxes.size();
    for (std::size_t m = 0; m < boxes.size(); ++m)
      if (!gone[m] && !boxes[m].empty() &&
          (largest == boxes.size() ||
           glm::length(boxes[m].hi - boxes[m].lo) > glm::length(boxes[largest].hi - boxes[largest].lo)))
        largest = m;
    if (largest == boxes.size() || selection.named[parts.meshes[largest].node]) break;
    Box others;
    for (std::size_t m = 0; m < boxes.size(); ++m)
      if (!gone[m] && m != largest) others.add(boxes[m]);
    Box rest = others;
    rest.add(joints);
    if (others.empty() || !boxes[largest].encloses(rest)) break;
    gone[largest] = true;
    report.left_out.push_back(parts.meshes[largest].node);
  }
  for (std::size_t m = boxes.size(); m-- > 0;) {
    if (!gone[m]) continue;
    parts.meshes.erase(parts.meshes.begin() + static_cast<std::ptrdiff_t>(m));
    for (PosedFrame& f : frames) f.meshes.erase(f.meshes.begin() + static_cast<std::ptrdiff_t>(m));
  }
}

// The joints of what is left, and their place at every pose.
void place_joints(const Document& doc, const NodeTree& tree, const Selection& selection, bool with_meshes,
                  SceneParts& parts, std::vector<PosedFrame>& frames, PreviewReport& report) {
  std::vector<bool> mesh_drawn(tree.parents.size(), false);
  if (with_meshes) {
    for (const DrawMesh& m : parts.meshes) mesh_drawn[m.node] = true;
  } else {
    const Json& nodes = doc.json["nodes"];
    for (std::size_t n = 0; n < mesh_drawn.size(); ++n)
      mesh_drawn[n] = selection.selected[n] && nodes[n].contains("mesh");
  }
  parts.joints = joint_set(tree, parts.skins, selection.selected, mesh_drawn);
  report.joints = parts.joints.nodes;
  for (PosedFrame& f : frames) {
    for (const int node : parts.joints.nodes) f.joints.push_back(f.nodes[node]);
    report.joint_world.push_back(f.joints);
  }
}

// A strip runs left to right: the poses' travel along the view's x axis, or, for poses that keep
// their place, the way the subject faces (glTF's front is +Z), must point right; otherwise the view
// turns 180 degrees about +Y (the subject seen from its other side; a mirror image would be false).
bool strip_runs_left(const render::ViewBasis& basis, const std::vector<ScreenBounds>& each) {
  float widest = 0;
  for (const ScreenBounds& b : each)
    if (!b.empty) widest = std::max(widest, b.max_u - b.min_u);
  if (each.size() < 2 || each.front().empty || each.back().empty) return basis.right.z < -1e-4f;
  const float travel = 0.5f * ((each.back().min_u + each.back().max_u) - (each.front().min_u + each.front().max_u));
  if (std::fabs(travel) > 0.25f * widest) return travel < 0;
  return basis.right.z < -1e-4f;
}

// A strip spreads the poses to the right when their own motion does not: each next pose at least
// kStripSpacing of the widest pose's width further. Returns each pose's shift; `all` becomes the
// bounds of the shifted poses.
std::vector<float> strip_shifts(const std::vector<ScreenBounds>& each, ScreenBounds& all) {
  const std::size_t poses = each.size();
  std::vector<float> shift_u(poses, 0.0f);
  if (poses <= 1 || all.empty) return shift_u;
  float widest = 0;
  for (const ScreenBounds& b : each)
    if (!b.empty) widest = std::max(widest, b.max_u - b.min_u);
  const float travel = ((each.back().min_u + each.back().max_u) - (each.front().min_u + each.front().max_u)) * 0.5f /
                       static_cast<float>(poses - 1);
  const float extra = std::max(0.0f, kStripSpacing * widest - travel);
  all = ScreenBounds{};
  for (std::size_t i = 0; i < poses; ++i) {
    shift_u[i] = extra * static_cast<float>(i);
    ScreenBounds b = each[i];
    if (!b.empty) b.min_u += shift_u[i], b.max_u += shift_u[i];
    all.add(b);
  }
  return shift_u;
}

// The camera (the given framing, or one framed on every pose) and, for a strip, each pose's shift.
std::vector<float> frame_poses(const PreviewOptions& options, const std::vector<PosedFrame>& frames, bool with_skeleton,
                               PreviewReport& report) {
  glm::vec3 direction = options.view_direction ? *options.view_direction : render::view_direction(options.view);
  render::ViewBasis basis = render::view_basis(direction);
  const Ground ground = with_skeleton ? ground_under(frames) : Ground{};
  std::vector<ScreenBounds> each;
  each.reserve(frames.size());
  for (const PosedFrame& f : frames) each.push_back(bounds_of(basis, f, with_skeleton));
  const bool can_turn = std::fabs(direction.x) + std::fabs(direction.z) > 1e-6f * glm::length(direction);
  if (options.layout == PreviewLayout::kStrip && !options.framing && can_turn && strip_runs_left(basis, each)) {
    direction = glm::vec3(-direction.x, direction.y, -direction.z);
    basis = render::view_basis(direction);
    for (std::size_t i = 0; i < frames.size(); ++i) each[i] = bounds_of(basis, frames[i], with_skeleton);
    report.turned = true;
  }
  ScreenBounds all;
  for (const ScreenBounds& b : each) all.add(b);
  std::vector<float> shift_u(frames.size(), 0.0f);
  if (options.layout == PreviewLayout::kStrip) shift_u = strip_shifts(each, all);
  const float margin = kMarginFraction * static_cast<float>(std::min(options.width, options.height));
  if (options.framing) {
    report.framing = *options.framing;
  } else {
    report.framing.camera = render::frame_bounds(basis, all, options.width, options.height, margin);
    report.framing.ground = ground;
  }
  return shift_u;
}

// Everything the three layouts draw with.
struct Drawing {
  const PreviewOptions& options;
  const std::vector<PosedFrame>& frames;
  const SceneParts& parts;
  const std::vector<double>& times_s;
  bool with_meshes = true, with_skeleton = true;
  float scale_px = 1;
  int label_scale = 1;
  std::string label(std::size_t i) const { return times_s.empty() ? std::string("rest pose") : time_label(times_s[i]); }
  SkeletonDraw skeleton() const {
    return !with_skeleton ? SkeletonDraw::kNone : with_meshes ? SkeletonDraw::kOverMeshes : SkeletonDraw::kAlone;
  }
};

// The first pose's time under it (at the left) and the last's under it; the span under the first
// when the two would overlap.
void draw_strip_labels(const Drawing& d, const std::vector<float>& shift_u, PreviewReport& report) {
  const OrthoCamera& camera = report.framing.camera;
  const Rect whole{0, 0, report.image.width, report.image.height};
  const int text_h = render::kGlyphHeight * d.label_scale;
  // Where a label under pose i goes: centred under its bounds, inside the image.
  auto under = [&](std::size_t i, const std::string& text) {
    const ScreenBounds b = bounds_of(camera.basis, d.frames[i], d.with_skeleton);
    const float u = b.empty ? camera.center_uv.x : 0.5f * (b.min_u + b.max_u) + shift_u[i];
    const float v = b.empty ? camera.center_uv.y : b.min_v;
    const float x = 0.5f * static_cast<float>(whole.width) + (u - camera.center_uv.x) * camera.pixels_per_unit;
    const float y = 0.5f * static_cast<float>(whole.height) - (v - camera.center_uv.y) * camera.pixels_per_unit;
    const int w = render::text_width(text, d.label_scale);
    return glm::ivec2(std::clamp(static_cast<int>(std::lround(x)) - w / 2, 2, std::max(2, whole.width - w - 2)),
                      std::clamp(static_cast<int>(std::lround(y)) + 3, 2, std::max(2, whole.height - text_h - 2)));
  };
  const std::size_t last = d.frames.size() - 1;
  const std::string first_text = time_label(d.times_s.front()), last_text = time_label(d.times_s.back());
  const glm::ivec2 first_at = under(0, first_text), last_at = under(last, last_text);
  if (last > 0 && last_at.x > first_at.x + render::text_width(first_text, d.label_scale) + 3 * d.label_scale) {
    render::draw_text(report.image, whole, first_at.x, first_at.y, first_text, d.label_scale, kLabelColour);
    render::draw_text(report.image, whole, last_at.x, last_at.y, last_text, d.label_scale, kLabelColour);
    return;
  }
  const std::string span = last > 0 ? first_text + " .. " + last_text.substr(2) : first_text;
  const glm::ivec2 at = under(0, span);
  render::draw_text(report.image, whole, at.x, at.y, span, d.label_scale, kLabelColour);
}

// The poses over each other in one cell, oldest lightest, on one ground grid.
void draw_strip(const Drawing& d, const std::vector<float>& shift_u, render::DepthBuffer& depth,
                PreviewReport& report) {
  const OrthoCamera& camera = report.framing.camera;
  const Rect whole{0, 0, report.image.width, report.image.height};
  Placement ground_place{&camera, {0, 0}};
  // The grid under the middle of the strip's travel.
  ground_place.offset.x = 0.5f * (shift_u.front() + shift_u.back()) * camera.pixels_per_unit;
  draw_ground(report.image, whole, report.framing.ground, ground_place, 1.0f);
  Image layer(whole.width, whole.height, kTransparent);
  const std::size_t poses = d.frames.size();
  for (std::size_t i = 0; i < poses; ++i) {
    std::fill(layer.rgba.begin(), layer.rgba.end(), 0);
    depth.reset(0, 0);
    const Placement place{&camera, {shift_u[i] * camera.pixels_per_unit, 0}};
    if (d.with_meshes) draw_meshes(layer, depth, whole, d.frames[i], d.parts.meshes, d.parts.textures, place);
    report.joint_pixels.push_back(
        draw_skeleton(layer, whole, d.frames[i], d.parts.joints, place, d.scale_px, d.skeleton()));
    // Oldest lightest: opacity from 0.25 (first) to 1 (last).
    const float opacity = poses == 1 ? 1.0f : 0.25f + 0.75f * static_cast<float>(i) / static_cast<float>(poses - 1);
    render::blend_over(report.image, layer, opacity);
    if (d.options.progress) d.options.progress(i + 1, poses);
  }
  if (!d.times_s.empty()) draw_strip_labels(d, shift_u, report);
}

// One frame per pose, encoded as an APNG; report.image becomes the first frame.
Result<void> draw_animated(const Drawing& d, render::DepthBuffer& depth, PreviewReport& report) {
  const OrthoCamera& camera = report.framing.camera;
  const Rect whole{0, 0, report.image.width, report.image.height};
  std::vector<Image> frames_drawn;
  const std::size_t poses = d.frames.size();
  for (std::size_t i = 0; i < poses; ++i) {
    Image& frame = frames_drawn.emplace_back(whole.width, whole.height, kBackground);
    depth.reset(0, 0);
    const Placement place{&camera, {0, 0}};
    draw_ground(frame, whole, report.framing.ground, place, 1.0f);
    if (d.with_meshes) draw_meshes(frame, depth, whole, d.frames[i], d.parts.meshes, d.parts.textures, place);
    report.joint_pixels.push_back(
        draw_skeleton(frame, whole, d.frames[i], d.parts.joints, place, d.scale_px, d.skeleton()));
    render::draw_text(frame, whole, 4, 4, d.label(i), d.label_scale, kLabelColour);
    if (d.options.progress) d.options.progress(i + 1, poses);
  }
  const int delay_ms = static_cast<int>(std::clamp(std::lround(1000.0 / d.options.fps), 1L, 65535L));
  ANIM_TRY_ASSIGN(report.png, render::encode_apng(frames_drawn, delay_ms));
  report.image = std::move(frames_drawn.front());
  return {};
}

// One cell per pose, in rows of report.columns.
void draw_sheet(const Drawing& d, render::DepthBuffer& depth, PreviewReport& report) {
  const OrthoCamera& camera = report.framing.camera;
  const std::size_t poses = d.frames.size();
  for (std::size_t i = 0; i < poses; ++i) {
    const Rect cell = preview_cell(d.options, report.columns, i);
    depth.reset(cell.x, cell.y);
    const Placement place{&camera, {static_cast<float>(cell.x), static_cast<float>(cell.y)}};
    draw_ground(report.image, cell, report.framing.ground, place, 1.0f);
    if (d.with_meshes) draw_meshes(report.image, depth, cell, d.frames[i], d.parts.meshes, d.parts.textures, place);
    report.joint_pixels.push_back(
        draw_skeleton(report.image, cell, d.frames[i], d.parts.joints, place, d.scale_px, d.skeleton()));
    render::draw_text(report.image, cell, cell.x + 4, cell.y + 4, d.label(i), d.label_scale, kLabelColour);
    draw_border(report.image, cell);
    if (d.options.progress) d.options.progress(i + 1, poses);
  }
}

}  // namespace

Result<PreviewReport> preview(const Document& doc, const PreviewOptions& options) {
  ANIM_TRY(check_options(options));
  if (options.framing &&
      (options.framing->camera.width != options.width || options.framing->camera.height != options.height))
    return usage_error("`framing` was made for cells of " + std::to_string(options.framing->camera.width) + "x" +
                       std::to_string(options.framing->camera.height) + ", not the `size` " +
                       std::to_string(options.width) + "x" + std::to_string(options.height));
  PreviewReport report;
  ANIM_TRY_ASSIGN(const NodeTree tree, read_node_tree(doc));
  if (tree.parents.empty()) return unsupported_error("the file has no nodes: there is nothing to draw", "/nodes");
  ANIM_TRY_ASSIGN(Instants instants, choose_instants(doc, options, report.warnings));
  report.animation = instants.animation;
  report.times_s = instants.times_s;
  const std::size_t poses = std::max<std::size_t>(1, instants.times_s.size());
  ANIM_TRY(plan_layout(options, poses, report));
  const bool with_meshes = options.draw != PreviewDraw::kSkeleton;
  const bool with_skeleton = options.draw != PreviewDraw::kMesh;
  ANIM_TRY_ASSIGN(const Selection selection, select_nodes(doc, tree, options));
  ANIM_TRY_ASSIGN(SceneParts parts, read_parts(doc, selection.selected, options, poses, report));
  ANIM_TRY_ASSIGN(std::vector<PosedFrame> frames, pose_frames(doc, tree, instants, poses, parts, with_meshes));
  if (with_meshes) leave_out_enclosing(parts, frames, selection, report);
  place_joints(doc, tree, selection, with_meshes, parts, frames, report);
  if (parts.joints.nodes.empty() && parts.meshes.empty())
    return usage_error("`hide` and `only` leave nothing to draw", "/nodes");
  const std::vector<float> shift_u = frame_poses(options, frames, with_skeleton, report);
  const int smaller_side = std::min(options.width, options.height);
  const Drawing drawing{options,
                        frames,
                        parts,
                        instants.times_s,
                        with_meshes,
                        with_skeleton,
                        std::max(1.0f, static_cast<float>(smaller_side) / 160.0f),
                        std::max(1, smaller_side / 160)};
  report.image = Image(options.width * report.columns, options.height * report.rows, kBackground);
  // One cell's depth, moved from cell to cell (a sheet-sized buffer would cost page faults).
  render::DepthBuffer depth(options.width, options.height);
  if (options.layout == PreviewLayout::kAnimated) {
    ANIM_TRY(draw_animated(drawing, depth, report));
    return report;
  }
  if (options.layout == PreviewLayout::kStrip)
    draw_strip(drawing, shift_u, depth, report);
  else
    draw_sheet(drawing, depth, report);
  ANIM_TRY_ASSIGN(report.png, render::encode_png(report.image));
  return report;
}

}  // namespace anim
