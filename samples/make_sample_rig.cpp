// Writes the project's sample model (samples/walker.gltf): a skinned stick-figure humanoid with a "Walk" loop and a
// "Wave" action.
//
// Usage: make-sample-rig [--variant N | --take | --mannequin] OUTPUT.gltf   (`-` writes to stdout). The output is
// byte-identical on every run. --variant N (1 to 1000000) writes a variation of the same rig for batch tests and
// benchmarks (pipelines/batch.mk): other proportions, walk length and swing, chosen from N; 0 (the default) is the
// shipped samples/walker.gltf. --take writes samples/walker_take.gltf: the rig with one long "Take" (stand, walk
// forward, wave), the sample input of anim-clip and anim-root. --mannequin writes samples/mannequin.gltf: a
// second character for anim-retarget, unlike the walker in names, units, bone axes, proportions and bind pose.
// --bvh writes samples/mocap.bvh.
//
// Every length in the rig is a multiple of 1/128 m, so each number in the JSON (translations, POSITION
// min/max, key-time min/max) is exactly a float32 and a double at once and prints short: readers that
// parse as float and as double get the same value, and min/max match the buffer bit for bit. The
// mannequin's lengths are multiples of 1/32 cm; its rotations and its Armature's 0.01 are float32 values
// too, printed in full.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "libanim/gltf/uri.h"
#include "samples/bvh_sample.h"

namespace {

using Json = nlohmann::ordered_json;

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little-endian; this writer copies memory as is");

constexpr int kExitOk = 0;
constexpr int kExitUsage = 2;
constexpr int kExitIo = 3;

constexpr double kPi = 3.14159265358979323846;
constexpr int kWalkKeys = 25;  // 24 intervals over 1 s; the 25th key repeats the first so the loop closes
constexpr float kWalkDuration_s = 1.0f;
constexpr long kMaxVariant = 1000000;

// What --variant changes. Every factor is a small dyadic fraction (k/128, k/24, k/16), so lengths stay
// exact float32 values as the shipped rig's are; variant 0 is all ones, which reproduces walker.gltf.
struct Variant {
  long number = 0;
  float size = 1.0f;  // every length (bones, boxes, hip height)
  float walk_duration_s = kWalkDuration_s;
  double swing = 1.0;  // every Walk angle
};

Variant make_variant(long n) {
  Variant v;
  v.number = n;
  if (n == 0) return v;
  v.size = static_cast<float>(112 + n % 33) / 128.0f;           // 0.875 to 1.125
  v.walk_duration_s = static_cast<float>(18 + n % 13) / 24.0f;  // 0.75 s to 1.25 s
  v.swing = static_cast<double>(12 + (n / 33) % 9) / 16.0;      // 0.75 to 1.25
  return v;
}
constexpr float kWaveDuration_s = 1.5f;

constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kFloat = 5126;

double rad(double angle_deg) { return angle_deg * kPi / 180.0; }

// The double that equals the float32 the buffer stores, so JSON and buffer never disagree.
double f32(double v) { return static_cast<double>(static_cast<float>(v)); }

Json vec3_json(glm::vec3 v) { return Json::array({f32(v.x), f32(v.y), f32(v.z)}); }

glm::quat axis_angle(glm::vec3 axis, double angle_deg) {
  return glm::angleAxis(static_cast<float>(rad(angle_deg)), axis);
}

// Set by member, as the argument order of glm::quat's constructor changed between GLM versions.
glm::quat quat_xyzw(float x, float y, float z, float w) {
  glm::quat q;
  q.x = x;
  q.y = y;
  q.z = z;
  q.w = w;
  return q;
}

const glm::vec3 kAxisX{1, 0, 0};
const glm::vec3 kAxisY{0, 1, 0};
const glm::vec3 kAxisZ{0, 0, 1};

// One joint and the box of body that follows it, as designed: the translation is the offset from the
// parent joint in the skeleton's space (the walker's local translation, as its rest rotations are
// identity), so a joint's position is the sum of translations down from the root and the box is
// axis-aligned. An empty box (lo == hi) is a joint without body (an end bone).
struct Part {
  std::string name;
  int parent = -1;
  glm::vec3 translation{0};  // offset from the parent, metres (the mannequin: centimetres)
  glm::vec3 box_lo{0};       // box corners relative to the joint
  glm::vec3 box_hi{0};
  glm::vec3 tail{0};  // a leaf's bone direction (the mannequin's bone axes); zero: none
};

enum class Side { kLeft, kRight };

// How joints are named: the walker's `Hand_L`, or Mixamo's `mixamorig:LeftHand`.
enum class Naming { kSuffix, kMixamo };

class Rig {
 public:
  explicit Rig(float size, Naming naming = Naming::kSuffix) : size_(size), naming_(naming) {}
  // Lengths are given for the shipped rig and scaled by the variant's size here, once.
  int add(std::string name, int parent, glm::vec3 translation, glm::vec3 box_lo, glm::vec3 box_hi,
          glm::vec3 tail = glm::vec3(0)) {
    if (naming_ == Naming::kMixamo) name = "mixamorig:" + name;
    parts_.push_back({std::move(name), parent, translation * size_, box_lo * size_, box_hi * size_, tail});
    return static_cast<int>(parts_.size()) - 1;
  }
  // The character faces +Z, so its left is +X; the right side is the left mirrored in X.
  int add_sided(const std::string& name, Side side, int parent, glm::vec3 translation, glm::vec3 box_lo,
                glm::vec3 box_hi, glm::vec3 tail = glm::vec3(0)) {
    const bool left = side == Side::kLeft;
    const std::string sided =
        naming_ == Naming::kMixamo ? (left ? "Left" : "Right") + name : name + (left ? "_L" : "_R");
    if (left) return add(sided, parent, translation, box_lo, box_hi, tail);
    translation.x = -translation.x;
    tail.x = -tail.x;
    const float lo_x = -box_hi.x;
    box_hi.x = -box_lo.x;
    box_lo.x = lo_x;
    return add(sided, parent, translation, box_lo, box_hi, tail);
  }
  const std::vector<Part>& parts() const { return parts_; }
  int find(const std::string& name) const {
    for (std::size_t i = 0; i < parts_.size(); ++i)
      if (parts_[i].name == name) return static_cast<int>(i);
    return -1;
  }
  glm::vec3 world_position(int joint) const {
    glm::vec3 p{0};
    for (int j = joint; j >= 0; j = parts_[j].parent) p += parts_[j].translation;
    return p;
  }
  std::vector<int> children(int joint) const {
    std::vector<int> out;
    for (std::size_t i = 0; i < parts_.size(); ++i)
      if (parts_[i].parent == joint) out.push_back(static_cast<int>(i));
    return out;
  }

