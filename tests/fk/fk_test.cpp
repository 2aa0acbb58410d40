// FK rotation spaces: converting a world, model, parent or local rotation into the joint's parent space.
#include "libanim/fk/fk.h"

#include <random>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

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
    EXPECT_TRUE(test::quat_equal_up_to_sign(f.parent_world * turn_local(local, q, RotationSpace::kWorld, f), q * world_before, 1e-5f));
    // model: the rotation relative to the model frame becomes q * before
    const glm::quat model_before = glm::inverse(f.model_world) * world_before;
    EXPECT_TRUE(test::quat_equal_up_to_sign(glm::inverse(f.model_world) * f.parent_world * turn_local(local, q, RotationSpace::kModel, f),
                                            q * model_before, 1e-5f));
    EXPECT_TRUE(test::quat_equal_up_to_sign(turn_local(local, q, RotationSpace::kParent, f), q * local, 1e-5f));
    EXPECT_TRUE(test::quat_equal_up_to_sign(turn_local(local, q, RotationSpace::kLocal, f), local * q, 1e-5f));
  }
}

TEST(Fk, RotationOfAMatrixIgnoresScaleAndTranslation) {
  const glm::quat q = glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, -2, 0.5f)));
  const Transform t{glm::vec3(1, 2, 3), q, glm::vec3(2.0f)};
  EXPECT_TRUE(test::quat_equal_up_to_sign(rotation_of(to_matrix(t)), q, 1e-5f));
}

TEST(Fk, SpaceNamesRoundTrip) {
  for (const RotationSpace s : {RotationSpace::kWorld, RotationSpace::kModel, RotationSpace::kParent, RotationSpace::kLocal})
    EXPECT_EQ(parse_rotation_space(rotation_space_name(s)), s);
  EXPECT_FALSE(parse_rotation_space("scene").has_value());
}

}  // namespace
}  // namespace anim
