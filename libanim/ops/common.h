// Helpers the ops share: naming and resolving animations, matching joints, reading a source clip
// (of this file or another), the start pose of a kinematics action, its hold tracks and writing it.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "libanim/core/result.h"
#include "libanim/fk/fk.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/play_info.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/sample/pose.h"
#include "libanim/track/track.h"

namespace anim {

// An animation to read: in this document (document == nullptr) or in another one, whose joints are
// matched to this document's nodes by name. `label` names that other file in messages.
struct AnimationSource {
  std::string animation;  // name or index; empty: the file's only animation
  const Document* document = nullptr;
  std::string label;
};

// ---- animations and joints ----

// The one resolution of an animation name: a name (matched exactly, case included), or an index
// when the text is a number and no animation has that name. kUsage when nothing matches, listing
// the animations (animation_list) and suggesting a near name (animation_suggestion): "no animation
// 'walk' (did you mean 'Walk'?): the file has 2 animations (#0 'Walk', #1 'Wave')".
Result<int> find_animation(const Document& doc, const std::string& name_or_index);
// The animations an op edits: the one named (find_animation), or every one when `name_or_index` is empty.
Result<std::vector<int>> select_animations(const Document& doc, const std::string& name_or_index);
// Every animation by index and name, as errors list them: "#0 'Walk', #1 'Wave', #2" (#2 has no name).
std::string animation_list(const Document& doc);
// What an error about an animation name that matched nothing adds: " (did you mean 'Walk'?)" for the
// nearest animation name when it is `typed` in another case, or at most 2 edits away
// (edit_distance) and fewer edits than `typed` has letters; "" when none is that near.
std::string animation_suggestion(const Document& doc, const std::string& typed);
// The end of such an error: ": the file has 2 animations (#0 'Walk', #1 'Wave')", or ": the file
// has no animations".
std::string animations_available(const Document& doc);

// The one resolution of an animation option an op needs exactly one of: a name or index, or (empty)
// the file's only animation. kUsage when the file has none, or several (the message lists them by
// index and name: "#0 'Walk', #1 'Wave'"). `field` is the option field as messages name it, in
// backquotes ("`animation`").
Result<int> resolve_animation(const Document& doc, const std::string& name_or_index, const std::string& field);
// The file's only animation, for an op that needs one because of another option; `need` says why,
// in place of "`animation` is needed" ("`at_s` needs `animation` (the rest pose has no time)").
Result<int> only_animation(const Document& doc, const std::string& need);

// The source's clip with channel nodes in `doc`'s numbering. For another document, nodes are matched
// by name (kBadInput naming the joint and file when `doc` has none of that name, or the name is
// empty or repeated here), channels without a node are dropped with a warning, and every Track and
// Channel source is reset (they index the other file's samplers). Errors from the other file carry
// its label and pointer in the message. `field` names the source's animation option (as
// resolve_animation's).
// The span of `clip` that `from_s`/`to_s` ask for (each left out: the clip's start or end), each
// inside the clip and from before to; kUsage at `where` naming the field otherwise. Compared as
// float32, the precision of key times, so a bound typed as printed (9 digits) is the bound.
Result<std::pair<double, double>> clip_span(const Clip& clip, const std::optional<double>& from_s,
                                            const std::optional<double>& to_s, const std::string& where);

Result<std::pair<Clip, int>> read_source_clip(const Document& doc, const AnimationSource& source,
                                              const std::string& field, std::vector<Warning>& warnings);

// "other.glb:Run" -> {"other.glb", "Run"}; the animation part is split off only after a .glb or
// .gltf file name, so "a:b.glb" stays a path. No animation part: {text, ""}.
std::pair<std::string, std::string> split_file_animation(const std::string& text);

// Which nodes match any of the patterns (globs on names, or node indices: node_matches); kUsage
// (pointer /nodes) naming a pattern that matches none; `field` is the option field as messages name
// it, in backquotes ("`joints`"); `noun` names what the patterns select in that message.
Result<std::vector<bool>> match_joints(const Document& doc, const std::vector<std::string>& globs,
                                       const std::string& field, const std::string& noun = "joint");

// "'Walk'" or "#2" for messages.
std::string animation_label(const Document& doc, int index);

// ---- kinematics actions (fk_rotate, ik_solve) ----

inline constexpr double kDefaultSpeedRadPerS = 3.0;  // the paper's angular speed
// Shortest animation written, so that key times stay strictly increasing when nothing turns.
inline constexpr double kMinDurationS = 1.0 / 30.0;

// The start pose: the rest pose, or animation `animation` sampled at at_s (default 0 s; kUsage when
// negative, non-finite or beyond float range). An animation is needed when at_s is given (the rest
// pose has no time), or always when `needed_by` says why ("`target_node` needs `animation`, the
// animation that moves the node"); left out, it is the file's only one (only_animation: kUsage
// listing them when there are several). StartPose::animation says which was used.
struct StartPose {
  NodeTree tree;
  Pose pose;
  int animation = -1;  // -1: the rest pose
  Clip clip;           // that animation, when there is one
};
Result<StartPose> start_pose(const Document& doc, const std::string& animation, std::optional<double> at_s,
                             const std::string& needed_by = {});

// The world frames of `node`'s parent and of the model frame (the parent of the root joint of the
// first skin that holds the node; the scene itself when no skin does), for the given pose.
JointFrames joint_frames(const Document& doc, const NodeTree& tree, const Pose& pose, int node);
// World matrix of the model frame as above.
glm::mat4 model_frame(const Document& doc, const NodeTree& tree, const Pose& pose, int node);
// The topmost joint of the first skin holding `node` on its path to the root (`node` itself when it
// is that joint); -1 when no skin holds it.
int skin_root_above(const Document& doc, const NodeTree& tree, int node);

// kUnsupported when the node has a "matrix" (an animated node must use TRS).
Result<void> check_animatable(const Document& doc, int node);

// The channels of `source` (translation, rotation, scale) held constant at the pose's values over
// [0, end_s], except the (node, path) pairs in `skip`; appended to `out`.
void add_hold_tracks(const Clip& source, const Pose& pose, float end_s, const std::set<std::pair<int, TrackPath>>& skip,
                     Clip& out);

// A LINEAR track of `width` floats per key at `times` (`values` as they are: the caller keeps
// rotations unit and hemisphere-continuous).
Track linear_track(const std::vector<float>& times, ValueKind kind, int width, std::vector<float> values = {});
// A LINEAR rotation track over the given times and unit quaternions (consecutive keys made to lie in
// one hemisphere, so glTF's shortest-path slerp follows them).
Track rotation_track(const std::vector<float>& times, const std::vector<glm::quat>& rotations);

// Appends the clip as a new animation with the play info in its extras; returns its index.
int append_action(Document& doc, const Clip& clip, const PlayInfo& play);

// A LINEAR translation track over the given times and vectors.
Track translation_track(const std::vector<float>& times, const std::vector<glm::vec3>& values);

// glTF's up axis, +Y in scene space.
inline constexpr glm::vec3 kWorldUp{0.0f, 1.0f, 0.0f};

// The hips of a clip (anim-root, anim-clip): the node with a translation channel nearest a scene root
// (the lowest node index among equals); -1 when no channel animates a translation.
int clip_hips(const NodeTree& tree, const Clip& clip);

// The world up axis in the frame of node `node`'s parent (unit), in pose `pose`; +Y for a root.
glm::vec3 up_in_parent_frame(const NodeTree& tree, const Pose& pose, int node);

}  // namespace anim
