// Test helpers for fk_rotate and ik_solve: load the sample rig, write a document and parse it back,
// and play one animation of it alone on the rest pose, as a glTF player would.
#pragma once

#include <vector>

#include <gtest/gtest.h>

#include "libanim/fk/local_to_world.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "support/assets.h"

namespace anim::test {

inline Document walker() { return load_asset(ANIM_SOURCE_DIR "/samples/walker.gltf"); }

// The document as a file holds it: written (embedded) and parsed again.
inline Document written(Document doc) {
  auto files = write_document(std::move(doc), WriteOptions{FileFormat::kEmbedded});
  EXPECT_TRUE(files.has_value());
  auto back = parse_document((*files)[0].bytes,
                             [](const std::string&) -> Result<Bytes> { return make_error(ErrorCode::kIo, "none"); });
  EXPECT_TRUE(back.has_value()) << (back ? "" : back.error().message);
  return std::move(*back);
}

// World matrices of every node when animation `index` alone plays at time t over the rest pose.
inline std::vector<glm::mat4> played(const Document& doc, int index, float t) {
  auto tree = read_node_tree(doc);
  EXPECT_TRUE(tree.has_value());
  Pose pose = rest_pose(*tree);
  auto clip = read_clip(doc, index);
  EXPECT_TRUE(clip.has_value());
  apply_clip(*clip, t, pose);
  std::vector<glm::mat4> world;
  local_to_world(tree->parents, pose.local, world);
  return world;
}

// World matrices of the start pose: rest, plus animation `index` at t when index >= 0.
inline std::vector<glm::mat4> start_world(const Document& doc, int index, float t) {
  if (index >= 0) return played(doc, index, t);
  auto tree = read_node_tree(doc);
  EXPECT_TRUE(tree.has_value());
  return world_matrices(*tree);
}

inline glm::vec3 position(const glm::mat4& m) { return glm::vec3(m[3]); }

}  // namespace anim::test
