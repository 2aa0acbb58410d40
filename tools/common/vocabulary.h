// The words every tool uses for the same things: what a left-out --anim means, and how -v lines name animations.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "libanim/core/format.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/document.h"
#include "libanim/ops/common.h"

namespace anim::tools {

// With --anim left out, a tool does one of three things, by what it needs. Each tool's --help says
// its case in these words, so that the same behaviour reads the same everywhere (README "One
// vocabulary across tools").

// Tools that edit animations in place, each on its own (anim-retime, anim-offset).
inline constexpr const char* kAnimDefaultAll = "default: every animation";
// Tools that read one source animation (track-concat, track-copy, track-mirror): with several,
// resolve_animation's usage error lists their names.
inline constexpr const char* kAnimDefaultOnly =
    "default: the file's only animation; with several, a usage error lists their names";
// Tools that start from a pose (fk-rotate, ik-solve, bake-skin): where an option needs an animation
// (--time, --frames, --target-node), the file's only one (with several, a usage error lists them).
inline constexpr const char* kAnimDefaultRest = "default: the rest pose; the file's only animation when one is needed";

// How -v lines name an animation: "'Walk' (#0)", or "#2" when it has no name; from its label
// (animation_label) and index, or from the document.
inline std::string animation_named(const std::string& label, int index) {
  return label.empty() || label.front() == '#' ? label : label + " (#" + std::to_string(index) + ")";
}
inline std::string animation_named(const Document& doc, int index) {
  return animation_named(animation_label(doc, index), index);
}

// The same for an option naming an animation (empty: the file's only one), before an op resolves it;
// empty when it does not resolve (the op then reports the error).
inline std::string animation_named(const Document& doc, const std::string& name_or_index) {
  const Result<int> index = resolve_animation(doc, name_or_index, "`animation`");
  return index ? animation_named(doc, *index) : std::string();
}

// The -v line of a tool that needed one animation, was given no --anim and took the file's only one
// (named as animation_named names it).
inline std::string only_animation_taken(const std::string& named) {
  return "--anim left out: taking the file's only animation, " + named;
}
inline std::string only_animation_taken(const Document& doc, int index) {
  return only_animation_taken(animation_named(doc, index));
}

// Key span of every animation of `doc` (nullopt for one that does not read), for -v lines that show
// what an edit did to the times.
struct KeySpan {
  double start_s = 0;
  double end_s = 0;
};
inline std::vector<std::optional<KeySpan>> key_spans(const Document& doc) {
  std::vector<std::optional<KeySpan>> spans;
  const std::size_t n = count_of(doc.json, "animations");
  for (std::size_t i = 0; i < n; ++i) {
    const Result<Clip> clip = read_clip(doc, static_cast<int>(i));
    spans.push_back(clip ? std::optional<KeySpan>(KeySpan{clip->start_s(), clip->end_s()}) : std::nullopt);
  }
  return spans;
}

// "0 s .. 1.2 s".
inline std::string span_text(const KeySpan& span) {
  return format_seconds(span.start_s) + " .. " + format_seconds(span.end_s);
}

}  // namespace anim::tools