 private:
  float size_ = 1.0f;
  Naming naming_ = Naming::kSuffix;
  std::vector<Part> parts_;
};

// Node order is parent before child, and the skin lists joints in node order, so a joint's skin
// index equals its node index.
Rig build_rig(const Variant& variant) {
  Rig rig(variant.size);
  const int hips = rig.add("Hips", -1, {0, 1, 0}, {-0.15625f, -0.125f, -0.09375f}, {0.15625f, 0.125f, 0.09375f});
  const int spine = rig.add("Spine", hips, {0, 0.125f, 0}, {-0.125f, 0, -0.078125f}, {0.125f, 0.1875f, 0.078125f});
  const int chest =
      rig.add("Chest", spine, {0, 0.1875f, 0}, {-0.171875f, 0, -0.09375f}, {0.171875f, 0.1875f, 0.09375f});
  const int neck =
      rig.add("Neck", chest, {0, 0.1875f, 0}, {-0.046875f, 0, -0.046875f}, {0.046875f, 0.09375f, 0.046875f});
  rig.add("Head", neck, {0, 0.09375f, 0}, {-0.09375f, 0, -0.109375f}, {0.09375f, 0.203125f, 0.109375f});
  for (Side side : {Side::kLeft, Side::kRight}) {
    const int shoulder = rig.add_sided("Shoulder", side, chest, {0.0625f, 0.15625f, 0}, {0, -0.03125f, -0.046875f},
                                       {0.15625f, 0.03125f, 0.046875f});
    const int upper = rig.add_sided("UpperArm", side, shoulder, {0.15625f, 0, 0}, {-0.046875f, -0.28125f, -0.046875f},
                                    {0.046875f, 0, 0.046875f});
    const int lower = rig.add_sided("LowerArm", side, upper, {0, -0.28125f, 0}, {-0.0390625f, -0.25f, -0.0390625f},
                                    {0.0390625f, 0, 0.0390625f});
    rig.add_sided("Hand", side, lower, {0, -0.25f, 0}, {-0.015625f, -0.15625f, -0.046875f}, {0.015625f, 0, 0.046875f});
  }
  for (Side side : {Side::kLeft, Side::kRight}) {
    const int upper = rig.add_sided("UpperLeg", side, hips, {0.09375f, -0.0625f, 0}, {-0.0625f, -0.4375f, -0.0625f},
                                    {0.0625f, 0, 0.0625f});
    const int lower = rig.add_sided("LowerLeg", side, upper, {0, -0.4375f, 0}, {-0.046875f, -0.40625f, -0.046875f},
                                    {0.046875f, 0, 0.046875f});
    // The ankle sits 0.09375 m above the sole; the foot reaches forward (+Z) to the toes.
    rig.add_sided("Foot", side, lower, {0, -0.40625f, 0}, {-0.046875f, -0.09375f, -0.0625f}, {0.046875f, 0, 0.1875f});
  }
  return rig;
}

// The mannequin (--mannequin), designed in centimetres in the Armature's space and bound in a T-pose
// (the walker's arms hang down): Mixamo's names and three spine bones, a finger, toes and end bones
// the walker lacks; legs 1.2 times the walker's, arms 0.85 times, 1.9 m tall. Translations here are
// offsets in the Armature's space; bone_axis_pose turns them into Mixamo's bone axes. Every length is a
// multiple of 1/32 cm, so the design and the mesh are exact float32 values.
Rig build_mannequin_rig() {
  Rig rig(1.0f, Naming::kMixamo);
  const int hips = rig.add("Hips", -1, {0, 118.75f, 0}, {-14, -10, -9}, {14, 8.75f, 9});
  const int spine = rig.add("Spine", hips, {0, 8.75f, 0}, {-12.5f, 0, -8}, {12.5f, 10, 8});
  const int spine1 = rig.add("Spine1", spine, {0, 10, 0}, {-14, 0, -9}, {14, 11.25f, 9});
  const int spine2 = rig.add("Spine2", spine1, {0, 11.25f, 0}, {-16, 0, -9.5f}, {16, 15, 9.5f});
  const int neck = rig.add("Neck", spine2, {0, 15, 0}, {-4.5f, 0, -4.5f}, {4.5f, 8.75f, 4.5f});
  const int head = rig.add("Head", neck, {0, 8.75f, 0}, {-9, 0, -10.5f}, {9, 17.5f, 10.5f});
  rig.add("HeadTop_End", head, {0, 17.5f, 0}, {}, {}, kAxisY);
  for (Side side : {Side::kLeft, Side::kRight}) {
    const int shoulder = rig.add_sided("Shoulder", side, spine2, {5, 11.25f, 0}, {0, -3, -4.5f}, {12.5f, 3, 4.5f});
    const int arm = rig.add_sided("Arm", side, shoulder, {12.5f, 0, 0}, {0, -4, -4}, {23.90625f, 4, 4});
    const int forearm =
        rig.add_sided("ForeArm", side, arm, {23.90625f, 0, 0}, {0, -3.25f, -3.25f}, {21.25f, 3.25f, 3.25f});
    // Palm down, as a T-pose holds it; the index finger carries on along the hand.
    const int hand = rig.add_sided("Hand", side, forearm, {21.25f, 0, 0}, {0, -1.5f, -4}, {8.5f, 1.5f, 4});
    rig.add_sided("HandIndex1", side, hand, {8.5f, 0, 0}, {0, -1, -1}, {5, 1, 1}, kAxisX);
  }
  for (Side side : {Side::kLeft, Side::kRight}) {
    const int upper = rig.add_sided("UpLeg", side, hips, {10, -7.5f, 0}, {-6.5f, -52.5f, -6.5f}, {6.5f, 0, 6.5f});
    const int lower = rig.add_sided("Leg", side, upper, {0, -52.5f, 0}, {-5, -48.75f, -5}, {5, 0, 5});
    // The ankle sits 10 cm above the sole; the foot bone runs forward and down to the ball of the foot,
    // 2.5 cm above the ground, and the toes point forward (+Z).
    const int foot = rig.add_sided("Foot", side, lower, {0, -48.75f, 0}, {-5, -10, -6}, {5, 0, 10});
    rig.add_sided("ToeBase", side, foot, {0, -7.5f, 10}, {-5, -2.5f, 0}, {5, 2.5f, 6}, kAxisZ);
  }
  return rig;
}

struct MeshData {
  std::vector<float> positions;  // xyz
  std::vector<float> normals;    // xyz
  std::vector<std::uint8_t> joints;
  std::vector<float> weights;
  std::vector<std::uint16_t> indices;
};

bool has_box(const Part& part) { return part.box_lo != part.box_hi; }

// One box per joint (none for an end bone), 4 vertices per face so each face has a flat normal. A joint
// with a single child that has a box lends a quarter of its far face to that child, so the box bends a
// little at the joint. Vertex joint indices are part indices: the skin lists the joints in part order.
MeshData build_mesh(const Rig& rig) {
  MeshData mesh;
  const auto& parts = rig.parts();
  for (std::size_t j = 0; j < parts.size(); ++j) {
    const Part& part = parts[j];
    if (!has_box(part)) continue;
    const glm::vec3 origin = rig.world_position(static_cast<int>(j));
    const glm::vec3 lo = origin + part.box_lo;
    const glm::vec3 hi = origin + part.box_hi;
    const glm::vec3 center = (lo + hi) * 0.5f;
    const glm::vec3 half = (hi - lo) * 0.5f;

    const std::vector<int> kids = rig.children(static_cast<int>(j));
    const int blend_child = kids.size() == 1 && has_box(parts[kids[0]]) ? kids[0] : -1;
    int bone_axis = 0;
    glm::vec3 to_child{0};
    if (blend_child >= 0) {
      to_child = parts[blend_child].translation;
      const glm::vec3 a = glm::abs(to_child);
      bone_axis = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
    }

    for (int axis = 0; axis < 3; ++axis) {
      for (float sign : {1.0f, -1.0f}) {
        glm::vec3 n{0};
        n[axis] = sign;
        // u x v == n keeps the corner order counter-clockwise seen from outside.
        glm::vec3 u{0};
        u[(axis + 1) % 3] = 1;
        const glm::vec3 v = glm::cross(n, u);
        const auto base = static_cast<std::uint16_t>(mesh.positions.size() / 3);
        for (const auto& [su, sv] : {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, 1.0f}}) {
          const glm::vec3 corner_dir = n + su * u + sv * v;  // each component is -1 or +1
          const glm::vec3 p = center + corner_dir * half;
          mesh.positions.insert(mesh.positions.end(), {p.x, p.y, p.z});
          mesh.normals.insert(mesh.normals.end(), {n.x, n.y, n.z});
          const bool distal = blend_child >= 0 && corner_dir[bone_axis] * to_child[bone_axis] > 0;
          const auto jj = static_cast<std::uint8_t>(j);
          if (distal) {
            mesh.joints.insert(mesh.joints.end(), {jj, static_cast<std::uint8_t>(blend_child), 0, 0});
            mesh.weights.insert(mesh.weights.end(), {0.75f, 0.25f, 0, 0});
          } else {
            mesh.joints.insert(mesh.joints.end(), {jj, 0, 0, 0});
            mesh.weights.insert(mesh.weights.end(), {1, 0, 0, 0});
          }
        }
        for (int k : {0, 1, 2, 0, 2, 3}) mesh.indices.push_back(static_cast<std::uint16_t>(base + k));
      }
    }
  }
  return mesh;
}

