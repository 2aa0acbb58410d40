// libFuzzer target: the BVH reader (libanim/import/bvh.h) on arbitrary bytes. A Result error is a
// normal outcome; a motion it accepts must keep the reader's invariants (parents before children,
// one unit quaternion per frame in the hemisphere of the one before, finite positions), and its
// document must be written and read back.
#include <cmath>
#include <cstdint>

#include "fuzz/fuzz_input.h"
#include "libanim/import/bvh.h"
#include "libanim/ops/import.h"

namespace {

void check_motion(const anim::ImportedMotion& m) {
  using anim::fuzz::fail;
  if (m.rotations.size() != m.joints.size() || m.translations.size() != m.joints.size())
    fail("per-joint key lists do not match the joints");
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    if (m.joints[j].parent >= static_cast<int>(j)) fail("a joint before its parent");
    const auto& r = m.rotations[j];
    if (!r.empty() && r.size() != 4 * m.frames) fail("rotation keys do not match the frames");
    for (std::size_t k = 0; k < r.size(); k += 4) {
      const double len = std::sqrt(double(r[k]) * r[k] + double(r[k + 1]) * r[k + 1] + double(r[k + 2]) * r[k + 2] +
                                   double(r[k + 3]) * r[k + 3]);
      if (!(std::fabs(len - 1.0) < 1e-5)) fail("a rotation key is not unit length");
      if (k >= 4 && r[k] * r[k - 4] + r[k + 1] * r[k - 3] + r[k + 2] * r[k - 2] + r[k + 3] * r[k - 1] < 0)
        fail("a rotation key left the hemisphere of the one before");
    }
    const auto& t = m.translations[j];
    if (!t.empty() && t.size() != 3 * m.frames) fail("translation keys do not match the frames");
    for (const float v : t)
      if (!std::isfinite(v)) fail("a translation key is not finite");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace anim;
  const std::span<const std::uint8_t> bytes(data, size);
  auto motion = parse_bvh(bytes);
  if (!motion) return 0;
  check_motion(*motion);
  Document doc;
  ImportOptions options;
  options.scale = 1;
  if (!import_motion(doc, bytes, options)) return 0;
  fuzz::write_and_reread(std::move(doc), FileFormat::kGlb, "import output");
  return 0;
}
