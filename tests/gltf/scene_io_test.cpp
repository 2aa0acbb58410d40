// Tests for the glTF node hierarchy: parents, local and world matrices against hand-computed products, skeletons from
// skins and subtrees, rejections.
#include "libanim/gltf/scene_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/gltf_builder.h"
#include "support/near.h"

namespace anim {
namespace {

using test::fails_with;
using test::kLooseTolerance;
using test::kPositionTolerance_m;
using test::kUnitTolerance;
using test::mat_near;
using test::quat_equal_up_to_sign;
using test::vec_near;

const float kHalfSqrt2 = std::sqrt(0.5f);  // quaternion components of a 90 degree turn

Document with_nodes(const Json& nodes) {
  Document doc;
  doc.json = Json{{"asset", {{"version", "2.0"}}}, {"nodes", nodes}};
  return doc;
}

// Columns given as in glTF's node.matrix (column-major).
glm::mat4 columns(const glm::vec4& c0, const glm::vec4& c1, const glm::vec4& c2, const glm::vec4& c3) {
  return glm::mat4(c0, c1, c2, c3);
}

// A chain 0 -> 1 -> 2 plus a separate root 3:
//   node 0: translation (1, 2, 3)
//   node 1: rotation 90 degrees about +Z, uniform scale 2
//   node 2: translation (1, 0, 0)
Json chain_nodes() {
  return Json::parse(R"([
    {"name": "Root", "translation": [1, 2, 3], "children": [1]},
    {"name": "Turn", "rotation": [0, 0, 0.70710678, 0.70710678], "scale": [2, 2, 2], "children": [2]},
    {"name": "Tip", "translation": [1, 0, 0]},
    {"name": "Alone"}
  ])");
}

TEST(ReadNodeTree, ReadsParentsAndLocalTransforms) {
  const Document doc = with_nodes(chain_nodes());
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree) << tree.error().message;
  EXPECT_EQ(tree->parents, (std::vector<int>{-1, 0, 1, -1}));
  EXPECT_TRUE(vec_near(tree->local[0].translation, {1, 2, 3}, kPositionTolerance_m));
  EXPECT_TRUE(quat_equal_up_to_sign(tree->local[1].rotation, glm::quat(kHalfSqrt2, 0, 0, kHalfSqrt2), kUnitTolerance));
  EXPECT_TRUE(vec_near(tree->local[1].scale, {2, 2, 2}, kPositionTolerance_m));
  EXPECT_TRUE(vec_near(tree->local[3].translation, {0, 0, 0}, 0.0f));
  EXPECT_TRUE(mat_near(tree->local_matrix[3], glm::mat4(1.0f), 0.0f));
  // T * R * S of node 1: columns R * (2, 0, 0), R * (0, 2, 0), (0, 0, 2).
  EXPECT_TRUE(mat_near(tree->local_matrix[1], columns({0, 2, 0, 0}, {-2, 0, 0, 0}, {0, 0, 2, 0}, {0, 0, 0, 1}),
                       kPositionTolerance_m));
}

TEST(WorldMatrices, AreTheProductsOfTheLocalMatricesAlongTheChain) {
  auto tree = read_node_tree(with_nodes(chain_nodes()));
  ASSERT_TRUE(tree);
  const auto world = world_matrices(*tree);
  ASSERT_EQ(world.size(), 4u);
  // world0 = T(1,2,3); world1 = T(1,2,3) R S; world2 = world1 T(1,0,0): origin (1,2,3) + R (2,0,0) = (1,4,3).
  EXPECT_TRUE(mat_near(world[0], columns({1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {1, 2, 3, 1}), 0.0f));
  EXPECT_TRUE(
      mat_near(world[1], columns({0, 2, 0, 0}, {-2, 0, 0, 0}, {0, 0, 2, 0}, {1, 2, 3, 1}), kPositionTolerance_m));
  EXPECT_TRUE(
      mat_near(world[2], columns({0, 2, 0, 0}, {-2, 0, 0, 0}, {0, 0, 2, 0}, {1, 4, 3, 1}), kPositionTolerance_m));
  EXPECT_TRUE(mat_near(world[3], glm::mat4(1.0f), 0.0f));
}

// With a non-uniform parent scale a TRS product would be wrong; the matrices must be multiplied.
TEST(WorldMatrices, MultiplyMatricesUnderNonUniformScale) {
  const Document doc = with_nodes(Json::parse(R"([
    {"rotation": [0, 0, 0.70710678, 0.70710678], "scale": [2, 1, 1], "children": [1]},
    {"translation": [1, 0, 0], "rotation": [0, 0, 0.70710678, 0.70710678]}
  ])"));
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree);
  const auto world = world_matrices(*tree);
  // A = R S: columns (0,2,0), (-1,0,0), (0,0,1). B = T R: columns (0,1,0), (-1,0,0), (0,0,1), (1,0,0).
  // A B: columns A(0,1,0) = (-1,0,0), A(-1,0,0) = (0,-2,0), (0,0,1), origin A(1,0,0) = (0,2,0).
  EXPECT_TRUE(
      mat_near(world[1], columns({-1, 0, 0, 0}, {0, -2, 0, 0}, {0, 0, 1, 0}, {0, 2, 0, 1}), kPositionTolerance_m));
}