class BufferWriter {
 public:
  Json accessors = Json::array();
  Json buffer_views = Json::array();

  // One bufferView per accessor keeps the file easy to read and edit by hand.
  template <typename T>
  int add(const std::string& name, const std::vector<T>& data, int component_type, const char* type, int components,
          std::optional<int> target, bool with_min_max) {
    while (bytes_.size() % 4 != 0) bytes_.push_back(0);
    const std::size_t offset = bytes_.size();
    const std::size_t length = data.size() * sizeof(T);
    bytes_.resize(offset + length);
    std::memcpy(bytes_.data() + offset, data.data(), length);

    Json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
    if (target) view["target"] = *target;
    buffer_views.push_back(std::move(view));

    Json accessor = {{"name", name},
                     {"bufferView", buffer_views.size() - 1},
                     {"componentType", component_type},
                     {"count", data.size() / components},
                     {"type", type}};
    if (with_min_max) {
      Json lo = Json::array(), hi = Json::array();
      for (int c = 0; c < components; ++c) {
        T mn = data[c], mx = data[c];
        for (std::size_t i = c; i < data.size(); i += components) {
          mn = std::min(mn, data[i]);
          mx = std::max(mx, data[i]);
        }
        lo.push_back(f32(mn));
        hi.push_back(f32(mx));
      }
      accessor["min"] = std::move(lo);
      accessor["max"] = std::move(hi);
    }
    accessors.push_back(std::move(accessor));
    return static_cast<int>(accessors.size()) - 1;
  }

