// Reports: provenance in every file, deterministic bytes, structure of the
// CSV / Markdown / LaTeX tables, JSON content matching the Summary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "metrics/report.hpp"

namespace rappids {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

EpisodeRecord make(const std::string& variant, const std::string& set, std::uint64_t idx, bool reached) {
  EpisodeRecord e;
  e.variant = variant;
  e.scene_set = set;
  e.scene_seed = idx;
  e.episode = idx;
  e.end = reached ? EpisodeEnd::kReached : EpisodeEnd::kCollision;
  e.time_to_goal_s = reached ? 14.0 + 0.1 * static_cast<double>(idx) : kNaN;
  e.path_length_m = 30.0;
  e.mean_speed_mps = 2.0;
  e.max_abs_v_W = {2.7, 0.4, 0.3};
  e.min_clearance_m = 0.4;
  e.latency_cpu_s.p50 = 1e-3 * (variant == "base_line" ? 2.0 : 1.0);
  e.mean_utility = 5.0;
  e.squared_jerk_integral = 80.0;
  FrameRecord f;
  f.planned = true;
  f.latency_cpu_s = e.latency_cpu_s.p50;
  f.candidates_sampled = 250;
  e.frames.push_back(f);
  return e;
}

Summary example() {
  std::vector<EpisodeRecord> eps;
  for (std::uint64_t i = 0; i < 12; ++i) {
    eps.push_back(make("base_line", "sparse", i, i % 4 != 0));
    eps.push_back(make("new & improved", "sparse", i, i % 6 != 0));
    eps.push_back(make("base_line", "dense_100%", i, i % 2 == 0));
  }
  SummaryOptions o;
  o.baseline = "base_line";
  o.bootstrap.resamples = 200;
  return summarize(eps, o);
}

nlohmann::json provenance() {
  return {{"git_commit", "abc123"}, {"compiler", "GNU 12.2.0"}, {"note", "a --> tricky -- string"}, {"threads", 2}};
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(Report, JsonCarriesProvenanceAndTheSummary) {
  const Summary s = example();
  const auto j = summary_to_json(s, provenance());
  EXPECT_EQ(j.at("schema"), kSummarySchema);
  EXPECT_EQ(j.at("provenance"), provenance());
  ASSERT_EQ(j.at("groups").size(), s.groups.size());
  ASSERT_EQ(j.at("comparisons").size(), 1u);
  for (std::size_t i = 0; i < s.groups.size(); ++i) {
    const auto& g = j.at("groups").at(i);
    EXPECT_EQ(g.at("variant"), s.groups[i].variant);
    EXPECT_EQ(g.at("success").at("k"), s.groups[i].success.k);
    EXPECT_EQ(g.at("success").at("ci95").at(0).get<double>(), s.groups[i].success.ci.lo);
  }
  // The dumped text parses back to the same value (NaN became null).
  EXPECT_EQ(nlohmann::json::parse(j.dump(2)), j);
  EXPECT_EQ(j.at("comparisons").at(0).at("variant_b"), "base_line");
}

TEST(Report, CsvHasProvenanceHeaderAndOneRowPerGroup) {
  const Summary s = example();
  const std::string csv = summary_csv(s, provenance());
  const auto lines = lines_of(csv);
  std::size_t first_data = 0;
  while (first_data < lines.size() && lines[first_data].rfind("# ", 0) == 0) ++first_data;
  ASSERT_GT(first_data, 0u);
  EXPECT_NE(csv.find("abc123"), std::string::npos);
  ASSERT_EQ(lines.size(), first_data + 1 + s.groups.size());
  const std::size_t columns = static_cast<std::size_t>(std::count(lines[first_data].begin(), lines[first_data].end(), ',')) + 1;
  EXPECT_EQ(lines[first_data].rfind("scene_set,variant,n,", 0), 0u);
  for (std::size_t i = first_data + 1; i < lines.size(); ++i) {
    // No field of this example needs quoting, so commas count the columns.
    EXPECT_EQ(static_cast<std::size_t>(std::count(lines[i].begin(), lines[i].end(), ',')) + 1, columns) << lines[i];
  }
  // Groups sorted by (scene_set, variant): dense_100% first.
  EXPECT_EQ(lines[first_data + 1].rfind("dense_100%,base_line,12,", 0), 0u);
}

// Issue 11 defect 5: tables.md did not show error episodes at all, and
// counted them as failures in the rates.
TEST(Report, ErrorEpisodesAreShownAndKeptOutOfTheRates) {
  std::vector<EpisodeRecord> eps;
  for (std::uint64_t i = 0; i < 4; ++i) eps.push_back(make("v", "sparse", i, true));
  EpisodeRecord err = make("v", "sparse", 4, false);
  err.end = EpisodeEnd::kError;
  err.end_message = "std::bad_alloc";
  eps.push_back(err);
  for (std::uint64_t i = 0; i < 2; ++i) eps.push_back(make("v", "dense", i, true));
  const std::string md = tables_markdown(summarize(eps), provenance());
  // sparse: n = 5 episodes, 1 error, 4 of 4 results reached -> 100 %.
  EXPECT_NE(md.find("| errors (not in rates) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| v | 5 | 1 | 100.0 ["), std::string::npos) << md;
  // dense has no error: no error column there.
  EXPECT_NE(md.find("| v | 2 | 100.0 ["), std::string::npos) << md;
  EXPECT_EQ(count(md, "errors (not in rates)"), 1u);
  const std::string tex = tables_latex(summarize(eps), provenance());
  EXPECT_NE(tex.find("errors (not in rates)"), std::string::npos);
}

TEST(Report, MarkdownOneTablePerSceneSet) {
  const Summary s = example();
  const std::string md = tables_markdown(s, provenance());
  ASSERT_EQ(md.rfind("<!--", 0), 0u);
  const std::size_t close = md.find("-->");
  ASSERT_NE(close, std::string::npos);
  // The provenance sits inside the comment, and the comment is not closed early.
  EXPECT_LT(md.find("abc123"), close);
  EXPECT_GT(close, md.find("tricky"));
  EXPECT_EQ(count(md.substr(4, close - 4), "--"), 0u);
  EXPECT_EQ(count(md, "### Scene set "), 2u);
  EXPECT_EQ(count(md, "### Paired comparisons"), 1u);  // only "sparse" has two variants
  EXPECT_EQ(count(md, "### End causes on "), 2u);       // both sets have failures
  // Variant rows: 1 in dense, 2 in sparse, as many cause rows, 1 comparison row.
  EXPECT_EQ(count(md, "\n| base_line |"), 4u);
  EXPECT_EQ(count(md, "\n| new & improved |"), 3u);
  // sparse/base_line: 9 of 12 reached -> 75.0 %.
  EXPECT_NE(md.find("| base_line | 12 | 75.0 ["), std::string::npos) << md;
  // Every table row of a table has the same number of cells as its header.
  const auto lines = lines_of(md);
  std::size_t header_cells = 0;
  for (const auto& l : lines) {
    if (l.rfind("|", 0) != 0) {
      header_cells = 0;
      continue;
    }
    const std::size_t cells = static_cast<std::size_t>(std::count(l.begin(), l.end(), '|')) - 1;
    if (header_cells == 0) header_cells = cells;
    EXPECT_EQ(cells, header_cells) << l;
  }
}

TEST(Report, LatexEscapesAndMatchesTheMarkdownTables) {
  const Summary s = example();
  const std::string tex = tables_latex(s, provenance());
  for (const auto& l : lines_of(tex)) {
    if (l.find("abc123") != std::string::npos) {
      EXPECT_EQ(l.rfind("% ", 0), 0u) << l;
    }
  }
  EXPECT_EQ(count(tex, "\\begin{tabular}"), 5u);  // per set: groups, causes; one comparison table
  EXPECT_EQ(count(tex, "\\end{tabular}"), 5u);
  EXPECT_NE(tex.find("base\\_line"), std::string::npos);
  EXPECT_NE(tex.find("new \\& improved"), std::string::npos);
  EXPECT_NE(tex.find("$\\pm$"), std::string::npos);
  // Outside comments no unescaped specials: every '&' that is not a column
  // separator " & " is escaped, and no raw '%' or '_' is left.
  for (const auto& l : lines_of(tex)) {
    if (l.rfind("%", 0) == 0) continue;
    for (std::size_t i = 0; i < l.size(); ++i) {
      if (l[i] == '%' || l[i] == '_' || l[i] == '#') {
        EXPECT_TRUE(i > 0 && l[i - 1] == '\\') << l;
      }
    }
    EXPECT_EQ(l.find("±"), std::string::npos);
  }
  // Same number of data rows as the Markdown tables: groups (twice: their
  // rows and their cause rows) + comparisons.
  EXPECT_EQ(count(tex, " \\\\\n"), 5u /*headers*/ + 2 * s.groups.size() + s.comparisons.size());
}

TEST(Report, DeterministicAndWrittenToDisk) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "rappids_test_report";
  std::filesystem::remove_all(dir);
  write_reports(dir, example(), provenance());
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::vector<std::string> names = {"summary.json", "summary.csv", "tables.md", "tables.tex"};
  std::vector<std::string> first;
  for (const auto& n : names) {
    ASSERT_TRUE(std::filesystem::exists(dir / n)) << n;
    EXPECT_FALSE(std::filesystem::exists(dir / (n + ".tmp"))) << n;
    first.push_back(slurp(dir / n));
    EXPECT_NE(first.back().find("abc123"), std::string::npos) << n;
  }
  EXPECT_EQ(nlohmann::json::parse(first[0]), summary_to_json(example(), provenance()));
  EXPECT_EQ(first[1], summary_csv(example(), provenance()));
  EXPECT_EQ(first[2], tables_markdown(example(), provenance()));
  EXPECT_EQ(first[3], tables_latex(example(), provenance()));
  write_reports(dir, example(), provenance());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(slurp(dir / names[i]), first[i]) << names[i];
  std::filesystem::remove_all(dir);
  EXPECT_THROW(write_reports("/proc/rappids-cannot-write-here", example(), provenance()), std::runtime_error);
}

}  // namespace
}  // namespace rappids

