// Test helpers for the shared glTF sample assets: listing them and loading them as Documents.
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/gltf/document.h"

namespace anim::test {

inline std::vector<std::filesystem::path> all_shared_assets() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(ANIM_ASSETS_DIR)) {
    const auto ext = e.path().extension();
    if (ext == ".gltf" || ext == ".glb") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

inline Bytes read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A UriReader over the files beside `path`.
inline UriReader reader_beside(const std::filesystem::path& path) {
  const auto dir = path.parent_path();
  return [dir](const std::string& relative) -> Result<Bytes> {
    if (!std::filesystem::exists(dir / relative)) return make_error(ErrorCode::kIo, "no file " + relative);
    return read_bytes(dir / relative);
  };
}

inline Document load_asset(const std::filesystem::path& path) {
  auto doc = parse_document(read_bytes(path), reader_beside(path));
  EXPECT_TRUE(doc.has_value()) << path << ": " << (doc ? "" : doc.error().pointer + ": " + doc.error().message);
  return doc ? std::move(*doc) : Document{};
}

inline std::filesystem::path asset(const std::string& relative) {
  return std::filesystem::path(ANIM_ASSETS_DIR) / relative;
}

}  // namespace anim::test
