// Makes a large skinned GLB for whole-process benchmarks: the input's first mesh copied N times, each
// copy on its own skinned node (same skin), written as GLB. Usage: make-large-skinned IN.glb N OUT.glb
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "libanim/gltf/document.h"

namespace {

anim::Bytes read_all(const char* path) {
  std::ifstream in(path, std::ios::binary);
  return anim::Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A new accessor with its own bufferView holding a copy of `index`'s bufferView bytes.
int copy_accessor(anim::Document& doc, int index) {
  anim::Json accessor = doc.json["accessors"][index];
  const auto bytes = anim::buffer_view_bytes(doc, accessor["bufferView"].get<int>());
  const anim::Bytes copy(bytes.begin(), bytes.end());
  const anim::Json view = doc.json["bufferViews"][accessor["bufferView"].get<int>()];
  accessor["bufferView"] = anim::add_buffer_view(doc, copy);
  if (view.contains("byteStride")) doc.json["bufferViews"].back()["byteStride"] = view["byteStride"];
  if (view.contains("target")) doc.json["bufferViews"].back()["target"] = view["target"];
  doc.json["accessors"].push_back(std::move(accessor));
  return static_cast<int>(doc.json["accessors"].size() - 1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: make-large-skinned IN.glb N OUT.glb\n");
    return 2;
  }
  const std::string in_path = argv[1];
  const std::string dir = in_path.find('/') == std::string::npos ? "." : in_path.substr(0, in_path.rfind('/'));
  auto doc = anim::parse_document(read_all(argv[1]), [&dir](const std::string& rel) -> anim::Result<anim::Bytes> {
    return read_all((dir + "/" + rel).c_str());
  });
  if (!doc) {
    std::fprintf(stderr, "make-large-skinned: %s: %s\n", doc.error().pointer.c_str(), doc.error().message.c_str());
    return 1;
  }
  const int copies = std::atoi(argv[2]);
  for (int k = 1; k <= copies; ++k) {
    anim::Json mesh = doc->json["meshes"][0];
    for (auto& primitive : mesh["primitives"]) {
      for (auto& [semantic, accessor] : primitive["attributes"].items())
        accessor = copy_accessor(*doc, accessor.get<int>());
      if (primitive.contains("indices")) primitive["indices"] = copy_accessor(*doc, primitive["indices"].get<int>());
    }
    mesh["name"] = "copy " + std::to_string(k);
    doc->json["meshes"].push_back(std::move(mesh));
    const int mesh_index = static_cast<int>(doc->json["meshes"].size() - 1);
    doc->json["nodes"].push_back({{"name", "copy " + std::to_string(k)}, {"mesh", mesh_index}, {"skin", 0}});
    doc->json["scenes"][0]["nodes"].push_back(doc->json["nodes"].size() - 1);
  }
  auto files = anim::write_document(std::move(*doc), anim::WriteOptions{});
  if (!files) return 1;
  std::ofstream out(argv[3], std::ios::binary);
  out.write(reinterpret_cast<const char*>((*files)[0].bytes.data()),
            static_cast<std::streamsize>((*files)[0].bytes.size()));
  return out ? 0 : 3;
}
