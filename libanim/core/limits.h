// The stated bounds on the work and memory one input may ask for; docs/reliability.md lists them.
// Invariant: every loop and allocation that an input or option can grow is checked against one of
// these before it starts, and a request past a bound is refused with the estimate in the message.
#pragma once

#include <cstddef>

namespace anim {

// Deepest nesting of JSON arrays and objects accepted in a glTF or an option file (real glTF files
// nest fewer than 20 levels; nlohmann's serializer and copy recurse once per level).
inline constexpr std::size_t kMaxJsonDepth = 128;

// Keys one track (one sampler) may have after an edit: 2^22, over 9 hours at 120 frames per second.
inline constexpr std::size_t kMaxKeysPerTrack = std::size_t{1} << 22;

// Keys an operation may write in all, over every track: 2^26 (a float rotation key is 16 bytes of
// output, so about 1 GiB of new data).
inline constexpr std::size_t kMaxTotalKeys = std::size_t{1} << 26;

// Bytes the reader may decode into memory beyond the input itself: accessors without a bufferView
// (zero-filled), sparse substitutions, data URIs, Draco meshes, external buffers and images. 1 GiB.
inline constexpr std::size_t kMaxDecodedBytes = std::size_t{1} << 30;

// Largest external file (buffer or image) a uri may name: 1 GiB, and never more than the decoded
// budget that remains.
inline constexpr std::size_t kMaxUriFileBytes = std::size_t{1} << 30;

// Largest image anim-preview decodes as a texture: 16384 pixels a side and 2^25 pixels (128 MiB as
// RGBA, its mip levels a third more), checked from the file's header before any pixel is allocated;
// all the textures of one preview together at most 2^27 pixels. A texture past a bound is drawn in its
// factor colour, with a warning.
inline constexpr std::size_t kMaxTextureSide = 16384;
inline constexpr std::size_t kMaxTexturePixels = std::size_t{1} << 25;
inline constexpr std::size_t kMaxTextureTotalPixels = std::size_t{1} << 27;

// Bytes of new vertex data one bake-skin --frames run may write (a morph target per frame, the
// one-hot weights): 1 GiB, refused with the estimate before anything is allocated.
inline constexpr std::size_t kMaxBakeBytes = std::size_t{1} << 30;

// Vertex updates one bake may make: frames x vertices x (1 + morph targets read), 2^31 (seconds
// of work on one core).
inline constexpr std::size_t kMaxBakeVertexWork = std::size_t{1} << 31;

// Node transforms anim-compress may check per animation and attempt: instants x moving nodes, 2^24
// (under a second per attempt; a 5-minute animation of 100 moving nodes at the 240 Hz check rate
// and its middles).
inline constexpr std::size_t kMaxCompressCheckWork = std::size_t{1} << 24;

// Bytes anim-compress may keep of the original animation's side of its check (a world matrix, its
// stretch and, with an angle tolerance, its rotation per moving node and checked instant), computed
// once and read by every attempt of the bisection: 128 MiB, 1.7 M node checks (RecursiveSkeletons
// baked at 120 fps needs about 68 MiB). Instants past it are recomputed on every attempt.
inline constexpr std::size_t kMaxCompressCacheBytes = std::size_t{1} << 27;

// Largest main input (the file or stdin a tool reads): 4 GiB, the most a GLB's 32-bit length can
// declare; without it `tool /dev/zero` would read until memory runs out.
inline constexpr std::size_t kMaxInputBytes = std::size_t{4} << 30;

// Joints one imported skeleton (a BVH HIERARCHY) may declare, End Sites included: 2^14 (real rigs,
// fingers and face included, have a few hundred), so that a hostile file cannot make a million nodes.
inline constexpr std::size_t kMaxImportJoints = std::size_t{1} << 14;

// Deepest nesting of joints in an imported skeleton: real rigs are under 40 joints deep, and every
// walk over the node tree (world matrices, the reference engine) is then bounded too.
inline constexpr std::size_t kMaxImportDepth = 128;

}  // namespace anim
