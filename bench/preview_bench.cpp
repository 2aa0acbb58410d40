// anim-preview's op: a 4x4 sheet of CesiumMan at 256x256 per cell (the budget: 100 ms), by
// what is drawn, and the PNG encoding of that sheet alone.
#include <benchmark/benchmark.h>

#include <fstream>
#include <iterator>

#include "libanim/gltf/document.h"
#include "libanim/ops/preview.h"
#include "libanim/render/png.h"

namespace {

using namespace anim;

const Document& cesium_man() {
  static const Document doc = [] {
    std::ifstream in(ANIM_ASSETS_DIR "/CesiumMan/glTF-Binary/CesiumMan.glb", std::ios::binary);
    Bytes bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    auto parsed = parse_document(std::move(bytes),
                                 [](const std::string&) -> Result<Bytes> { return io_error("no external files"); });
    if (!parsed) std::abort();
    return std::move(*parsed);
  }();
  return doc;
}

PreviewOptions sheet_4x4(PreviewDraw draw) {
  PreviewOptions o;
  o.frames = 16;
  o.columns = 4;
  o.width = o.height = 256;
  o.draw = draw;
  return o;
}

void BM_PreviewSheet4x4(benchmark::State& state) {
  const Document& doc = cesium_man();
  const PreviewOptions o = sheet_4x4(static_cast<PreviewDraw>(state.range(0)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto r = preview(doc, o);
    if (!r) state.SkipWithError(r.error().message.c_str());
    bytes = r ? r->png.size() : 0;
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
// 0: skeleton, 1: mesh, 2: both (PreviewDraw's order).
BENCHMARK(BM_PreviewSheet4x4)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_PngEncodeSheet4x4(benchmark::State& state) {
  auto r = preview(cesium_man(), sheet_4x4(PreviewDraw::kBoth));
  if (!r) {
    state.SkipWithError(r.error().message.c_str());
    return;
  }
  for (auto _ : state) {
    auto png = render::encode_png(r->image);
    benchmark::DoNotOptimize(png);
  }
}
BENCHMARK(BM_PngEncodeSheet4x4)->Unit(benchmark::kMillisecond);

}  // namespace