  int add_times(const std::string& name, const std::vector<float>& times_s) {
    return add(name, times_s, kFloat, "SCALAR", 1, std::nullopt, true);  // glTF requires min/max on inputs
  }
  int add_vec3(const std::string& name, const std::vector<glm::vec3>& values) {
    std::vector<float> flat;
    for (const glm::vec3& v : values) flat.insert(flat.end(), {v.x, v.y, v.z});
    return add(name, flat, kFloat, "VEC3", 3, std::nullopt, false);
  }
  // glTF stores quaternions as x, y, z, w.
  int add_quats(const std::string& name, const std::vector<glm::quat>& values) {
    std::vector<float> flat;
    for (const glm::quat& q : values) flat.insert(flat.end(), {q.x, q.y, q.z, q.w});
    return add(name, flat, kFloat, "VEC4", 4, std::nullopt, false);
  }

  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

class AnimationWriter {
 public:
  AnimationWriter(std::string name, BufferWriter& buffer) : name_(std::move(name)), buffer_(buffer) {}

  void channel(int node, const char* path, const char* interpolation, int input, int output) {
    channels_.push_back({{"sampler", samplers_.size()}, {"target", {{"node", node}, {"path", path}}}});
    samplers_.push_back({{"input", input}, {"interpolation", interpolation}, {"output", output}});
  }
  void rotation(int node, const std::string& node_name, const char* interpolation, int input,
                const std::vector<glm::quat>& values) {
    channel(node, "rotation", interpolation, input, buffer_.add_quats(name_ + "/" + node_name + "/rotation", values));
  }
  Json json() const { return {{"name", name_}, {"channels", channels_}, {"samplers", samplers_}}; }