TEST(WorldMatrices, DoNotDependOnTheOrderOfNodes) {
  // The child comes first in the array.
  const Document doc = with_nodes(Json::parse(R"([
    {"translation": [0, 0, 1]},
    {"translation": [1, 0, 0], "children": [0]},
    {"translation": [0, 5, 0], "children": [1]}
  ])"));
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree);
  EXPECT_EQ(tree->parents, (std::vector<int>{1, 2, -1}));
  const auto world = world_matrices(*tree);
  EXPECT_TRUE(mat_near(world[0], columns({1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {1, 5, 1, 1}), 0.0f));
  EXPECT_TRUE(mat_near(world[1], columns({1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {1, 5, 0, 1}), 0.0f));
}

TEST(ReadNodeTree, TakesANodeMatrixExactlyAndDecomposesIt) {
  // 90 degrees about +Z, then translation (5, 6, 7); the child sits 1 along the parent's x.
  const Document doc = with_nodes(Json::parse(R"([
    {"matrix": [0, 1, 0, 0,  -1, 0, 0, 0,  0, 0, 1, 0,  5, 6, 7, 1], "children": [1]},
    {"translation": [1, 0, 0]},
    {"matrix": [2, 0, 0, 0,  0, 3, 0, 0,  0, 0, 4, 0,  0, 0, 0, 1]}
  ])"));
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree) << tree.error().message;
  const glm::mat4 m = columns({0, 1, 0, 0}, {-1, 0, 0, 0}, {0, 0, 1, 0}, {5, 6, 7, 1});
  EXPECT_TRUE(mat_near(tree->local_matrix[0], m, 0.0f));
  EXPECT_TRUE(vec_near(tree->local[0].translation, {5, 6, 7}, 0.0f));
  EXPECT_TRUE(quat_equal_up_to_sign(tree->local[0].rotation, glm::quat(kHalfSqrt2, 0, 0, kHalfSqrt2), kUnitTolerance));
  EXPECT_TRUE(vec_near(tree->local[0].scale, {1, 1, 1}, kUnitTolerance));
  EXPECT_TRUE(vec_near(tree->local[2].scale, {2, 3, 4}, kUnitTolerance));
  EXPECT_TRUE(quat_equal_up_to_sign(tree->local[2].rotation, glm::quat(1, 0, 0, 0), kUnitTolerance));
  const auto world = world_matrices(*tree);
  EXPECT_TRUE(mat_near(world[1], columns({0, 1, 0, 0}, {-1, 0, 0, 0}, {0, 0, 1, 0}, {5, 7, 7, 1}), 0.0f));
}

// ---- read_node_tree rejections ----

TEST(ReadNodeTree, RejectsAChildOutOfRange) {
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{"children": [1, 2]}, {}])"))), ErrorCode::kBadInput,
                         "/nodes/0/children/1", "node 2 is out of range (2 nodes)"));
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{}, {"children": [-1]}])"))), ErrorCode::kBadInput,
                         "/nodes/1/children/0", "must be a node index, not -1"));
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{"children": ["1"]}, {}])"))), ErrorCode::kBadInput,
                         "/nodes/0/children/0", "must be a node index, not a string"));
}

TEST(ReadNodeTree, RejectsANodeWithTwoParents) {
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{"children": [2]}, {"children": [2]}, {}])"))),
                         ErrorCode::kBadInput, "/nodes/1/children/0", "node 2 has two parents"));
  // The same child twice in one list.
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{"children": [1, 1]}, {}])"))), ErrorCode::kBadInput,
                         "/nodes/0/children/1", "node 1 is listed twice"));
}

