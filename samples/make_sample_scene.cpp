// Writes samples/vehicle.gltf: a scene, not a character. A red truck with four wheels drives 4 m
// along +X in 2 s ("Drive"), its wheels turning as they roll, each wheel's outer face carrying a
// checker texture (an embedded PNG) so that the turn shows; a sky box (a 60 m cube seen from inside)
// encloses it, and a light and a camera node stand far away. It is what anim-preview must cope with
// on scenes (docs/preview.md): the sky left out, lights and cameras not framed, the texture drawn.
//
// Usage: make-sample-scene OUTPUT.gltf (`-` writes to stdout). The output is deterministic: the same
// bytes on every run (tests/samples checks the committed file against it).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "libanim/gltf/uri.h"
#include "libanim/render/image.h"
#include "libanim/render/png.h"

namespace {

using Json = nlohmann::ordered_json;

constexpr float kWheelRadius = 0.4f;
constexpr float kDriveM = 4.0f;
constexpr float kDriveS = 2.0f;
constexpr int kDriveKeys = 17;  // every 0.125 s: 1.25 rad of wheel turn between keys

// One buffer, its views and accessors, as the glTF JSON needs them.
class Buffer {
 public:
  explicit Buffer(Json& doc) : doc_(doc) {}

  int floats(const std::vector<float>& values, const char* type, int components, bool bounds) {
    const int view = add_view(values.data(), values.size() * sizeof(float));
    Json a = {{"bufferView", view}, {"componentType", 5126}, {"count", values.size() / components}, {"type", type}};
    if (bounds) {
      Json lo = Json::array(), hi = Json::array();
      for (int c = 0; c < components; ++c) {
        float mn = values[c], mx = values[c];
        for (std::size_t i = c; i < values.size(); i += components) {
          mn = std::min(mn, values[i]);
          mx = std::max(mx, values[i]);
        }
        lo.push_back(mn);
        hi.push_back(mx);
      }
      a["min"] = lo;
      a["max"] = hi;
    }
    doc_["accessors"].push_back(a);
    return static_cast<int>(doc_["accessors"].size()) - 1;
  }

  int indices(const std::vector<std::uint16_t>& values) {
    const int view = add_view(values.data(), values.size() * sizeof(std::uint16_t));
    doc_["accessors"].push_back(
        {{"bufferView", view}, {"componentType", 5123}, {"count", values.size()}, {"type", "SCALAR"}});
    return static_cast<int>(doc_["accessors"].size()) - 1;
  }

  void finish() {
    doc_["buffers"] = Json::array({{{"byteLength", bytes_.size()},
                                    {"uri", "data:application/octet-stream;base64," + anim::base64_encode(bytes_)}}});
  }

 private:
  int add_view(const void* data, std::size_t size) {
    while (bytes_.size() % 4 != 0) bytes_.push_back(0);
    const std::size_t offset = bytes_.size();
    bytes_.resize(offset + size);
    std::memcpy(bytes_.data() + offset, data, size);
    doc_["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}});
    return static_cast<int>(doc_["bufferViews"].size()) - 1;
  }

  Json& doc_;
  std::vector<std::uint8_t> bytes_;
};

struct Mesh {
  std::vector<float> positions, uvs;
  std::vector<std::uint16_t> indices;

