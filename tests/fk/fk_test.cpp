// FK rotation spaces: converting a world, model, parent or local rotation into the joint's parent space.
#include "libanim/fk/fk.h"

#include <random>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "libanim/math/transform.h"
#include "support/near.h"

namespace anim {
namespace {

glm::quat random_unit(std::mt19937& rng) {
  std::normal_distribution<float> n(0, 1);
  return glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
}

TEST(Fk, EachSpaceComposesTheRotationWithTheStartRotationInThatSpace) {
  std::mt19937 rng(11);
  for (int i = 0; i < 200; ++i) {
    JointFrames f{random_unit(rng), random_unit(rng)};
    const glm::quat local = random_unit(rng), q = random_unit(rng);
    const glm::quat world_before = f.parent_world * local;
    // world: the joint's world rotation becomes q * before
    EXPECT_TRUE(test::quat_equal_up_to_sign(f.parent_world * turn_local(local, q, RotationSpace::kWorld, f),
                                            q * world_before, 1e-5f));
    // model: the rotation relative to the model frame becomes q * before
    const glm::quat model_before = glm::inverse(f.model_world) * world_before;
    EXPECT_TRUE(test::quat_equal_up_to_sign(
        glm::inverse(f.model_world) * f.parent_world * turn_local(local, q, RotationSpace::kModel, f), q * model_before,
        1e-5f));
    EXPECT_TRUE(test::quat_equal_up_to_sign(turn_local(local, q, RotationSpace::kParent, f), q * local, 1e-5f));
    EXPECT_TRUE(test::quat_equal_up_to_sign(turn_local(local, q, RotationSpace::kLocal, f), local * q, 1e-5f));
  }
}

// The frames' full linear parts, not their rotation parts, define what a turn in world or model
// space means: the joint's world linear part L becomes Q * L, computed here with plain matrices
// (Q conjugated by the frame's matrix), independently of the quaternion reflection in fk.cpp.
TEST(Fk, MirroredParentAndModelFramesTurnTheJointTheWayAsked) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(0.5f, 2.0f);
  const glm::mat3 mirrors[] = {glm::mat3(1), glm::mat3(glm::vec3(-1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)),
                               glm::mat3(glm::vec3(1, 0, 0), glm::vec3(0, -1, 0), glm::vec3(0, 0, 1)),
                               glm::mat3(glm::vec3(-1, 0, 0), glm::vec3(0, -1, 0), glm::vec3(0, 0, -1))};
  int mirrored_cases = 0;
  for (int i = 0; i < 200; ++i) {
    // World matrices of a parent and a model frame: rotation * mirror * uniform scale, translated.
    const glm::mat3 parent = glm::mat3_cast(random_unit(rng)) * mirrors[i % 4] * u(rng);
    const glm::mat3 model = glm::mat3_cast(random_unit(rng)) * mirrors[(i / 4) % 4] * u(rng);
    glm::mat4 parent_world(parent), model_world(model);
    parent_world[3] = glm::vec4(1, 2, 3, 1);
    model_world[3] = glm::vec4(-2, 0, 5, 1);
    const JointFrames f = frames_of(parent_world, model_world);
    EXPECT_EQ(f.parent_mirrored, glm::determinant(parent) < 0);
    mirrored_cases += f.parent_mirrored || f.model_mirrored;
    const glm::quat local = random_unit(rng), q = random_unit(rng);
    const glm::mat3 before = parent * glm::mat3_cast(local);
    const glm::mat3 world_turn = glm::mat3_cast(q);
    const glm::mat3 model_turn = model * glm::mat3_cast(q) * glm::inverse(model);
    const glm::mat3 after_world = parent * glm::mat3_cast(turn_local(local, q, RotationSpace::kWorld, f));
    const glm::mat3 after_model = parent * glm::mat3_cast(turn_local(local, q, RotationSpace::kModel, f));
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(test::vec_near(after_world[c], (world_turn * before)[c], 1e-4f)) << i;
      EXPECT_TRUE(test::vec_near(after_model[c], (model_turn * before)[c], 1e-4f)) << i;
    }
  }
  EXPECT_GT(mirrored_cases, 100);
}

TEST(Fk, ReflectingARotationKeepsItsAngleAndMirrorsItsAxisAsAPseudovector) {
  const glm::vec3 axis = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
  const glm::quat q = glm::angleAxis(0.9f, axis);
  const glm::mat3 m(glm::vec3(-1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1));
  // M * R * M as a matrix equals the quaternion reflect_x(q): angle 0.9 about -M * axis.
  const glm::mat3 expected = m * glm::mat3_cast(q) * m;
  const glm::mat3 got = glm::mat3_cast(reflect_x(q));
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(test::vec_near(got[c], expected[c], 1e-6f));
  EXPECT_TRUE(test::quat_equal_up_to_sign(reflect_x(q), glm::angleAxis(0.9f, -(m * axis)), 1e-6f));
  EXPECT_TRUE(is_mirrored(glm::mat4(m)));
  EXPECT_FALSE(is_mirrored(glm::mat4(1.0f)));
}

TEST(Fk, RotationOfAMatrixIgnoresScaleAndTranslation) {
  const glm::quat q = glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, -2, 0.5f)));
  const Transform t{glm::vec3(1, 2, 3), q, glm::vec3(2.0f)};
  EXPECT_TRUE(test::quat_equal_up_to_sign(rotation_of(to_matrix(t)), q, 1e-5f));
}

}  // namespace
}  // namespace anim