namespace rappids {
namespace {

// The cause table counts each cause per variant with its share, and the
// paired comparison names the causes a change moves.
TEST(Report, CauseTableAndTheCausesAChangeMoves) {
  std::vector<EpisodeRecord> eps;
  const auto with_cause = [](EpisodeRecord e, EndCause cause) {
    e.cause = cause;
    if (e.end == EpisodeEnd::kCollision) {
      CollisionEvidence c;
      c.surface = "tree";
      e.collision = c;
    }
    EXPECT_NO_THROW(e.validate());
    return e;
  };
  for (std::uint64_t i = 0; i < 10; ++i) {
    // A: 2 reached, 6 outside-fov, 2 near-unchecked; B: 5 reached, 1 outside-fov, 4 near-unchecked.
    eps.push_back(with_cause(make("A", "s", i, i < 2),
                             i < 2 ? EndCause::kReached : i < 8 ? EndCause::kOutsideFov : EndCause::kNearUnchecked));
    eps.push_back(with_cause(make("B", "s", i, i < 5),
                             i < 5 ? EndCause::kReached : i < 6 ? EndCause::kOutsideFov : EndCause::kNearUnchecked));
  }
  SummaryOptions opt;
  opt.baseline = "B";
  const Summary s = summarize(eps, opt);
  const std::string md = tables_markdown(s, provenance());
  EXPECT_NE(md.find("| variant | n | failures | near-unchecked | outside-fov |"), std::string::npos) << md;
  EXPECT_NE(md.find("| A | 10 | 8 (80.0) | 2 (20.0) | 6 (60.0) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| B | 10 | 5 (50.0) | 4 (40.0) | 1 (10.0) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| +5 outside-fov, -2 near-unchecked |"), std::string::npos) << md;
  const nlohmann::json j = summary_to_json(s, provenance());
  EXPECT_EQ(j.at("groups").at(0).at("causes").at("outside-fov"), 6);
  EXPECT_EQ(j.at("comparisons").at(0).at("causes_b").at("near-unchecked"), 4);
}

}  // namespace
}  // namespace rappids
