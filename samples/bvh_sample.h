// Generated BVH files: the sample take (samples/walker.bvh, written by make-sample-rig --bvh), the
// long take of the import benchmark, and the tests' files with every channel order; plus the world
// joint positions of such a file computed independently of libanim (4x4 matrices in double, one per
// channel), the round-trip tests' expectation.
// Invariants: joints are listed in the order the file declares them (a depth-first walk: each joint
// after its parent, before the next of the parent's later children); every value is written with 6
// decimals and the expectation uses the written value, so both read the same numbers.
#pragma once

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace anim::samples {

struct BvhJointSpec {
  std::string name;
  int parent = -1;
  glm::dvec3 offset{0.0};
  std::vector<std::string> channels;  // "Xposition" ... "Zrotation", in file order
  glm::dvec3 swing_deg{0.0};          // rotation amplitude about x, y, z
  glm::dvec3 sway{0.0};               // position amplitude along x, y, z (file units)
  glm::dvec3 travel_per_s{0.0};       // position drift along x, y, z (file units per second)
  double phase = 0;                   // radians
  bool end_site = false;              // a leaf: writes End Site { OFFSET end_offset }
  glm::dvec3 end_offset{0.0};
};

struct BvhSpec {
  std::vector<BvhJointSpec> joints;
  std::size_t frames = 0;
  double frame_time_s = 1.0 / 30.0;
  double cycle_s = 1.0;  // period of the swings
  bool crlf = false;     // "\r\n" line ends
  bool tabs = false;     // tab indentation and separators
};

// Channel c of joint j at frame f, rounded to the 6 decimals write_bvh prints.
inline double bvh_value(const BvhSpec& spec, std::size_t f, std::size_t j, std::size_t c) {
  const BvhJointSpec& joint = spec.joints[j];
  const std::string& name = joint.channels[c];
  const int axis = name[0] - 'X';
  const double t = static_cast<double>(f) * spec.frame_time_s;
  const double w = 2.0 * 3.14159265358979323846 / spec.cycle_s;
  double v = 0;
  if (name.find("rotation") != std::string::npos)
    v = joint.swing_deg[axis] * std::sin(w * t + joint.phase + 0.9 * axis);
  else
    v = joint.travel_per_s[axis] * t + joint.sway[axis] * std::sin(2.0 * w * t + joint.phase + axis);
  v = std::round(v * 1e6) / 1e6;
  return v == 0 ? 0.0 : v;
}

namespace detail {
inline std::string number_text(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}
inline std::vector<int> children_of(const BvhSpec& spec, int parent) {
  std::vector<int> out;
  for (std::size_t j = 0; j < spec.joints.size(); ++j)
    if (spec.joints[j].parent == parent) out.push_back(static_cast<int>(j));
  return out;
}
inline void write_joint(const BvhSpec& spec, int j, int depth, std::string& out) {
  const std::string nl = spec.crlf ? "\r\n" : "\n";
  const std::string sep = spec.tabs ? "\t" : " ";
  const std::string in(static_cast<std::size_t>(depth), spec.tabs ? '\t' : ' ');
  const std::string in2 = in + (spec.tabs ? "\t" : "  ");
  const BvhJointSpec& joint = spec.joints[static_cast<std::size_t>(j)];
  const auto offset_line = [&](const glm::dvec3& o) {
    return "OFFSET" + sep + number_text(o.x) + sep + number_text(o.y) + sep + number_text(o.z) + nl;
  };
  out += in + (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + nl + in + "{" + nl;
  out += in2 + offset_line(joint.offset);
  out += in2 + "CHANNELS" + sep + std::to_string(joint.channels.size());
  for (const std::string& c : joint.channels) out += sep + c;
  out += nl;
  for (const int child : children_of(spec, j)) write_joint(spec, child, depth + 2, out);
  if (joint.end_site)
    out += in2 + "End Site" + nl + in2 + "{" + nl + in2 + "  " + offset_line(joint.end_offset) + in2 + "}" + nl;
  out += in + "}" + nl;
}
}  // namespace detail

// The file's text.
inline std::string write_bvh(const BvhSpec& spec) {
  const std::string nl = spec.crlf ? "\r\n" : "\n";
  const std::string sep = spec.tabs ? "\t" : " ";
  std::string out = "HIERARCHY" + nl;
  for (const int root : detail::children_of(spec, -1)) detail::write_joint(spec, root, 0, out);
  out += "MOTION" + nl + "Frames: " + std::to_string(spec.frames) + nl;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.9g", spec.frame_time_s);
  out += "Frame Time: " + std::string(buf) + nl;
  for (std::size_t f = 0; f < spec.frames; ++f) {
    bool first = true;
    for (std::size_t j = 0; j < spec.joints.size(); ++j)
      for (std::size_t c = 0; c < spec.joints[j].channels.size(); ++c) {
        if (!first) out += sep;
        out += detail::number_text(bvh_value(spec, f, j, c));
        first = false;
      }
    out += nl;
  }
  return out;
}

// World position of every joint (and "<joint>_end" for each End Site) at frame f, by name: each joint
// at translate(OFFSET + its position channels) * (one rotation matrix per rotation channel, in file
// order) in its parent's frame.
inline std::map<std::string, glm::dvec3> bvh_world_positions(const BvhSpec& spec, std::size_t f, double scale = 1) {
  std::map<std::string, glm::dvec3> out;
  std::vector<glm::dmat4> world(spec.joints.size());
  for (std::size_t j = 0; j < spec.joints.size(); ++j) {
    const BvhJointSpec& joint = spec.joints[j];
    glm::dvec3 position = joint.offset * scale;
    glm::dmat4 rotation(1.0);
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      const double v = bvh_value(spec, f, j, c);
      const int axis = joint.channels[c][0] - 'X';
      if (joint.channels[c].find("rotation") != std::string::npos) {
        glm::dvec3 a(0.0);
        a[axis] = 1.0;
        rotation = rotation * glm::rotate(glm::dmat4(1.0), glm::radians(v), a);
      } else {
        position[axis] += v * scale;
      }
    }
    const glm::dmat4 parent = joint.parent >= 0 ? world[static_cast<std::size_t>(joint.parent)] : glm::dmat4(1.0);
    world[j] = parent * glm::translate(glm::dmat4(1.0), position) * rotation;
    out[joint.name] = glm::dvec3(world[j][3]);
    if (joint.end_site) out[joint.name + "_end"] = glm::dvec3(world[j] * glm::dvec4(joint.end_offset * scale, 1.0));
  }
  return out;
}

// A skeleton of `joints` joints (at least 6): a root with position channels, then five chains
// (spine, two arms, two legs) taking the rest in turn, each ending in an End Site; every joint ZXY.
// About 1.7 units tall times `unit` (100 gives centimetres).
inline BvhSpec chain_take(std::size_t joints, std::size_t frames, double fps, double unit) {
  BvhSpec spec;
  spec.frames = frames;
  spec.frame_time_s = 1.0 / fps;
  const std::vector<std::string> zxy = {"Zrotation", "Xrotation", "Yrotation"};
  BvhJointSpec root{"Hips", -1, glm::dvec3(0.0), {"Xposition", "Yposition", "Zposition"}, glm::dvec3(4, 10, 3)};
  root.channels.insert(root.channels.end(), zxy.begin(), zxy.end());
  root.sway = glm::dvec3(0.02, 0.03, 0.0) * unit;
  root.travel_per_s = glm::dvec3(0.0, 0.0, 1.2) * unit;
  root.offset = glm::dvec3(0.0, 1.0, 0.0) * unit;
  std::vector<BvhJointSpec> chains[5];
  const glm::dvec3 step[5] = {{0, 0.14, 0}, {0.12, 0, 0}, {-0.12, 0, 0}, {0, -0.18, 0.01}, {0, -0.18, -0.01}};
  for (std::size_t i = 1; i < joints; ++i) {
    const std::size_t chain = (i - 1) % 5;
    BvhJointSpec j{"C" + std::to_string(chain) + "_" + std::to_string(chains[chain].size()), 0, step[chain] * unit,
                   zxy};
    j.swing_deg = glm::dvec3(25 + 5 * (i % 3), 10, 15 + 3 * (i % 4));
    j.phase = 0.37 * static_cast<double>(i);
    chains[chain].push_back(j);
  }
  spec.joints.push_back(root);
  for (auto& chain : chains) {
    for (std::size_t k = 0; k < chain.size(); ++k) {
      chain[k].parent = k == 0 ? 0 : static_cast<int>(spec.joints.size() - 1);
      if (k + 1 == chain.size()) {
        chain[k].end_site = true;
        chain[k].end_offset = chain[k].offset * 0.5;
      }
      spec.joints.push_back(chain[k]);
    }
  }
  return spec;
}

}  // namespace anim::samples