TEST(ReadNodeTree, RejectsANodeThatIsItsOwnChild) {
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{}, {"children": [1]}])"))), ErrorCode::kBadInput,
                         "/nodes/1/children/0", "a node cannot be its own child"));
}

TEST(ReadNodeTree, RejectsACycle) {
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{"children": [1]}, {"children": [0]}])"))),
                         ErrorCode::kBadInput, "/nodes/0", "the node hierarchy has a cycle"));
  // A longer cycle hanging below nothing, beside a healthy root.
  EXPECT_TRUE(fails_with(
      read_node_tree(with_nodes(Json::parse(R"([{}, {"children": [2]}, {"children": [3]}, {"children": [1]}])"))),
      ErrorCode::kBadInput, "/nodes/1", "the node hierarchy has a cycle"));
}

TEST(ReadNodeTree, RejectsANonFiniteTranslation) {
  Json nodes = Json::array({Json::object()});
  nodes[0]["translation"] = Json::array({0.0, std::numeric_limits<double>::quiet_NaN(), 0.0});
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(nodes)), ErrorCode::kBadInput, "/nodes/0/translation/1",
                         "'translation' holds a value that is not a finite number"));
  nodes[0]["translation"] = Json::array({std::numeric_limits<double>::infinity(), 0.0, 0.0});
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(nodes)), ErrorCode::kBadInput, "/nodes/0/translation/0",
                         "'translation' holds a value that is not a finite number"));
}

TEST(ReadNodeTree, RejectsOtherMalformedTransforms) {
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{"translation": [1, 2]}])"))), ErrorCode::kBadInput,
                         "/nodes/0/translation", "'translation' must be an array of 3 numbers"));
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{"rotation": [0, 0, 0, "1"]}])"))),
                         ErrorCode::kBadInput, "/nodes/0/rotation/3",
                         "'rotation' holds a value that is not a finite number"));
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{"scale": 1}])"))), ErrorCode::kBadInput,
                         "/nodes/0/scale", "'scale' must be an array of 3 numbers"));
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{"matrix": [1, 0, 0, 0, 0, 1]}])"))),
                         ErrorCode::kBadInput, "/nodes/0/matrix", "'matrix' must be an array of 16 numbers"));
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{}, {"children": 0}])"))), ErrorCode::kBadInput,
                         "/nodes/1/children", "'children' must be an array"));
  EXPECT_TRUE(fails_with(read_node_tree(with_nodes(Json::parse(R"([{}, 7])"))), ErrorCode::kBadInput, "/nodes/1",
                         "a node must be an object"));
}

// ---- skeletons ----

const char* const kRiggedSimple = ANIM_ASSETS_DIR "/RiggedSimple/glTF-Binary/RiggedSimple.glb";

TEST(SkeletonFromSkin, BuildsRiggedSimple) {
  ANIM_ASSERT_PARSES(doc, test::read_file_bytes(kRiggedSimple), test::files_beside(kRiggedSimple));
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree) << tree.error().message;
  auto skeleton = skeleton_from_skin(doc, *tree, 0);
  ASSERT_TRUE(skeleton) << skeleton.error().message;
  ASSERT_EQ(skeleton->size(), 2u);
  EXPECT_EQ(skeleton->names, (std::vector<std::string>{"Bone", "Bone.001"}));
  EXPECT_EQ(skeleton->parents, (std::vector<int>{-1, 0}));
  EXPECT_EQ(skeleton->nodes, (std::vector<int>{3, 4}));

  // The roots' parent space is the world matrix of Armature (node 1): Z_UP * Armature, by hand.
  const auto world = world_matrices(*tree);
  EXPECT_TRUE(mat_near(skeleton->root_parent, world[1], 0.0f));
  const float a = -4.371139894487897e-08f;
  const glm::mat4 z_up = columns({1, 0, 0, 0}, {0, 0, -1, 0}, {0, 1, 0, 0}, {0, 0, 0, 1});
  const glm::mat4 armature = columns({a, -1, 0, 0}, {1, a, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1});
  EXPECT_TRUE(mat_near(skeleton->root_parent, z_up * armature, kUnitTolerance));
  EXPECT_TRUE(mat_near(skeleton->root_parent, columns({a, 0, 1, 0}, {1, 0, -a, 0}, {0, 1, 0, 0}, {0, 0, 0, 1}),
                       kUnitTolerance));

  // Rest transforms: Bone from its matrix, Bone.001 from its TRS.
  const Transform& bone = skeleton->rest_local[0];
  EXPECT_TRUE(vec_near(bone.translation, {0.0f, -1.3597299641787688e-07f, -4.1803297996521f}, kPositionTolerance_m));
  EXPECT_TRUE(quat_equal_up_to_sign(bone.rotation, glm::quat(1, 0, 0, 0), kUnitTolerance));
  EXPECT_TRUE(vec_near(bone.scale, {1, 1, 1}, kUnitTolerance));
  const Transform& tip = skeleton->rest_local[1];
  EXPECT_TRUE(vec_near(tip.translation, {1.2150299863455947e-11f, 0.02797747030854225f, 4.187077045440674f},
                       kPositionTolerance_m));
  EXPECT_TRUE(quat_equal_up_to_sign(tip.rotation, glm::quat(-0.9999999403953552f, 0.0f, 0.0002899225219152868f, 0.0f),
                                    kUnitTolerance));

  // FK of the rest pose in root_parent space reproduces the joints' world matrices.
  std::vector<glm::mat4> model;
  local_to_model(*skeleton, skeleton->rest_local, model);
  EXPECT_TRUE(mat_near(skeleton->root_parent * model[0], world[3], kLooseTolerance));
  EXPECT_TRUE(mat_near(skeleton->root_parent * model[1], world[4], kLooseTolerance));
}

