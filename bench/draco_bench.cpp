// Benchmark: decoding CesiumMan's Draco primitive (all five attributes, as its glTF declares them), vertices/s.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include "libanim/gltf/draco.h"

namespace {

struct Primitive {
  std::vector<std::uint8_t> compressed;
  std::vector<anim::DracoAttributeRequest> requests;
};

int components_of(const std::string& type) {
  return type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 0;
}

// Reads the first Draco primitive of the asset the way a glTF loader would, so the benchmark
// times only the decode.
Primitive load_cesium_man() {
  const std::filesystem::path path = std::filesystem::path(ANIM_ASSETS_DIR) / "CesiumMan/glTF-Draco/CesiumMan.gltf";
  std::ifstream in(path);
  const nlohmann::json g = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  Primitive out;
  if (g.is_discarded()) return out;
  const nlohmann::json& prim = g["meshes"][0]["primitives"][0];
  const nlohmann::json& ext = prim["extensions"]["KHR_draco_mesh_compression"];
  const nlohmann::json& view = g["bufferViews"][ext["bufferView"].get<std::size_t>()];
  std::ifstream bin(path.parent_path() / g["buffers"][view["buffer"].get<std::size_t>()]["uri"].get<std::string>(),
                    std::ios::binary);
  const std::vector<std::uint8_t> buffer{std::istreambuf_iterator<char>(bin), std::istreambuf_iterator<char>()};
  const std::size_t offset = view.value("byteOffset", std::size_t{0});
  const std::size_t length = view["byteLength"].get<std::size_t>();
  if (offset + length > buffer.size()) return out;
  out.compressed.assign(buffer.begin() + offset, buffer.begin() + offset + length);
  for (const auto& [semantic, id] : ext["attributes"].items()) {
    const nlohmann::json& accessor = g["accessors"][prim["attributes"][semantic].get<std::size_t>()];
    out.requests.push_back({semantic, id.get<int>(), accessor["componentType"].get<int>(),
                            components_of(accessor["type"].get<std::string>()), accessor.value("normalized", false)});
  }
  return out;
}

void bm_decode_cesium_man(benchmark::State& state) {
  const Primitive prim = load_cesium_man();
  std::size_t vertices = 0;
  for (auto _ : state) {
    auto mesh = anim::decode_draco_mesh(prim.compressed, prim.requests);
    if (!mesh) {
      state.SkipWithError(mesh.error().message.c_str());
      return;
    }
    vertices += mesh->vertex_count;
    benchmark::DoNotOptimize(mesh->attributes.data());
  }
  state.counters["vertices/s"] = benchmark::Counter(static_cast<double>(vertices), benchmark::Counter::kIsRate);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * prim.compressed.size()));
}
BENCHMARK(bm_decode_cesium_man)->Unit(benchmark::kMicrosecond);

}  // namespace
