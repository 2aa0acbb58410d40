// Base64 and URI helpers for glTF buffers and images: data URIs, percent-decoding, MIME types.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "libanim/core/result.h"

namespace anim {

std::string base64_encode(std::span<const std::uint8_t> bytes);
// nullopt on a character outside the base64 alphabet or a bad length.
std::optional<std::vector<std::uint8_t>> base64_decode(std::string_view text);

bool is_data_uri(std::string_view uri);
// The payload of a base64 data URI ("data:MIME;base64,PAYLOAD"); nullopt when malformed or not base64.
std::optional<std::vector<std::uint8_t>> decode_data_uri(std::string_view uri);
// The MIME type of a data URI ("" when none).
std::string data_uri_mime(std::string_view uri);
std::string make_data_uri(std::string_view mime, std::span<const std::uint8_t> bytes);

// "%20" -> " ", as URIs in glTF are percent-encoded.
std::string percent_decode(std::string_view uri);
// True for a relative reference without a scheme ("textures/a.png"), false for "http://...".
bool is_relative_uri(std::string_view uri);

// True for a uri with a scheme other than file: and data: (http:, https:, urn:, ...): not a local
// file, so a reader leaves it unread (an image passes through as it is; a buffer cannot be loaded).
bool is_remote_uri(std::string_view uri);

// The file path a (non-data, non-remote) uri names, percent-decoded and with "." segments removed,
// as the reader will open it relative to the asset's folder. kBadInput (message only; the caller
// adds the JSON pointer) for malformed percent-encoding, a NUL byte, a scheme other than none
// (file: included) or an empty path. The path may still be absolute or climb with ".." segments:
// whether it stays inside the asset's folder is the UriReader's policy (see docs/reliability.md).
Result<std::string> uri_file_path(std::string_view uri);

// The lexical normal form of a '/'-separated path, judged without the file system: empty and "."
// segments dropped, "dir/.." folded. A relative path keeps the ".." segments that climb above its
// start ("../a"); an absolute one drops those at the root ("/../a" is "/a", as POSIX resolves it).
// "" for a relative path that folds to nothing ("a/..").
std::string lexically_normal_path(std::string_view path);
// `path` as seen from the folder `base`: an absolute path stays as it is, a relative one is appended;
// the result is lexically normal.
std::string join_path(std::string_view base, std::string_view path);
// True when `path` is `root` or lies below it, lexically (both are normalised first; "/a/bc" is not
// inside "/a/b"). An absolute path is never inside a relative root, nor the reverse. Symlinks are the
// caller's business: this is the check before the file system is asked.
bool path_is_inside(std::string_view path, std::string_view root);

// image/png, image/jpeg, image/webp, image/ktx2 from the leading bytes, else from the uri's
// extension, else "application/octet-stream".
std::string image_mime(std::span<const std::uint8_t> bytes, std::string_view uri);

}  // namespace anim
