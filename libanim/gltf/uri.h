// Base64 and URI helpers for glTF buffers and images: data URIs, percent-decoding, MIME types.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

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

// image/png, image/jpeg, image/webp, image/ktx2 from the leading bytes, else from the uri's
// extension, else "application/octet-stream".
std::string image_mime(std::span<const std::uint8_t> bytes, std::string_view uri);

}  // namespace anim
