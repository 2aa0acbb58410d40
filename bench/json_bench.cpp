// JSON text to DOM and back on the glTF JSON of two shared assets: nlohmann's parse and dump
// beside libanim's fast path (libanim/gltf/json_text.h), which gives the same DOM and bytes.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <benchmark/benchmark.h>

#include "libanim/gltf/json_text.h"

namespace {

// The JSON chunk of a shared GLB.
std::string glb_json(const char* relative) {
  std::ifstream in(std::filesystem::path(ANIM_ASSETS_DIR) / relative, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::uint32_t length = 0;
  if (bytes.size() >= 20) std::memcpy(&length, bytes.data() + 12, 4);
  return bytes.size() >= 20 + std::size_t{length} ? bytes.substr(20, length) : std::string();
}

const char* const kAssets[] = {"CesiumMan/glTF-Binary/CesiumMan.glb",
                               "RecursiveSkeletons/glTF-Binary/RecursiveSkeletons.glb"};

std::span<const std::uint8_t> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

void BM_ParseNlohmann(benchmark::State& state) {
  const std::string text = glb_json(kAssets[state.range(0)]);
  for (auto _ : state) benchmark::DoNotOptimize(anim::Json::parse(text));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void BM_ParseFast(benchmark::State& state) {
  const std::string text = glb_json(kAssets[state.range(0)]);
  if (!anim::read_json_fast(bytes_of(text))) state.SkipWithError("the fast reader declined the asset");
  for (auto _ : state) benchmark::DoNotOptimize(anim::read_json_fast(bytes_of(text)));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void BM_DumpNlohmann(benchmark::State& state) {
  const anim::Json j = anim::Json::parse(glb_json(kAssets[state.range(0)]));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = j.dump();
    bytes += text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}

void BM_DumpFast(benchmark::State& state) {
  const anim::Json j = anim::Json::parse(glb_json(kAssets[state.range(0)]));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = anim::json_text(j);
    bytes += text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}

// Argument 0: CesiumMan (28 KB of JSON); 1: RecursiveSkeletons (455 KB).
BENCHMARK(BM_ParseNlohmann)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ParseFast)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DumpNlohmann)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DumpFast)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