 private:
  std::string name_;
  BufferWriter& buffer_;
  Json channels_ = Json::array();
  Json samplers_ = Json::array();
};

// The walk's curves, phase 0 the passing pose (legs together, hips highest); at a quarter cycle the
// left leg is forward and the right arm swings with it. Angles in degrees before the variant's swing.
// Fitted so the lowest sole stays within a few millimetres of the ground (y = 0) through the cycle.
double hips_height(double p) { return 0.981 + 0.026 * std::cos(2.0 * p) + 0.004 * std::sin(2.0 * p); }
// A joint the walk turns: its name, axis and angle of phase.
struct WalkJoint {
  std::string name;
  glm::vec3 axis;
  double (*angle_deg)(double phase, double offset);
  double offset;
};
std::vector<WalkJoint> walk_joints() {
  // The pelvis turns toward the forward leg and the chest turns back against it.
  std::vector<WalkJoint> joints = {{"Hips", kAxisY, [](double p, double) { return -5.0 * std::sin(p); }, 0.0},
                                   {"Chest", kAxisY, [](double p, double) { return 8.0 * std::sin(p); }, 0.0}};
  // A negative turn about X swings a hanging limb forward (+Z); the right side runs half a cycle later.
  for (const char* s : {"_L", "_R"}) {
    const double offset = std::string(s) == "_L" ? 0.0 : kPi;
    auto thigh = [](double p, double o) { return -25.0 * std::sin(p + o); };
    // The knee bends most early in the swing, between the thigh furthest back and the passing pose.
    auto knee = [](double p, double o) { return 5.0 + 15.0 * (1.0 + std::cos(p + o - 5.9)); };
    auto foot = [](double p, double o) {
      return -0.5 * (-25.0 * std::sin(p + o) + 5.0 + 15.0 * (1.0 + std::cos(p + o - 5.9)));
    };
    joints.push_back({std::string("UpperLeg") + s, kAxisX, thigh, offset});
    joints.push_back({std::string("LowerLeg") + s, kAxisX, knee, offset});
    joints.push_back({std::string("Foot") + s, kAxisX, foot, offset});
  }
  for (const char* s : {"_L", "_R"}) {
    const double offset = std::string(s) == "_L" ? 0.0 : kPi;
    auto arm = [](double p, double o) { return 20.0 * std::sin(p + o); };
    auto elbow = [](double p, double o) { return -15.0 - 5.0 * (1.0 - std::sin(p + o)); };
    joints.push_back({std::string("UpperArm") + s, kAxisX, arm, offset});
    joints.push_back({std::string("LowerArm") + s, kAxisX, elbow, offset});
  }
  return joints;
}

// An in-place walk (the curves above).
Json build_walk(const Rig& rig, const Variant& variant, BufferWriter& buffer) {
  AnimationWriter anim("Walk", buffer);
  std::vector<float> times_s;
  for (int i = 0; i < kWalkKeys; ++i)
    times_s.push_back(variant.walk_duration_s * static_cast<float>(i) / (kWalkKeys - 1));
  const int input = buffer.add_times("Walk/time", times_s);

  // Key i % 24 makes the last key bit-identical to the first, as sin(2 pi) is not exactly 0.
  auto phase = [](int i) { return 2.0 * kPi * static_cast<double>(i % (kWalkKeys - 1)) / (kWalkKeys - 1); };
  std::vector<glm::vec3> hips_position;
  for (int i = 0; i < kWalkKeys; ++i)
    hips_position.push_back({0, static_cast<float>(variant.size * hips_height(phase(i))), 0});
  const int hips = rig.find("Hips");
  anim.channel(hips, "translation", "LINEAR", input, buffer.add_vec3("Walk/Hips/translation", hips_position));
  for (const WalkJoint& joint : walk_joints()) {
    std::vector<glm::quat> keys;
    for (int i = 0; i < kWalkKeys; ++i)
      keys.push_back(axis_angle(joint.axis, variant.swing * joint.angle_deg(phase(i), joint.offset)));
    anim.rotation(rig.find(joint.name), joint.name, "LINEAR", input, keys);
  }
  return anim.json();
}

// A piecewise-linear curve through (time, value) points, held outside them.
double piecewise(const std::vector<std::pair<double, double>>& points, double t) {
  if (t <= points.front().first) return points.front().second;
  for (std::size_t k = 1; k < points.size(); ++k)
    if (t <= points[k].first) {
      const auto [t0, v0] = points[k - 1];
      const auto [t1, v1] = points[k];
      return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
    }
  return points.back().second;
}

// A long take, as motion capture gives one (--take): standing in the passing pose for kTakeStand_s, then
// kTakeCycles walk cycles travelling forward (+Z) at kTakeSpeed, then standing where the walk ended and
// waving with the right arm. One LINEAR track per channel, every key on the take's 24 fps grid, so the
// walk's poses relative to the hips repeat exactly every kWalkDuration_s.
constexpr double kTakeStand_s = 1.0;
constexpr int kTakeCycles = 3;
constexpr double kTakeSpeed = 1.5;  // m/s: 1/16 m per key, exact in float
constexpr double kTakeWave_s = 1.5;
Json build_take(const Rig& rig, BufferWriter& buffer) {
  AnimationWriter anim("Take", buffer);
  const double walk_end_s = kTakeStand_s + kTakeCycles * kWalkDuration_s;
  const int keys = static_cast<int>(std::lround((walk_end_s + kTakeWave_s) * (kWalkKeys - 1)));
  std::vector<float> times_s;
  std::vector<double> phases;  // walk phase per key (0 while standing)
  for (int i = 0; i < keys + 1; ++i) {
    times_s.push_back(static_cast<float>(static_cast<double>(i) / (kWalkKeys - 1)));
    const int walk_key = i - static_cast<int>(kTakeStand_s * (kWalkKeys - 1));
    const bool walking = walk_key > 0 && walk_key < kTakeCycles * (kWalkKeys - 1);
    phases.push_back(walking ? 2.0 * kPi * static_cast<double>(walk_key % (kWalkKeys - 1)) / (kWalkKeys - 1) : 0.0);
  }
  const int input = buffer.add_times("Take/time", times_s);
  std::vector<glm::vec3> hips_position;
  for (int i = 0; i < keys + 1; ++i) {
    const double t = static_cast<double>(i) / (kWalkKeys - 1);
    const double travel = kTakeSpeed * std::clamp(t - kTakeStand_s, 0.0, walk_end_s - kTakeStand_s);
    hips_position.push_back({0, static_cast<float>(hips_height(phases[i])), static_cast<float>(travel)});
  }
  const int hips = rig.find("Hips");
  anim.channel(hips, "translation", "LINEAR", input, buffer.add_vec3("Take/Hips/translation", hips_position));
  // The wave, after the walk: arm out to the side, elbow bent, the hand waving, the head looking at it.
  const std::vector<std::pair<double, double>> arm = {{0.0, 0.0}, {0.4, -150.0}, {1.1, -150.0}, {1.5, 0.0}};
  const std::vector<std::pair<double, double>> elbow = {{0.0, 0.0}, {0.4, -25.0}, {1.1, -25.0}, {1.5, 0.0}};
  const std::vector<std::pair<double, double>> hand = {{0.4, 0.0},   {0.5, 30.0}, {0.6, -30.0}, {0.7, 30.0},
                                                       {0.8, -30.0}, {0.9, 30.0}, {1.0, -30.0}, {1.1, 0.0}};
  const std::vector<std::pair<double, double>> look = {{0.0, 0.0}, {0.4, 1.0}, {1.1, 1.0}, {1.5, 0.0}};
  auto waving = [&](int i) { return static_cast<double>(i) / (kWalkKeys - 1) - walk_end_s; };
  for (const WalkJoint& joint : walk_joints()) {
    std::vector<glm::quat> rotations;
    for (int i = 0; i < keys + 1; ++i) {
      glm::quat q = axis_angle(joint.axis, joint.angle_deg(phases[i], joint.offset));
      const double w = waving(i);
      if (joint.name == "UpperArm_R" && w > 0) q = axis_angle(kAxisZ, piecewise(arm, w)) * q;
      if (joint.name == "LowerArm_R" && w > 0) q = axis_angle(kAxisZ, piecewise(elbow, w)) * q;
      rotations.push_back(q);
    }
    anim.rotation(rig.find(joint.name), joint.name, "LINEAR", input, rotations);
  }
  std::vector<glm::quat> hand_keys, head_keys;
  for (int i = 0; i < keys + 1; ++i) {
    const double w = waving(i);
    hand_keys.push_back(axis_angle(kAxisZ, w > 0 ? piecewise(hand, w) : 0.0));
    const double l = w > 0 ? piecewise(look, w) : 0.0;
    head_keys.push_back(axis_angle(kAxisY, -30.0 * l) * axis_angle(kAxisX, -10.0 * l));
  }
  anim.rotation(rig.find("Hand_R"), "Hand_R", "LINEAR", input, hand_keys);
  anim.rotation(rig.find("Head"), "Head", "LINEAR", input, head_keys);
  return anim.json();
}

// The right arm rises out to the side (a negative turn about Z moves it toward -X), the hand
// waves, and the arm comes back down. The head snaps to look at the hand: that track is STEP.
Json build_wave(const Rig& rig, BufferWriter& buffer) {
  AnimationWriter anim("Wave", buffer);
  // The head's STEP track repeats its last value at 1.5 s so every Wave track spans the whole action.
  const std::vector<float> pose_times_s = {0.0f, 0.4f, 1.1f, kWaveDuration_s};
  const int pose_input = buffer.add_times("Wave/pose_time", pose_times_s);

  // CUBICSPLINE: each key is (in-tangent, value, out-tangent), tangents in units per second.
  // Tangents are the Catmull-Rom slope of the angle, so the raised arm drifts up toward vertical
  // while the hand waves instead of freezing.
  const std::vector<double> arm_deg = {0.0, -150.0, -150.0, 0.0};
  std::vector<glm::quat> arm_keys;
  for (std::size_t k = 0; k < arm_deg.size(); ++k) {
    double slope_deg_per_s = 0.0;
    if (k > 0 && k + 1 < arm_deg.size())
      slope_deg_per_s = (arm_deg[k + 1] - arm_deg[k - 1]) / (pose_times_s[k + 1] - pose_times_s[k - 1]);
    // d/dt of (0, 0, sin(a/2), cos(a/2)) is (a'/2) (0, 0, cos(a/2), -sin(a/2)).
    const double half = rad(arm_deg[k]) / 2.0;
    const double s = rad(slope_deg_per_s) / 2.0;
    const glm::quat tangent =
        quat_xyzw(0.0f, 0.0f, static_cast<float>(s * std::cos(half)), static_cast<float>(-s * std::sin(half)));
    arm_keys.insert(arm_keys.end(), {tangent, axis_angle(kAxisZ, arm_deg[k]), tangent});
  }
  anim.rotation(rig.find("UpperArm_R"), "UpperArm_R", "CUBICSPLINE", pose_input, arm_keys);

  std::vector<glm::quat> elbow_keys;
  for (double a : {0.0, -25.0, -25.0, 0.0}) elbow_keys.push_back(axis_angle(kAxisZ, a));
  anim.rotation(rig.find("LowerArm_R"), "LowerArm_R", "LINEAR", pose_input, elbow_keys);

  const std::vector<float> hand_times_s = {0.0f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f, 1.0f, 1.1f, kWaveDuration_s};
  const std::vector<double> hand_deg = {0.0, 0.0, 30.0, -30.0, 30.0, -30.0, 30.0, -30.0, 0.0, 0.0};
  std::vector<glm::quat> hand_keys;
  for (double a : hand_deg) hand_keys.push_back(axis_angle(kAxisZ, a));
  anim.rotation(rig.find("Hand_R"), "Hand_R", "LINEAR", buffer.add_times("Wave/hand_time", hand_times_s), hand_keys);

  // Turning right is negative about Y (+Z toward -X); looking up is negative about X.
  const glm::quat look = axis_angle(kAxisY, -30.0) * axis_angle(kAxisX, -10.0);
  const glm::quat ahead = quat_xyzw(0, 0, 0, 1);
  anim.rotation(rig.find("Head"), "Head", "STEP", pose_input, {ahead, look, ahead, ahead});
  return anim.json();
}

enum class Animations { kWalkAndWave, kTake };

// The accessors of a character's skinned mesh, named after the character.
struct MeshAccessors {
  int position = -1;
  int normal = -1;
  int joints = -1;
  int weights = -1;
  int indices = -1;
};

MeshAccessors add_mesh(BufferWriter& buffer, const std::string& name, const MeshData& mesh) {
  MeshAccessors a;
  a.position = buffer.add(name + "/POSITION", mesh.positions, kFloat, "VEC3", 3, kArrayBuffer, true);
  a.normal = buffer.add(name + "/NORMAL", mesh.normals, kFloat, "VEC3", 3, kArrayBuffer, false);
  a.joints = buffer.add(name + "/JOINTS_0", mesh.joints, kUnsignedByte, "VEC4", 4, kArrayBuffer, false);
  a.weights = buffer.add(name + "/WEIGHTS_0", mesh.weights, kFloat, "VEC4", 4, kArrayBuffer, false);
  a.indices = buffer.add(name + "/indices", mesh.indices, kUnsignedShort, "SCALAR", 1, kElementArrayBuffer, false);
  return a;
}

int add_inverse_binds(BufferWriter& buffer, const std::string& name, const std::vector<glm::mat4>& matrices) {
  std::vector<float> flat;
  for (const glm::mat4& m : matrices)
    flat.insert(flat.end(), glm::value_ptr(m), glm::value_ptr(m) + 16);  // column-major, as glTF
  return buffer.add(name + "/inverseBindMatrices", flat, kFloat, "MAT4", 16, std::nullopt, false);
}

// A sample character's document around its buffer: `nodes` holds the skeleton (its root `root`, the
// scene's first node); the skinned mesh node, named `name` as its mesh, material (`name`_Clay) and
// skin (`name`_Skin) are, is appended as a scene root beside the skeleton, where parent transforms
// would not move it anyway. `animations` null: none.
struct Character {
  std::string name;
  Json nodes;
  int root = 0;
  int skeleton = 0;
  Json skin_joints;
  MeshAccessors mesh;
  int inverse_binds = -1;
  Json base_color;
  Json animations;
};

Json character_document(Character c, const Variant& variant, BufferWriter& buffer) {
  const std::size_t mesh_node = c.nodes.size();
  c.nodes.push_back({{"name", c.name}, {"mesh", 0}, {"skin", 0}});
  Json doc;
  doc["asset"] = {{"version", "2.0"},
                  {"generator", "anim-tools make-sample-rig"},
                  {"copyright", "anim-tools project, CC0 1.0 Universal (public domain dedication)"}};
  if (variant.number != 0) doc["asset"]["extras"] = {{"variant", variant.number}};
  doc["scene"] = 0;
  doc["scenes"] = Json::array({{{"name", "Scene"}, {"nodes", {c.root, mesh_node}}}});
  doc["nodes"] = std::move(c.nodes);
  const MeshAccessors& m = c.mesh;
  doc["meshes"] = Json::array(
      {{{"name", c.name},
        {"primitives",
         Json::array(
             {{{"attributes",
                {{"POSITION", m.position}, {"NORMAL", m.normal}, {"JOINTS_0", m.joints}, {"WEIGHTS_0", m.weights}}},
               {"indices", m.indices},
               {"material", 0}}})}}});
  doc["materials"] = Json::array(
      {{{"name", c.name + "_Clay"},
        {"pbrMetallicRoughness",
         {{"baseColorFactor", std::move(c.base_color)}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.75}}},
        {"extras", {{"anim_tools_sample", true}, {"note", "extras must survive every tool"}}}}});
  doc["skins"] = Json::array({{{"name", c.name + "_Skin"},
                               {"inverseBindMatrices", c.inverse_binds},
                               {"skeleton", c.skeleton},
                               {"joints", std::move(c.skin_joints)}}});
  if (!c.animations.is_null()) doc["animations"] = std::move(c.animations);
  doc["accessors"] = std::move(buffer.accessors);
  doc["bufferViews"] = std::move(buffer.buffer_views);
  doc["buffers"] =
      Json::array({{{"byteLength", buffer.bytes().size()},
                    {"uri", "data:application/octet-stream;base64," + anim::base64_encode(buffer.bytes())}}});
  return doc;
}