  std::uint16_t vertex(glm::vec3 p, glm::vec2 uv = glm::vec2(0)) {
    positions.insert(positions.end(), {p.x, p.y, p.z});
    uvs.insert(uvs.end(), {uv.x, uv.y});
    return static_cast<std::uint16_t>(positions.size() / 3 - 1);
  }
  void quad(std::uint16_t a, std::uint16_t b, std::uint16_t c, std::uint16_t d) {
    indices.insert(indices.end(), {a, b, c, a, c, d});
  }
};

// An axis-aligned box, faces outward (counter-clockwise seen from outside), or inward for a sky.
Mesh box(glm::vec3 lo, glm::vec3 hi, bool inward) {
  Mesh m;
  for (int axis = 0; axis < 3; ++axis) {
    for (const int side : {0, 1}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      std::array<std::uint16_t, 4> corner{};
      const glm::vec2 square[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      for (int k = 0; k < 4; ++k) {
        glm::vec3 p(0.0f);
        p[axis] = side ? hi[axis] : lo[axis];
        p[u] = square[k].x > 0 ? hi[u] : lo[u];
        p[v] = square[k].y > 0 ? hi[v] : lo[v];
        corner[static_cast<std::size_t>(k)] = m.vertex(p);
      }
      // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
      const bool flip = (side == 0) != inward;
      if (flip)
        m.quad(corner[0], corner[3], corner[2], corner[1]);
      else
        m.quad(corner[0], corner[1], corner[2], corner[3]);
    }
  }
  return m;
}

// A wheel about the Z axis (its axle): a tyre band and two faces, the outer face (+Z side, `outer` =
// +1, or -Z with -1) mapped onto the whole texture so that the checker turns with the wheel.
Mesh wheel(float outer) {
  Mesh m;
  constexpr int kSides = 24;
  constexpr float kHalfWidth = 0.12f;
  const float zo = outer * kHalfWidth, zi = -zo;
  const std::uint16_t centre_o = m.vertex({0, 0, zo}, {0.5f, 0.5f});
  const std::uint16_t centre_i = m.vertex({0, 0, zi}, {0.5f, 0.5f});
  std::vector<std::uint16_t> rim_o, rim_i, band_o, band_i;
  for (int s = 0; s < kSides; ++s) {
    const float a = 2.0f * std::numbers::pi_v<float> * static_cast<float>(s) / kSides;
    const glm::vec2 c(std::cos(a), std::sin(a));
    rim_o.push_back(m.vertex({kWheelRadius * c.x, kWheelRadius * c.y, zo}, 0.5f + 0.5f * c));
    rim_i.push_back(m.vertex({kWheelRadius * c.x, kWheelRadius * c.y, zi}, {0.5f, 0.5f}));
    band_o.push_back(m.vertex({kWheelRadius * c.x, kWheelRadius * c.y, zo}, {0.0f, 0.0f}));
    band_i.push_back(m.vertex({kWheelRadius * c.x, kWheelRadius * c.y, zi}, {0.0f, 0.0f}));
  }
  // Counter-clockwise about +Z faces +Z: the outer face's winding follows `outer`.
  for (int s = 0; s < kSides; ++s) {
    const int t = (s + 1) % kSides;
    const auto tri = [&](std::uint16_t a, std::uint16_t b, std::uint16_t c) {
      if (outer > 0)
        m.indices.insert(m.indices.end(), {a, b, c});
      else
        m.indices.insert(m.indices.end(), {a, c, b});
    };
    tri(centre_o, rim_o[s], rim_o[t]);
    tri(centre_i, rim_i[t], rim_i[s]);
    tri(band_o[s], band_i[s], band_i[t]);
    tri(band_o[s], band_i[t], band_o[t]);
  }
  return m;
}

// An 8x8 checker of white and dark grey: the wheels' texture.
std::vector<std::uint8_t> checker_png() {
  anim::render::Image image(8, 8, {255, 255, 255, 255});
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      if ((x / 2 + y / 2) % 2 == 1) image.set(x, y, {40, 40, 40, 255});
  auto png = anim::render::encode_png(image);
  return png ? *png : std::vector<std::uint8_t>{};
}

int add_mesh(Json& doc, Buffer& buffer, const std::string& name, const Mesh& mesh, int material, bool textured) {
  Json attributes = {{"POSITION", buffer.floats(mesh.positions, "VEC3", 3, true)}};
  if (textured) attributes["TEXCOORD_0"] = buffer.floats(mesh.uvs, "VEC2", 2, false);
  doc["meshes"].push_back({{"name", name},
                           {"primitives", Json::array({{{"attributes", attributes},
                                                        {"indices", buffer.indices(mesh.indices)},
                                                        {"material", material}}})}});
  return static_cast<int>(doc["meshes"].size()) - 1;
}

Json material(const std::string& name, std::array<float, 4> colour, bool textured) {
  Json pbr = {{"baseColorFactor", colour}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.8}};
  if (textured) pbr["baseColorTexture"] = {{"index", 0}};
  return {{"name", name}, {"pbrMetallicRoughness", pbr}};
}

// The Drive animation: the truck's translation, and each wheel's roll (distance / radius, about -Z:
// rolling towards +X turns a wheel clockwise seen from +Z).
Json drive(Buffer& buffer, int truck, const std::vector<int>& wheels) {
  std::vector<float> times, moves, turns;
  for (int k = 0; k < kDriveKeys; ++k) {
    const float u = static_cast<float>(k) / (kDriveKeys - 1);
    times.push_back(u * kDriveS);
    moves.insert(moves.end(), {u * kDriveM, 0.55f, 0.0f});
    const glm::quat q = glm::angleAxis(-u * kDriveM / kWheelRadius, glm::vec3(0, 0, 1));
    turns.insert(turns.end(), {q.x, q.y, q.z, q.w});
  }
  const int input = buffer.floats(times, "SCALAR", 1, true);
  Json samplers = Json::array({{{"input", input}, {"output", buffer.floats(moves, "VEC3", 3, false)}}});
  samplers.push_back({{"input", input}, {"output", buffer.floats(turns, "VEC4", 4, false)}});
  Json channels = Json::array({{{"sampler", 0}, {"target", {{"node", truck}, {"path", "translation"}}}}});
  for (const int w : wheels) channels.push_back({{"sampler", 1}, {"target", {{"node", w}, {"path", "rotation"}}}});
  return {{"name", "Drive"}, {"samplers", samplers}, {"channels", channels}};
}

Json build_scene() {
  Json doc = {{"asset",
               {{"version", "2.0"},
                {"generator", "anim-tools make-sample-scene"},
                {"copyright", "anim-tools project, CC0 1.0 Universal (public domain dedication)"}}},
              {"extensionsUsed", Json::array({"KHR_lights_punctual"})},
              {"scene", 0}};
  doc["accessors"] = doc["bufferViews"] = doc["meshes"] = Json::array();
  Buffer buffer(doc);
  doc["materials"] = Json::array({material("Paint", {0.8f, 0.1f, 0.08f, 1.0f}, false),
                                  material("Tyre", {1.0f, 1.0f, 1.0f, 1.0f}, true),
                                  material("Sky", {0.55f, 0.75f, 0.95f, 1.0f}, false)});
  doc["images"] =
      Json::array({{{"name", "checker"}, {"uri", "data:image/png;base64," + anim::base64_encode(checker_png())}}});
  doc["samplers"] = Json::array({{{"magFilter", 9728}, {"minFilter", 9728}}});  // nearest: crisp squares
  doc["textures"] = Json::array({{{"sampler", 0}, {"source", 0}}});
  const int body = add_mesh(doc, buffer, "Body", box({-1.1f, 0.0f, -0.6f}, {1.1f, 0.9f, 0.6f}, false), 0, false);
  const int cab = add_mesh(doc, buffer, "Cab", box({0.2f, 0.9f, -0.55f}, {1.0f, 1.5f, 0.55f}, false), 0, false);
  const int outer_left = add_mesh(doc, buffer, "WheelLeft", wheel(1.0f), 1, true);
  const int outer_right = add_mesh(doc, buffer, "WheelRight", wheel(-1.0f), 1, true);
  const int sky = add_mesh(doc, buffer, "SkyBox", box(glm::vec3(-30.0f), glm::vec3(30.0f), true), 2, false);
  Json nodes = Json::array();
  nodes.push_back({{"name", "Truck"}, {"children", Json::array({1, 2, 3, 4, 5})}, {"translation", {0.0, 0.55, 0.0}}});
  nodes.push_back({{"name", "Body"}, {"mesh", body}, {"children", Json::array({6})}});
  const std::array<std::pair<const char*, glm::vec3>, 4> wheel_at = {{{"Wheel_FL", {0.75f, -0.15f, 0.62f}},
                                                                      {"Wheel_FR", {0.75f, -0.15f, -0.62f}},
                                                                      {"Wheel_RL", {-0.75f, -0.15f, 0.62f}},
                                                                      {"Wheel_RR", {-0.75f, -0.15f, -0.62f}}}};
  std::vector<int> wheels;
  for (const auto& [name, at] : wheel_at) {
    wheels.push_back(static_cast<int>(nodes.size()));
    nodes.push_back(
        {{"name", name}, {"mesh", at.z > 0 ? outer_left : outer_right}, {"translation", {at.x, at.y, at.z}}});
  }
  nodes.push_back({{"name", "Cab"}, {"mesh", cab}});
  nodes.push_back({{"name", "Sky"}, {"mesh", sky}});
  nodes.push_back({{"name", "Sun"},
                   {"translation", {20.0, 25.0, 15.0}},
                   {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  nodes.push_back({{"name", "Camera"}, {"translation", {2.0, 3.0, 24.0}}, {"camera", 0}});
  doc["nodes"] = nodes;
  doc["scenes"] = Json::array({{{"name", "Scene"}, {"nodes", Json::array({0, 7, 8, 9})}}});
  doc["cameras"] =
      Json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.6}, {"znear", 0.1}, {"zfar", 200.0}}}}});
  doc["extensions"] = {
      {"KHR_lights_punctual", {{"lights", Json::array({{{"type", "directional"}, {"intensity", 2.0}}})}}}};
  doc["animations"] = Json::array({drive(buffer, 0, wheels)});
  buffer.finish();
  return doc;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make-sample-scene OUTPUT.gltf   (- for stdout): writes samples/vehicle.gltf\n";
    return 2;
  }
  const std::string text = build_scene().dump(1) + "\n";
  if (std::string(argv[1]) == "-") {
    std::cout << text;
    return std::cout ? 0 : 1;
  }
  std::ofstream out(argv[1], std::ios::binary);
  out << text;
  return out ? 0 : 1;
}
