// Reading glTF animations into Clips and writing edited Clips back, keeping every JSON property of
// samplers and channels (extras, extensions, KHR_animation_pointer targets) that the edit did not
// change, and the original accessors of every track whose keys did not change.
#pragma once

#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/track/track.h"

namespace anim {

// Reads animation `index`: every sampler becomes a Track (validated: times increasing and finite,
// values finite, counts consistent), every channel a Channel.
Result<Clip> read_clip(const Document& doc, int index);

// Replaces animation `index`'s samplers and channels with the clip's. Tracks and channels with a
// `source` keep that sampler's or channel's other JSON properties; a track whose times (or values)
// equal its source accessor's keeps that accessor; equal new key times share one accessor.
void write_clip(Document& doc, int index, const Clip& clip);

// How write_clip stores a track's output values: floats, or normalised 16-bit or 8-bit integers
// (glTF allows them for rotations and morph weights; the values must lie in [-1, 1] or [0, 1]).
enum class OutputStorage { kFloat, kSigned16, kUnsigned16, kUnsigned8, kSigned8 };

// write_clip with a storage per track (storage.size() == clip.tracks.size()). A track whose values
// equal its source accessor's keeps that accessor, unless the storage asked for is narrower than the
// accessor's components (floats of 0 and 1 asked to be bytes). Equal accessors of the input (the same
// key times stored once per sampler) are written once: a track whose values equal an accessor this
// write already used takes that one (with no storage, every track keeps its own source accessor).
void write_clip(Document& doc, int index, const Clip& clip, const std::vector<OutputStorage>& storage);

// Bytes of animation `index`'s keyframe data: the distinct accessors its samplers use as input or
// output, count * element size each (what compression tools compare; bufferView padding excluded).
std::size_t animation_data_bytes(const Document& doc, int index);

// Appends the clip as a new animation and returns its index.
int append_clip(Document& doc, const Clip& clip);

// glTF's names: "LINEAR", "STEP", "CUBICSPLINE"; "translation", "rotation", ... ("other" for kOther).
const char* interpolation_name(Interpolation interpolation);
const char* path_name(TrackPath path);

// Name of node `index` ("" when unnamed).
std::string node_name(const Document& doc, int index);

}  // namespace anim
