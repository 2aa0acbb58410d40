// The build's lists (tests/generated/build_lists.h, from CMake) agree with the sources: every tool
// folder is a built tool, and every op of libanim/ops has a fuzz target case in fuzz/fuzz_op.cpp.
#include <gtest/gtest.h>

#include <algorithm>

#include "generated/build_lists.h"
#include "structure/source_scan.h"

namespace anim::test {
namespace {

const fs::path kRoot = ANIM_SOURCE_DIR;

TEST(BuildLists, EveryToolFolderIsABuiltTool) {
  std::vector<std::string> folders;
  for (const auto& e : fs::directory_iterator(kRoot / "tools"))
    if (e.is_directory() && fs::exists(e.path() / "main.cpp")) folders.push_back(e.path().filename());
  std::sort(folders.begin(), folders.end());
  EXPECT_EQ(folders, kBuiltTools) << "re-run cmake: the tool list is made when the build is configured";
}

TEST(BuildLists, EveryOpHasAFuzzTargetCase) {
  ASSERT_GE(kLibanimOps.size(), 10u);
  const std::string driver = read_source(kRoot / "fuzz/fuzz_op.cpp");
  for (const std::string& op : kLibanimOps) {
    EXPECT_TRUE(fs::exists(kRoot / ("libanim/ops/" + op + ".cpp"))) << op;
    EXPECT_NE(driver.find("defined(ANIM_FUZZ_OP_" + op + ")"), std::string::npos)
        << op << " has no case in fuzz/fuzz_op.cpp (its target fuzz-op-" << op << " would stop at #error)";
  }
}

}  // namespace
}  // namespace anim::test
