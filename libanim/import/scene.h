// The neutral result of a scene importer (FBX and Collada through assimp): nodes, animations, skinned
// meshes, materials and images as plain data, already in glTF's axes and metres (the reader converts),
// before anything becomes glTF (libanim/ops/import turns it into a document).
// Invariants: nodes are stored parent before child (parent < own index, -1 for a root); every index
// (node, mesh, material, image, joint) is in range; key times of a track are strictly increasing
// seconds; rotations are unit quaternions (x, y, z, w); a mesh's arrays hold vertex_count elements
// (positions and normals 3 floats, uvs 2, joints and weights 4 with the weights summing to 1) or are
// empty, and its indices are triangles within vertex_count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace anim {

// What a scene reader is told the bytes are: a hint, the reader still checks the bytes.
enum class SceneFormat { kFbx, kCollada };

struct SceneNode {
  std::string name;
  int parent = -1;
  glm::dvec3 translation{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};  // glm's (w, x, y, z) constructor: the identity
  glm::dvec3 scale{1.0};
  int mesh = -1;  // a mesh drawn at this node (not skinned); -1: none
};

// One keyed property of one node: times in seconds, values 3 (translation, scale) or 4 (rotation,
// x y z w) floats per key.
struct SceneTrack {
  int node = -1;
  enum class Path { kTranslation, kRotation, kScale } path = Path::kTranslation;
  std::vector<float> times_s;
  std::vector<float> values;
};

struct SceneAnimation {
  std::string name;  // the animation stack's name as the file gives it
  std::vector<SceneTrack> tracks;
};

// A skin: the joints (node indices) and, per joint, the matrix from the mesh's space to the joint's
// space at bind time (glTF's inverse bind matrix).
struct SceneSkin {
  std::vector<int> joints;
  std::vector<glm::dmat4> inverse_bind;
};

struct SceneMesh {
  std::string name;
  std::size_t vertex_count = 0;
  std::vector<float> positions, normals, uvs;
  std::vector<std::uint16_t> joints;  // indices into skin.joints
  std::vector<float> weights;
  std::vector<std::uint32_t> indices;
  int material = -1;
  bool skinned = false;  // then drawn with `skin` by a node of its own at the root, identity transform
  SceneSkin skin;
};

// A texture's picture: the file's bytes as they are (PNG or JPEG), or a path relative to the asset's
// folder for the caller to read.
struct SceneImage {
  std::string mime_type;  // "image/png", "image/jpeg"
  std::vector<std::uint8_t> bytes;
  std::string external_path;  // set when bytes is empty
};

struct SceneMaterial {
  std::string name;
  glm::dvec4 base_color{1.0};
  int base_color_image = -1;
};

struct ImportedScene {
  std::vector<SceneNode> nodes;
  std::vector<SceneMesh> meshes;
  std::vector<SceneMaterial> materials;
  std::vector<SceneImage> images;
  std::vector<SceneAnimation> animations;
  std::vector<std::string> notes;  // what the reader dropped or changed, as warning text
};

}  // namespace anim