Json build_document(const Variant& variant, Animations which) {
  const Rig rig = build_rig(variant);
  const auto& parts = rig.parts();
  BufferWriter buffer;
  Character c;
  c.name = "Walker";
  c.mesh = add_mesh(buffer, c.name, build_mesh(rig));
  std::vector<glm::mat4> inverse_binds;
  for (std::size_t j = 0; j < parts.size(); ++j)
    inverse_binds.push_back(glm::translate(glm::mat4(1.0f), -rig.world_position(static_cast<int>(j))));
  c.inverse_binds = add_inverse_binds(buffer, c.name, inverse_binds);
  c.animations = which == Animations::kTake ? Json::array({build_take(rig, buffer)})
                                            : Json::array({build_walk(rig, variant, buffer), build_wave(rig, buffer)});

  c.nodes = Json::array();
  c.skin_joints = Json::array();
  for (std::size_t j = 0; j < parts.size(); ++j) {
    Json node = {{"name", parts[j].name}};
    const std::vector<int> kids = rig.children(static_cast<int>(j));
    if (!kids.empty()) node["children"] = kids;
    node["translation"] = vec3_json(parts[j].translation);
    c.nodes.push_back(std::move(node));
    c.skin_joints.push_back(j);
  }
  c.root = 0;
  c.skeleton = rig.find("Hips");
  c.base_color = {0.75, 0.5, 0.375, 1.0};
  return character_document(std::move(c), variant, buffer);
}

