// A morph-only mesh built in code (the shape of Khronos' AnimatedMorphCube: a mesh with morph targets
// and an animation of its weights, no skin), for the bake-skin tests.
#pragma once

#include <vector>

#include "libanim/gltf/accessor.h"
#include "libanim/gltf/document.h"

namespace anim::test {

// Two triangles (6 vertices, not indexed) with normals, two targets (target 0 moves POSITION and
// NORMAL, target 1 POSITION only), mesh default weights {0.1, 0.2}, and the animation "Morph"
// animating the node's weights LINEARly: (0, 0) at 0 s, (1, 0.5) at 1 s, (0.25, 1) at 2 s.
struct MorphMesh {
  std::vector<float> positions{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  std::vector<float> normals{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  std::vector<float> target0{0, 0, 1, 0, 0, 2, 0, 0, 0, 0, 0, 2, 0.5f, 0, 0, 0, 0, 0};
  std::vector<float> target0_normals{0.5f, 0, 0, 0, 0.5f, 0, 0, 0, 0, 0, 0.5f, 0, 0, 0, 0, 0, 0, 0};
  std::vector<float> target1{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, -1, 0, 0, 0, 0, -1};
  std::vector<float> times{0, 1, 2};
  std::vector<float> weights{0, 0, 1, 0.5f, 0.25f, 1};

  // The weights the animation gives at t (LINEAR between the keys, held outside).
  std::vector<float> weights_at(float t) const {
    if (t <= times.front()) return {weights[0], weights[1]};
    for (std::size_t k = 0; k + 1 < times.size(); ++k)
      if (t <= times[k + 1]) {
        const float u = (t - times[k]) / (times[k + 1] - times[k]);
        return {weights[2 * k] + u * (weights[2 * k + 2] - weights[2 * k]),
                weights[2 * k + 1] + u * (weights[2 * k + 3] - weights[2 * k + 1])};
      }
    return {weights[weights.size() - 2], weights.back()};
  }

  // base + w0 * target0 + w1 * target1: glTF's morphing, written out.
  std::vector<float> morphed_positions(const std::vector<float>& w) const {
    std::vector<float> p = positions;
    for (std::size_t i = 0; i < p.size(); ++i) p[i] += w[0] * target0[i] + w[1] * target1[i];
    return p;
  }

  Document document() const {
    Document doc;
    doc.json = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", {0}}}}}};
    doc.json["nodes"] = {{{"name", "Morpher"}, {"mesh", 0}, {"translation", {2, 0, 0}}}};
    doc.json["accessors"] = Json::array();
    const int position = add_float_accessor(doc, positions, "VEC3", true);
    const int normal = add_float_accessor(doc, normals, "VEC3", false);
    const int t0 = add_float_accessor(doc, target0, "VEC3", true);
    const int t0n = add_float_accessor(doc, target0_normals, "VEC3", false);
    const int t1 = add_float_accessor(doc, target1, "VEC3", true);
    Json primitive = {{"attributes", {{"POSITION", position}, {"NORMAL", normal}}},
                      {"targets", {{{"POSITION", t0}, {"NORMAL", t0n}}, {{"POSITION", t1}}}}};
    doc.json["meshes"] = {{{"name", "MorphQuad"}, {"primitives", {primitive}}, {"weights", {0.1, 0.2}}}};
    const int input = add_float_accessor(doc, times, "SCALAR", true);
    const int output = add_float_accessor(doc, weights, "SCALAR", false);
    doc.json["animations"] = {{{"name", "Morph"},
                               {"samplers", {{{"input", input}, {"output", output}, {"interpolation", "LINEAR"}}}},
                               {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}}}}};
    return doc;
  }
};

}  // namespace anim::test
