// The provenance command line: paths inside the source tree relative to it.
#include "bench/harness/command_line.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench/test/rappids_bench_process.hpp"

namespace fs = std::filesystem;
using rappids::repository_relative_command_line;

namespace {

struct Tree {
  fs::path base, root, outside;
  Tree() {
    base = rappids::test_process::fresh_dir("command_line", "tree");
    root = base / "repo";
    outside = base / "elsewhere";
    fs::create_directories(root / "bench" / "suites");
    fs::create_directories(root / "out");
    fs::create_directories(outside);
    std::ofstream(root / "bench" / "suites" / "default.yaml") << "suite: x\n";
  }
  ~Tree() {
    std::error_code ec;
    fs::remove_all(base, ec);
  }
  Tree(const Tree&) = delete;
  Tree& operator=(const Tree&) = delete;
};

std::string line(const std::vector<std::string>& args, const fs::path& root, const fs::path& cwd) {
  return repository_relative_command_line(args, root, cwd);
}

}  // namespace

TEST(CommandLine, AbsolutePathsInsideTheTreeBecomeRelative) {
  const Tree t;
  const std::string suite = (t.root / "bench/suites/default.yaml").string();
  EXPECT_EQ(line({"rappids-bench", "run", suite, "--out", (t.root / "out/default").string()}, t.root, t.outside),
            "rappids-bench run bench/suites/default.yaml --out out/default");
  // The tree itself, and a not yet existing directory inside it.
  EXPECT_EQ(line({"p", t.root.string(), (t.root / "new/dir/x").string()}, t.root, t.outside), "p . new/dir/x");
  // --option=VALUE: the value.
  EXPECT_EQ(line({"p", "--out=" + (t.root / "out").string()}, t.root, t.outside), "p --out=out");
}

TEST(CommandLine, RelativePathsAreResolvedAgainstTheWorkingDirectory) {
  const Tree t;
  // From a sub-directory: the file exists there, or the parent of a new one.
  EXPECT_EQ(line({"p", "run", "default.yaml", "--out", "../../out/x"}, t.root, t.root / "bench/suites"),
            "p run bench/suites/default.yaml --out out/x");
  // A word is never a path, even where a directory of that name exists.
  fs::create_directories(t.root / "bench/suites/run");
  EXPECT_EQ(line({"p", "run", "default.yaml"}, t.root, t.root / "bench/suites"), "p run bench/suites/default.yaml");
  // From the root they are already relative to it.
  EXPECT_EQ(line({"p", "run", "bench/suites/default.yaml"}, t.root, t.root), "p run bench/suites/default.yaml");
}

TEST(CommandLine, EverythingElseStaysAsTyped) {
  const Tree t;
  const std::vector<std::string> args = {"rappids-bench", "run", "x.yaml",  "--shard", "1/12",
                                         "--threads",     "2",   "--seed", "-1",      (t.outside / "out").string(),
                                         "../../etc",     ""};
  std::string expected;
  for (const std::string& a : args) expected += (expected.empty() ? "" : " ") + a;
  // x.yaml does not exist in the root, "1/12" has no parent "1", the outside
  // path has no repository-relative form, ../../etc lies outside.
  EXPECT_EQ(line(args, t.root, t.root), expected);
  // The program name is never rewritten.
  EXPECT_EQ(line({(t.root / "build/rappids-bench").string(), "help"}, t.root, t.root),
            (t.root / "build/rappids-bench").string() + " help");
}

TEST(CommandLine, SymbolicLinksToTheTreeCountAsInside) {
  const Tree t;
  const fs::path link = t.outside / "link_to_repo";
  fs::create_directory_symlink(t.root, link);
  EXPECT_EQ(line({"p", (link / "bench/suites/default.yaml").string()}, t.root, t.outside),
            "p bench/suites/default.yaml");
  EXPECT_EQ(line({"p", (t.root / "bench/suites/default.yaml").string()}, link, t.outside),
            "p bench/suites/default.yaml");
}