TEST(SkeletonFromSkin, FoldsNodesBetweenJointsIntoTheRestTransform) {
  // Joints 2 and 0 (listed child first); node 1 between them is not a joint.
  Document doc = with_nodes(Json::parse(R"([
    {"name": "Hip", "translation": [1, 0, 0], "children": [1]},
    {"name": "Offset", "rotation": [0, 0, 0.70710678, 0.70710678], "children": [2]},
    {"name": "Knee", "translation": [0, 2, 0]}
  ])"));
  doc.json["skins"] = Json::parse(R"([{"joints": [2, 0]}])");
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree);
  auto skeleton = skeleton_from_skin(doc, *tree, 0);
  ASSERT_TRUE(skeleton) << skeleton.error().message;
  EXPECT_EQ(skeleton->nodes, (std::vector<int>{0, 2}));
  EXPECT_EQ(skeleton->names, (std::vector<std::string>{"Hip", "Knee"}));
  EXPECT_EQ(skeleton->parents, (std::vector<int>{-1, 0}));
  EXPECT_TRUE(mat_near(skeleton->root_parent, glm::mat4(1.0f), 0.0f));
  // Knee relative to Hip: R(90 about z) * T(0, 2, 0) = translation (-2, 0, 0) with that rotation.
  EXPECT_TRUE(vec_near(skeleton->rest_local[1].translation, {-2, 0, 0}, kPositionTolerance_m));
  EXPECT_TRUE(
      quat_equal_up_to_sign(skeleton->rest_local[1].rotation, glm::quat(kHalfSqrt2, 0, 0, kHalfSqrt2), kUnitTolerance));
}

// skeleton.h: world = root_parent * model. With two roots under different parents one root_parent
// cannot be both parents' world matrix; the rest pose must still put every joint where it is.
TEST(SkeletonFromSkin, RootsUnderDifferentParentsKeepTheirWorldMatrices) {
  Document doc = with_nodes(Json::parse(R"([
    {"name": "Left", "translation": [1, 0, 0], "children": [1]},
    {"name": "LeftJoint", "translation": [0, 0, 1]},
    {"name": "Right", "translation": [0, 5, 0], "children": [3]},
    {"name": "RightJoint", "translation": [0, 0, 2]}
  ])"));
  doc.json["skins"] = Json::parse(R"([{"joints": [1, 3]}])");
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree);
  auto skeleton = skeleton_from_skin(doc, *tree, 0);
  ASSERT_TRUE(skeleton) << skeleton.error().message;
  ASSERT_EQ(skeleton->nodes, (std::vector<int>{1, 3}));
  const auto world = world_matrices(*tree);
  std::vector<glm::mat4> model;
  local_to_model(*skeleton, skeleton->rest_local, model);
  EXPECT_TRUE(mat_near(skeleton->root_parent * model[0], world[1], kPositionTolerance_m));
  EXPECT_TRUE(mat_near(skeleton->root_parent * model[1], world[3], kPositionTolerance_m));
}