// A float32 for the JSON from a double whose exact value is 0 or far from it: rounding noise below
// 1e-9 (a turn's component that is zero in exact arithmetic) is 0, and there is no -0.
float clean(double v) { return static_cast<float>(std::abs(v) < 1e-9 ? 0.0 : v) + 0.0f; }

glm::dquat dquat_xyzw(double x, double y, double z, double w) {
  glm::dquat d;  // by member, as quat_xyzw
  d.x = x;
  d.y = y;
  d.z = z;
  d.w = w;
  return d;
}

glm::dquat to_double(const glm::quat& q) { return dquat_xyzw(q.x, q.y, q.z, q.w); }

// The shortest turn that takes +Y to the unit vector d; straight down is half a turn about Z.
glm::dquat turn_from_y(glm::dvec3 d) {
  if (d.y < -1.0 + 1e-12) return dquat_xyzw(0, 0, 1, 0);
  const glm::dvec4 q = glm::normalize(glm::dvec4(d.z, 0.0, -d.x, 1.0 + d.y));  // (cross(Y, d), 1 + dot(Y, d))
  return dquat_xyzw(q.x, q.y, q.z, q.w);
}

// A rig's rest pose with bone axes, as Blender and Mixamo export: every joint's local +Y points along its
// bone, towards its first child (a leaf: along its `tail`), and its rest rotation is the shortest turn
// from its parent's axis to there (no roll about the bone). A first child's translation is then
// (0, length, 0); the others are expressed in the parent's turned frame. Node rotations and translations
// are float32 values; the bind matrices (each joint's rest transform in the rig's space) are computed
// from them in double, so node TRS and inverse bind matrices agree to float precision.
struct BonePose {
  std::vector<glm::quat> rotation;     // local
  std::vector<glm::vec3> translation;  // local
  std::vector<glm::dmat4> bind;        // in the rig's space
};

BonePose bone_axis_pose(const Rig& rig) {
  const auto& parts = rig.parts();
  BonePose pose;
  std::vector<glm::dquat> design_turn;  // the exact turns of the design, for the next joint's directions
  for (std::size_t j = 0; j < parts.size(); ++j) {
    const Part& part = parts[j];
    const int p = part.parent;
    const glm::dquat parent_turn = p >= 0 ? design_turn[p] : dquat_xyzw(0, 0, 0, 1);
    const std::vector<int> kids = rig.children(static_cast<int>(j));
    const glm::dvec3 bone = kids.empty() ? glm::dvec3(part.tail) : glm::dvec3(parts[kids[0]].translation);
    const glm::dquat turn = turn_from_y(glm::normalize(glm::inverse(parent_turn) * bone));
    design_turn.push_back(parent_turn * turn);
    const glm::quat local = quat_xyzw(clean(turn.x), clean(turn.y), clean(turn.z), clean(turn.w));
    pose.rotation.push_back(local);

    const glm::dvec3 offset(part.translation);
    const bool first_child = p >= 0 && rig.children(p).front() == static_cast<int>(j);
    const glm::dvec3 t = first_child ? glm::dvec3(0, glm::length(offset), 0) : glm::inverse(parent_turn) * offset;
    pose.translation.push_back({clean(t.x), clean(t.y), clean(t.z)});

    const glm::dmat4 to_parent =
        glm::translate(glm::dmat4(1.0), glm::dvec3(pose.translation.back())) * glm::mat4_cast(to_double(local));
    pose.bind.push_back(p >= 0 ? pose.bind[p] * to_parent : to_parent);
  }
  return pose;
}

