// Reading the files a glTF's uris name, under the URI policy (docs/reliability.md): a uri reads only
// regular files inside the asset's folder, or inside a folder the user trusts with --allow-outside-uris.
#pragma once

#include <string>
#include <vector>

#include "libanim/gltf/document.h"

namespace anim::tools {

// Where the uris of one glTF file may read. Invariant: every file a reader made from it opens is a
// regular file of at most kMaxUriFileBytes whose canonical path (symlinks resolved) lies inside the
// canonical asset folder or one of the trusted roots; an absolute uri path only inside a trusted root.
struct UriPolicy {
  std::string asset_folder;                // the glTF file's folder ("" is the working folder)
  std::vector<std::string> trusted_roots;  // --allow-outside-uris DIR, each repeat one folder
};

// A UriReader for parse_document that enforces `policy` on the paths uri_file_path gives. A uri the
// policy refuses is kBadInput (the message names the option that widens it); a file that cannot be
// read (missing, no permission) is kIo. The caller adds the JSON pointer.
UriReader make_uri_reader(UriPolicy policy);

// Reads the open descriptor `fd` to its end (it stays open): one read of `size_hint` bytes (fstat's
// size) where that is right, growing for a file that grows meanwhile or a pipe. kBadInput once more
// than `max_bytes` arrive, kIo on a read error; `shown` names the file in both.
Result<Bytes> read_descriptor(int fd, std::size_t size_hint, std::size_t max_bytes, const std::string& shown);

}  // namespace anim::tools
