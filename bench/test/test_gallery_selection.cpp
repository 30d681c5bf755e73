// The failure gallery's choice of episodes (bench/harness/gallery_selection.hpp)
// against a brute-force statement of the rule.
#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/harness/gallery_selection.hpp"

namespace rappids {
namespace {

nlohmann::json record(const std::string& key, const std::string& variant, const std::string& end,
                      const std::string& cause, double end_time) {
  nlohmann::json r = {{"key", key}, {"variant", variant}, {"end", end}, {"end_time_s", end_time}};
  if (!cause.empty()) r["cause"] = cause;
  return r;
}

TEST(GallerySelection, MedianThenNeighboursAlternately) {
  // End times 5, 1, 4, 2, 3 (keys e0..e4): sorted e1(1) e3(2) e4(3) e2(4) e0(5); m = 2.
  std::vector<nlohmann::json> rs;
  const double t[] = {5, 1, 4, 2, 3};
  for (int i = 0; i < 5; ++i) rs.push_back(record("e" + std::to_string(i), "paper", "timeout", "stuck", t[i]));
  const auto cells = select_gallery_episodes(rs, 3);
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0].count, 5u);
  EXPECT_EQ(cells[0].keys, (std::vector<std::string>{"e4", "e2", "e3"}));  // m, m + 1, m - 1
  EXPECT_EQ(select_gallery_episodes(rs, 9)[0].keys, (std::vector<std::string>{"e4", "e2", "e3", "e0", "e1"}));
}

TEST(GallerySelection, AgreesWithBruteForceForEverySizeAndK) {
  for (int n = 1; n <= 9; ++n) {
    std::vector<nlohmann::json> rs;
    // Distinct end times in a scrambled order; ties broken by key are tested below.
    for (int i = 0; i < n; ++i) rs.push_back(record("k" + std::to_string(i), "v", "collision", "outside-fov", (i * 7) % n));
    std::vector<std::pair<double, std::string>> sorted;
    for (const auto& r : rs) sorted.emplace_back(r["end_time_s"].get<double>(), r["key"].get<std::string>());
    std::sort(sorted.begin(), sorted.end());
    const int m = (n - 1) / 2;
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    // Nearest to the median first; at equal distance the later one (m + d before m - d).
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      const int da = std::abs(a - m), db = std::abs(b - m);
      return da != db ? da < db : a > b;
    });
    for (std::size_t k = 1; k <= 10; ++k) {
      const auto cells = select_gallery_episodes(rs, k);
      ASSERT_EQ(cells.size(), 1u);
      std::vector<std::string> want;
      for (int i = 0; i < std::min<int>(n, static_cast<int>(k)); ++i) want.push_back(sorted[order[i]].second);
      EXPECT_EQ(cells[0].keys, want) << "n = " << n << ", K = " << k;
    }
  }
}

TEST(GallerySelection, CellsByVariantEndCauseWithoutReachedOrError) {
  const std::vector<nlohmann::json> rs = {
      record("a", "paper", "reached", "reached", 10), record("b", "paper", "error", "error", 1),
      record("c", "paper", "collision", "outside-fov", 3), record("d", "rappids", "collision", "outside-fov", 3),
      record("e", "paper", "timeout", "stuck", 30),
      // v1 records: no cause; collisions and timeouts stay apart.
      record("f", "paper", "collision", "", 2), record("g", "paper", "timeout", "", 30),
      // equal end times: by key
      record("i", "paper", "timeout", "stuck", 30), record("h", "paper", "timeout", "stuck", 30)};
  const auto cells = select_gallery_episodes(rs, 1);
  ASSERT_EQ(cells.size(), 5u);
  const auto cell = [&](std::size_t i) { return cells[i].variant + "/" + cells[i].end + "/" + cells[i].cause; };
  EXPECT_EQ(cell(0), "paper/collision/outside-fov");
  EXPECT_EQ(cell(1), "paper/collision/unknown");
  EXPECT_EQ(cell(2), "paper/timeout/stuck");
  EXPECT_EQ(cell(3), "paper/timeout/unknown");
  EXPECT_EQ(cell(4), "rappids/collision/outside-fov");
  EXPECT_EQ(cells[2].count, 3u);
  EXPECT_EQ(cells[2].keys, (std::vector<std::string>{"h"}));  // sorted e, h, i (all 30 s): m = 1
}

TEST(GallerySelection, RejectsZeroPerCauseAndRecordsWithoutIdentity) {
  const std::vector<nlohmann::json> rs = {record("a", "paper", "timeout", "stuck", 30)};
  EXPECT_THROW(select_gallery_episodes(rs, 0), std::invalid_argument);
  nlohmann::json bad = rs[0];
  bad.erase("variant");
  try {
    select_gallery_episodes({bad}, 1);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"variant\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("key a"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rappids