// The inverse of a rest transform (a turn and a move), as float32 values.
glm::mat4 inverse_rigid(const glm::dmat4& m) {
  const glm::dmat3 turn_back = glm::transpose(glm::dmat3(m));
  glm::dmat4 inverse(turn_back);
  inverse[3] = glm::dvec4(-(turn_back * glm::dvec3(m[3])), 1.0);
  glm::mat4 out(1.0f);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[c][r] = clean(inverse[c][r]);
  return out;
}

// Mixamo's units: an Armature node scaled 0.01 (as float32, as Blender writes it) holds the joints and
// the mesh in centimetres.
constexpr float kCentimetre_m = 0.01f;

// samples/mannequin.gltf: the character anim-retarget plays motion on (no animation). The skinned mesh
// node is a scene root beside the Armature; its vertices are in the Armature's centimetres, and each
// inverse bind matrix is the inverse of its joint's rest transform in the Armature's space, so joint
// world * inverse bind is the Armature's scale: the bound mesh is in metres in the world.
Json build_mannequin() {
  const Rig rig = build_mannequin_rig();
  const auto& parts = rig.parts();
  const BonePose pose = bone_axis_pose(rig);
  BufferWriter buffer;
  Character c;
  c.name = "Mannequin";
  c.mesh = add_mesh(buffer, c.name, build_mesh(rig));
  std::vector<glm::mat4> inverse_binds;
  for (const glm::dmat4& bind : pose.bind) inverse_binds.push_back(inverse_rigid(bind));
  c.inverse_binds = add_inverse_binds(buffer, c.name, inverse_binds);

  // Node 0 is the Armature, joint j node j + 1: the skin's joint indices are not node indices.
  const int hips = rig.find("mixamorig:Hips");
  const float s = kCentimetre_m;
  c.nodes = Json::array({{{"name", "Armature"}, {"children", {hips + 1}}, {"scale", vec3_json({s, s, s})}}});
  c.skin_joints = Json::array();
  for (std::size_t j = 0; j < parts.size(); ++j) {
    Json node = {{"name", parts[j].name}};
    std::vector<int> kids = rig.children(static_cast<int>(j));
    for (int& kid : kids) ++kid;
    if (!kids.empty()) node["children"] = kids;
    const glm::quat& q = pose.rotation[j];
    if (q != quat_xyzw(0, 0, 0, 1)) node["rotation"] = Json::array({f32(q.x), f32(q.y), f32(q.z), f32(q.w)});
    node["translation"] = vec3_json(pose.translation[j]);
    c.nodes.push_back(std::move(node));
    c.skin_joints.push_back(j + 1);
  }
  c.root = 0;
  c.skeleton = hips + 1;
  c.base_color = {0.5, 0.5625, 0.625, 1.0};
  return character_document(std::move(c), make_variant(0), buffer);
}

// A --variant value: decimal digits only, 0 to kMaxVariant.
std::optional<long> parse_variant(const std::string& text) {
  if (text.empty() || text.size() > 7 || text.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  const long n = std::stol(text);
  return n <= kMaxVariant ? std::optional<long>(n) : std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  const bool help = args.size() == 1 && (args[0] == "-h" || args[0] == "--help");
  std::optional<long> variant = 0;
  Animations which = Animations::kWalkAndWave;
  bool bvh = false;
  bool mannequin = false;
  if (args.size() == 2 && args[0] == "--bvh") {
    bvh = true;
    args.erase(args.begin());
  } else if (args.size() == 2 && args[0] == "--mannequin") {
    mannequin = true;
    args.erase(args.begin());
  } else if (args.size() == 2 && args[0] == "--take") {
    which = Animations::kTake;
    args.erase(args.begin());
  } else if (args.size() == 3 && args[0] == "--variant") {
    variant = parse_variant(args[1]);
    args.erase(args.begin(), args.begin() + 2);
  }
  if (help || args.size() != 1 || !variant) {
    (help ? std::cout : std::cerr)
        << "usage: make-sample-rig [--variant N | --take | --mannequin] OUTPUT.gltf | --bvh OUTPUT.bvh\n"
           "Writes the anim-tools sample walker (glTF 2.0, buffer embedded); `-` is stdout.\n"
           "--variant N (1 to 1000000): the same rig with other proportions, walk length and swing\n"
           "(for batch tests and benchmarks); 0, the default, is samples/walker.gltf.\n"
           "--take: the same rig with one long animation, Take (stand, walk 3 cycles forward, wave):\n"
           "samples/walker_take.gltf, the input of anim-clip and anim-root's examples.\n"
           "--mannequin: a second character, no animation (samples/mannequin.gltf, anim-retarget's\n"
           "target): Mixamo names (mixamorig:), an Armature scaled 0.01 over centimetres, bone axes\n"
           "along the bones, other proportions, bound in a T-pose.\n"
           "--bvh: a motion-capture take as BVH (samples/mocap.bvh, anim-import's example): 21 joints\n"
           "in centimetres, every joint ZXY, 3 s at 30 fps (samples/bvh_sample.h).\n"
           "Exit codes: 0 ok, 2 usage, 3 I/O.\n";
    return help ? kExitOk : kExitUsage;
  }
  std::string text;
  if (bvh)
    text = anim::samples::write_bvh(anim::samples::chain_take(21, 90, 30.0, 100.0));
  else
    text = (mannequin ? build_mannequin() : build_document(make_variant(*variant), which)).dump(1) + "\n";
  const std::string output = args[0];
  if (output == "-") {
    std::cout << text << std::flush;
    return std::cout ? kExitOk : kExitIo;
  }
  // Written beside the target and renamed, so a failed run leaves no half-written file.
  const std::string temp = output + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) {
      std::cerr << "make-sample-rig: error: " << output << ": cannot write\n";
      std::remove(temp.c_str());
      return kExitIo;
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, output, ec);
  if (ec) {
    std::cerr << "make-sample-rig: error: " << output << ": " << ec.message() << "\n";
    std::remove(temp.c_str());
    return kExitIo;
  }
  return kExitOk;
}
