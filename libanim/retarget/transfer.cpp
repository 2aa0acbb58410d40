// Rig frames and the per-instant world-space transfer.
#include "libanim/retarget/transfer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <glm/gtx/quaternion.hpp>

#include "libanim/fk/local_to_world.h"

namespace anim {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

double angle_between_deg(const glm::dquat& a, const glm::dquat& b) {
  const double d = std::min(1.0, std::fabs(glm::dot(a, b)));
  return 2.0 * std::acos(d) * kDegPerRad;
}

// The nearest of the 24 rotations that map axes onto axes, and its angle from q.
std::pair<glm::dquat, double> nearest_axis_rotation(const glm::dquat& q) {
  glm::dquat best{1.0, 0.0, 0.0, 0.0};
  double best_deg = 360.0;
  const std::array<std::array<int, 3>, 6> perms = {{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      glm::dmat3 m(0.0);
      for (int c = 0; c < 3; ++c) m[c][p[static_cast<std::size_t>(c)]] = (signs >> c & 1) ? -1.0 : 1.0;
      if (glm::determinant(m) < 0) continue;
      const glm::dquat candidate = glm::quat_cast(m);
      if (const double deg = angle_between_deg(q, candidate); deg < best_deg) {
        best_deg = deg;
        best = candidate;
      }
    }
  return {best, best_deg};
}

glm::dvec3 dvec(const glm::vec3& v) { return glm::dvec3(v); }

}  // namespace

glm::dquat world_rotation(const glm::mat4& m) {
  glm::dmat3 r(m);
  for (int c = 0; c < 3; ++c) {
    const double l = glm::length(r[c]);
    if (l > 0) r[c] /= l;
  }
  return glm::normalize(glm::quat_cast(r));
}

glm::vec3 world_position(const glm::mat4& m) { return glm::vec3(m[3]); }

std::optional<RigFrame> rig_frame(const glm::vec3& hips, const glm::vec3& head, const glm::vec3& left_thigh,
                                  const glm::vec3& right_thigh, const std::optional<glm::vec3>& forward) {
  glm::dvec3 up = dvec(head) - dvec(hips);
  const double height = glm::length(up);
  if (!(height > 0) || !std::isfinite(height)) return std::nullopt;
  up /= height;
  glm::dvec3 left, front;
  if (forward) {
    front = dvec(*forward) - glm::dot(dvec(*forward), up) * up;
    if (!(glm::length(front) > 1e-3)) return std::nullopt;
    front = glm::normalize(front);
    left = glm::cross(up, front);
  } else {
    left = dvec(left_thigh) - dvec(right_thigh);
    left -= glm::dot(left, up) * up;
    if (!(glm::length(left) > 1e-3 * height)) return std::nullopt;
    left = glm::normalize(left);
    front = glm::cross(left, up);
  }
  const glm::dmat3 m(left, up, front);
  const glm::dquat measured = glm::normalize(glm::quat_cast(m));
  const auto [axis, deg] = nearest_axis_rotation(measured);
  RigFrame frame;
  frame.snap_deg = deg;
  frame.snapped = deg <= kFrameSnap_deg;
  frame.rotation = frame.snapped ? axis : measured;
  return frame;
}

Transfer::Transfer(TransferSetup setup) : setup_(std::move(setup)) {
  const std::size_t nodes = setup_.target_parents.size();
  order_ = parents_first(setup_.target_parents);
  bone_of_.assign(nodes, -1);
  for (std::size_t b = 0; b < setup_.bones.size(); ++b)
    bone_of_[static_cast<std::size_t>(setup_.bones[b].target)] = static_cast<int>(b);
  const glm::dquat f = setup_.frame;
  for (const RetargetBone& bone : setup_.bones) {
    const glm::mat4& s_rest = setup_.source_rest_world[static_cast<std::size_t>(bone.source)];
    const glm::mat4& t_rest = setup_.target_rest_world[static_cast<std::size_t>(bone.target)];
    glm::dquat swing{1.0, 0.0, 0.0, 0.0};
    if (setup_.align_rest && bone.target_end >= 0 && bone.source_end >= 0) {
      const glm::dvec3 ds =
          f * (dvec(world_position(setup_.source_rest_world[static_cast<std::size_t>(bone.source_end)])) -
               dvec(world_position(s_rest)));
      const glm::dvec3 dt = dvec(world_position(setup_.target_rest_world[static_cast<std::size_t>(bone.target_end)])) -
                            dvec(world_position(t_rest));
      if (glm::length(ds) > 0 && glm::length(dt) > 0) swing = glm::rotation(glm::normalize(ds), glm::normalize(dt));
    }
    swing_deg_.push_back(angle_between_deg(swing, glm::dquat(1.0, 0.0, 0.0, 0.0)));
    offset_.push_back(glm::inverse(world_rotation(s_rest)) * glm::inverse(f) * glm::inverse(swing) *
                      world_rotation(t_rest));
    const int parent = setup_.target_parents[static_cast<std::size_t>(bone.target)];
    const int parent_bone = parent >= 0 ? bone_of_[static_cast<std::size_t>(parent)] : -1;
    source_parent_of_bone_.push_back(parent_bone >= 0 ? setup_.bones[static_cast<std::size_t>(parent_bone)].source
                                                      : -1);
  }
}

void Transfer::pose(const std::vector<glm::mat4>& source_world, std::vector<Transform>& local) {
  local = setup_.target_local;
  world_.resize(local.size());
  const glm::dquat f = setup_.frame;
  for (const int node : order_) {
    const std::size_t k = static_cast<std::size_t>(node);
    const int parent = setup_.target_parents[k];
    const glm::mat4 parent_world = parent >= 0 ? world_[static_cast<std::size_t>(parent)] : glm::mat4(1.0f);
    const int b = bone_of_[k];
    if (b >= 0) {
      const RetargetBone& bone = setup_.bones[static_cast<std::size_t>(b)];
      const std::size_t s = static_cast<std::size_t>(bone.source);
      const glm::dquat world = f * world_rotation(source_world[s]) * offset_[static_cast<std::size_t>(b)];
      const glm::dquat parent_rotation = parent >= 0 ? world_rotation(parent_world) : glm::dquat(1.0, 0.0, 0.0, 0.0);
      local[k].rotation = glm::quat(glm::normalize(glm::inverse(parent_rotation) * world));
      std::optional<glm::dvec3> position;
      if (node == setup_.target_hips) {
        const std::size_t h = static_cast<std::size_t>(setup_.source_hips);
        const glm::dvec3 travel =
            dvec(world_position(source_world[h])) - dvec(world_position(setup_.source_rest_world[h]));
        position = dvec(world_position(setup_.target_rest_world[k])) + setup_.hips_scale * (f * travel);
      } else if (setup_.all_translations && source_parent_of_bone_[static_cast<std::size_t>(b)] >= 0) {
        const std::size_t sp = static_cast<std::size_t>(source_parent_of_bone_[static_cast<std::size_t>(b)]);
        position = dvec(world_position(parent_world)) +
                   f * (dvec(world_position(source_world[s])) - dvec(world_position(source_world[sp])));
      }
      if (position)
        local[k].translation = glm::vec3(glm::inverse(glm::dmat4(parent_world)) * glm::dvec4(*position, 1.0));
    }
    world_[k] = parent_world * to_matrix(local[k]);
  }
}

double Transfer::direction_difference_deg(std::size_t b, const std::vector<glm::mat4>& source_world) const {
  const RetargetBone& bone = setup_.bones[b];
  if (bone.target_end < 0 || bone.source_end < 0) return -1;
  const glm::dvec3 dt = dvec(world_position(world_[static_cast<std::size_t>(bone.target_end)])) -
                        dvec(world_position(world_[static_cast<std::size_t>(bone.target)]));
  const glm::dvec3 ds = setup_.frame * (dvec(world_position(source_world[static_cast<std::size_t>(bone.source_end)])) -
                                        dvec(world_position(source_world[static_cast<std::size_t>(bone.source)])));
  if (!(glm::length(dt) > 0) || !(glm::length(ds) > 0)) return -1;
  return std::acos(std::clamp(glm::dot(glm::normalize(dt), glm::normalize(ds)), -1.0, 1.0)) * kDegPerRad;
}

}  // namespace anim
