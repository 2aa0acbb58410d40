// The layers of CONTRIBUTING.md, checked: a libanim module includes only the modules to its left
// (core <- math <- the maths modules <- gltf and import <- ops), never tools/ or CLI11, and the maths modules
// never a glTF, Draco or CLI library.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "structure/source_scan.h"

namespace anim::test {
namespace {

const fs::path kRoot = ANIM_SOURCE_DIR;

// What each module may include besides itself. The maths modules sit in one layer of the diagram;
// the order among them (sample reads tracks and skeletons, blend samples, compress reduces tracks)
// is fixed here so that no cycle can form.
const std::map<std::string, std::set<std::string>> kMayInclude = {
    {"core", {}},
    {"math", {"core"}},
    {"fk", {"core", "math"}},
    {"skeleton", {"core", "math", "fk"}},
    {"track", {"core", "math", "fk"}},
    {"ik", {"core", "math", "fk"}},
    {"skin", {"core", "math", "fk"}},
    {"render", {"core", "math", "fk"}},
    {"sample", {"core", "math", "fk", "track", "skeleton"}},
    {"blend", {"core", "math", "fk", "track", "skeleton", "sample"}},
    {"compress", {"core", "math", "fk", "track"}},
    {"gltf", {"core", "math", "skeleton", "track", "sample", "blend", "fk", "ik", "skin", "compress", "render"}},
    // The readers of other formats (BVH): beside gltf, plain data out, no glTF or JSON.
    {"import", {"core", "math", "track"}},
    {"retarget", {"core", "math", "fk"}},
    {"ops",
     {"core", "math", "skeleton", "track", "sample", "blend", "fk", "ik", "skin", "compress", "render", "retarget",
      "gltf", "import"}},
};
const std::set<std::string> kMathsModules = {"math", "skeleton", "track",    "sample", "blend",   "fk",
                                             "ik",   "skin",     "compress", "render", "retarget"};
// Libraries of the layers above the maths: glTF parsing, Draco, JSON documents, the command line.
const std::vector<std::string> kNotForMaths = {"tiny_gltf", "draco/", "CLI/", "nlohmann/"};

// The libanim module an include names ("libanim/gltf/x.h" or, from libanim/<module>/, "../gltf/x.h"),
// or "" for the file's own module (a bare "x.h") and for libraries.
std::string module_of_include(const std::string& own_module, const std::string& include) {
  std::string path = include;
  if (path.rfind("../", 0) == 0) path = "libanim/" + path.substr(3);
  if (path.rfind("libanim/", 0) != 0) return path.find('/') == std::string::npos ? own_module : "";
  const std::string rest = path.substr(8);
  return rest.substr(0, rest.find('/'));
}

// Every include of `text` (a file of libanim/<module>/) that breaks the layers, as a message.
std::vector<std::string> layer_violations(const std::string& module, const std::string& file, const std::string& text) {
  std::vector<std::string> out;
  const auto allowed = kMayInclude.find(module);
  if (allowed == kMayInclude.end())
    return {file + ": module '" + module + "' has no place in the layers (kMayInclude)"};
  for (const std::string& inc : includes_of(text)) {
    if (inc.rfind("tools/", 0) == 0 || inc.rfind("CLI/", 0) == 0) {
      out.push_back(file + " includes " + inc + ": libanim never depends on the tools or CLI11");
      continue;
    }
    if (kMathsModules.count(module) || module == "import")
      for (const std::string& lib : kNotForMaths)
        if (inc.find(lib) != std::string::npos)
          out.push_back(file + " includes " + inc + ": a maths module uses no glTF, Draco, JSON or CLI library");
    const std::string target = module_of_include(module, inc);
    if (target.empty() || target == module) continue;
    if (!allowed->second.count(target))
      out.push_back(file + " includes " + inc + ": " + module + " may not use " + target +
                    " (CONTRIBUTING.md, Layers; tests/structure/layers_test.cpp)");
  }
  return out;
}

TEST(Layers, NoLibanimModuleIncludesAModuleToItsRight) {
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(kRoot / "libanim")) {
    if (!entry.is_directory()) continue;
    const std::string module = entry.path().filename();
    for (const std::string& file : sources_under(kRoot, "libanim/" + module)) {
      ++files;
      for (const std::string& v : layer_violations(module, file, read_source(kRoot / file))) ADD_FAILURE() << v;
    }
  }
  EXPECT_GT(files, 50u);
}

TEST(Layers, APlantedIncludeOfGltfOrOpsInAMathsModuleIsCaught) {
  const std::string clean =
      "// a kernel\n#include <cmath>\n#include \"libanim/math/transform.h\"\n#include \"pose.h\"\n";
  EXPECT_TRUE(layer_violations("sample", "libanim/sample/x.cpp", clean).empty());
  for (const char* planted :
       {"#include \"libanim/gltf/document.h\"", "#include \"libanim/ops/common.h\"", "#include \"../gltf/accessor.h\"",
        "  #  include <libanim/ops/mix.h>", "#include \"tools/common/tool.h\"", "#include <tiny_gltf.h>",
        "#include \"libanim/blend/mixer.h\""}) {
    const auto found = layer_violations("sample", "libanim/sample/x.cpp", clean + planted + "\n");
    ASSERT_EQ(found.size(), 1u) << planted;
    EXPECT_NE(found[0].find("libanim/sample/x.cpp includes "), std::string::npos) << found[0];
  }
  // gltf may use the maths, not ops; ops may use gltf; core uses nothing.
  EXPECT_TRUE(layer_violations("gltf", "g.cpp", "#include \"libanim/track/track.h\"\n").empty());
  EXPECT_EQ(layer_violations("gltf", "g.cpp", "#include \"libanim/ops/common.h\"\n").size(), 1u);
  EXPECT_TRUE(layer_violations("ops", "o.cpp", "#include \"libanim/gltf/document.h\"\n").empty());
  EXPECT_EQ(layer_violations("core", "c.h", "#include \"libanim/math/transform.h\"\n").size(), 1u);
  EXPECT_EQ(layer_violations("newmodule", "n.h", "").size(), 1u);
}

}  // namespace
}  // namespace anim::test
