// The neutral result of every motion importer (BVH today): a skeleton and one take sampled on a
// regular frame grid, in the file's own units, before anything becomes glTF (libanim/ops/import).
// Invariants: joints are stored parent before child (parent < own index, -1 for a root); rotations[j]
// is empty or holds frames unit quaternions (x, y, z, w), each in the hemisphere of the one before;
// translations[j] is empty or holds frames positions (x, y, z) that replace the joint's offset.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace anim {

struct ImportedJoint {
  std::string name;
  int parent = -1;
  glm::dvec3 offset{0.0};  // rest translation in the parent's frame, file units
  bool end_site = false;   // a leaf the format gives only for its length (BVH's End Site)
};

struct ImportedMotion {
  std::vector<ImportedJoint> joints;
  std::size_t frames = 0;
  double frame_time_s = 0.0;                     // frame k is at k * frame_time_s
  std::vector<std::vector<float>> rotations;     // per joint: empty, or 4 * frames floats
  std::vector<std::vector<float>> translations;  // per joint: empty, or 3 * frames floats (file units)
};

// The largest extent (x, y or z) of the box around every joint's rest-pose position (offsets only),
// in file units: what the units rule of ops/import calls the skeleton's height.
double rest_height(const ImportedMotion& motion);

}  // namespace anim
