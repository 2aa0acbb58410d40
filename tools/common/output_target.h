// Where the tools' outputs go (docs/reliability.md): a regular file is replaced atomically and keeps
// its mode, a symlink's target is replaced and the link stays, a device or FIFO is written straight
// through, and side files (a .gltf's .bin and images) never land outside the output's folder.
#pragma once

#include <sys/types.h>
#include <span>
#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim::tools {

enum class TargetKind {
  kNew,      // nothing there yet: a new file, 0666 less the umask
  kRegular,  // a regular file (perhaps behind symlinks) replaced by rename, its mode kept
  kStream,   // a device, FIFO, socket or /dev/stdout-style descriptor: written in place, no temp file
};

struct OutputTarget {
  TargetKind kind = TargetKind::kNew;
  std::string path;  // the file written: a symlink's final target; for kStream the path as given
  mode_t mode = 0;   // kRegular: the permission bits to keep
  uid_t uid = 0;     // kRegular: the owner to keep where we may (as root)
  gid_t gid = 0;
};

// An output's bytes as consecutive pieces, written one after the other (never joined in memory).
using ByteSpans = std::span<const std::span<const std::uint8_t>>;

// The pieces of a file write_document made: its bytes, then its tail.
std::vector<std::span<const std::uint8_t>> pieces_of(const OutputFile& file);

// Writes all of `bytes` to `fd`, retrying short writes and EINTR; false with errno set on failure.
bool write_fully(int fd, const std::uint8_t* data, std::size_t size);
// The same for every piece in order (writev, as many pieces per call as the system takes).
bool write_fully(int fd, ByteSpans pieces);

// What writing to `path` would do. kIo for a folder, a symlink loop, or an output folder that does
// not exist (outputs never create folders).
Result<OutputTarget> resolve_output_target(const std::string& path);

// Writes one output (a report, a GLB, a .gltf's main file): straight through for kStream, else to a
// temp file beside the target renamed onto it.
Result<void> write_output_file(const std::string& path, const Bytes& bytes);
Result<void> write_output_file(const std::string& path, ByteSpans pieces);

// A side file of a .gltf output: its path relative to the main file's folder, and its bytes as
// consecutive pieces.
struct SideFile {
  std::string relative_path;
  std::vector<std::span<const std::uint8_t>> pieces;
};

// Writes a .gltf (`main_path`, not a stream) and its side files as one atomic step: every file goes
// to a temp name first and all are renamed at the end, so a failure leaves no output. Side files
// resolve inside the main file's canonical folder (their subfolders are created there, and a symlink
// leading out of it is refused); a side file whose bytes are already there is left alone.
Result<void> write_output_with_side_files(const std::string& main_path, const Bytes& main_bytes,
                                          const std::vector<SideFile>& side_files);
Result<void> write_output_with_side_files(const std::string& main_path, ByteSpans main_pieces,
                                          const std::vector<SideFile>& side_files);

// Gives the image side files of a .gltf output names of its own, so that outputs sharing a folder
// (a batch's -o DIR/) never write one file for two: every image the writer puts beside the output
// (its bytes read, a uri that is not a data URI) gets "<stem>-" before its file name, unless the name
// already starts so (an output written over its input keeps its names). The .bin is `stem`.bin.
void own_side_file_names(Document& doc, const std::string& stem);

}  // namespace anim::tools