TEST(SkeletonFromSkin, RejectsBadJointLists) {
  Document doc = with_nodes(Json::parse(R"([{"children": [1]}, {}])"));
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree);
  doc.json["skins"] = Json::parse(R"([{"joints": [0, 2]}, {"joints": []}, {"joints": [1, 0, 1]}, {}])");
  EXPECT_TRUE(fails_with(skeleton_from_skin(doc, *tree, 0), ErrorCode::kBadInput, "/skins/0/joints/1",
                         "joint is not a node of this file"));
  EXPECT_TRUE(fails_with(skeleton_from_skin(doc, *tree, 1), ErrorCode::kBadInput, "/skins/1",
                         "a skin needs a non-empty 'joints' array"));
  EXPECT_TRUE(
      fails_with(skeleton_from_skin(doc, *tree, 2), ErrorCode::kBadInput, "/skins/2/joints", "node 1 is listed twice"));
  EXPECT_TRUE(fails_with(skeleton_from_skin(doc, *tree, 3), ErrorCode::kBadInput, "/skins/3",
                         "a skin needs a non-empty 'joints' array"));
}

TEST(SkeletonFromSubtree, TakesANodeAndAllItsDescendantsParentsFirst) {
  ANIM_ASSERT_PARSES(doc, test::read_file_bytes(kRiggedSimple), test::files_beside(kRiggedSimple));
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree);
  auto skeleton = skeleton_from_subtree(doc, *tree, 1);
  ASSERT_TRUE(skeleton) << skeleton.error().message;
  // Depth first, children in node order (Armature lists them as [3, 2]).
  EXPECT_EQ(skeleton->nodes, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(skeleton->names, (std::vector<std::string>{"Armature", "Cylinder", "Bone", "Bone.001"}));
  EXPECT_EQ(skeleton->parents, (std::vector<int>{-1, 0, 0, 2}));
  const auto world = world_matrices(*tree);
  EXPECT_TRUE(mat_near(skeleton->root_parent, world[0], 0.0f));  // Z_UP
  std::vector<glm::mat4> model;
  local_to_model(*skeleton, skeleton->rest_local, model);
  for (std::size_t b = 0; b < skeleton->size(); ++b)
    EXPECT_TRUE(mat_near(skeleton->root_parent * model[b], world[skeleton->nodes[b]], kLooseTolerance)) << b;
}

TEST(SkeletonFromSubtree, OfALeafIsOneBone) {
  auto tree = read_node_tree(with_nodes(chain_nodes()));
  ASSERT_TRUE(tree);
  const Document doc = with_nodes(chain_nodes());
  auto skeleton = skeleton_from_subtree(doc, *tree, 2);
  ASSERT_TRUE(skeleton);
  EXPECT_EQ(skeleton->nodes, (std::vector<int>{2}));
  EXPECT_EQ(skeleton->names, (std::vector<std::string>{"Tip"}));
  EXPECT_TRUE(mat_near(skeleton->root_parent, world_matrices(*tree)[1], 0.0f));
}

// Every skin of every asset: FK of the rest pose in root_parent space reproduces each joint's world matrix.
TEST(SceneIoAssets, SkinRestPosesReproduceTheJointWorldMatrices) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(ANIM_ASSETS_DIR))
    if (entry.path().extension() == ".glb" || entry.path().extension() == ".gltf") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 20u);
  std::size_t skins = 0;
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    ANIM_ASSERT_PARSES(doc, test::read_file_bytes(path), test::files_beside(path));
    auto tree = read_node_tree(doc);
    ASSERT_TRUE(tree) << tree.error().pointer << ": " << tree.error().message;
    const auto world = world_matrices(*tree);
    for (std::size_t s = 0; s < count_of(doc.json, "skins"); ++s) {
      auto skeleton = skeleton_from_skin(doc, *tree, static_cast<int>(s));
      ASSERT_TRUE(skeleton) << skeleton.error().pointer << ": " << skeleton.error().message;
      ++skins;
      std::vector<glm::mat4> model;
      local_to_model(*skeleton, skeleton->rest_local, model);
      for (std::size_t b = 0; b < skeleton->size(); ++b) {
        const glm::mat4& expected = world[skeleton->nodes[b]];
        // Relative tolerance: some assets are modelled in centimetres.
        const float size = std::max(1.0f, glm::length(glm::vec3(expected[3])));
        EXPECT_TRUE(mat_near(skeleton->root_parent * model[b], expected, kLooseTolerance * size))
            << "skin " << s << ", joint " << b << " (node " << skeleton->nodes[b] << ")";
      }
    }
  }
  EXPECT_GE(skins, 10u);
}

}  // namespace
}  // namespace anim
