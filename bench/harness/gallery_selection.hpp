#pragma once
// Which episodes a failure gallery shows (`rappids-bench gallery`).
//
// Rule (deterministic; depends only on the records): the failures - every
// record whose end is neither "reached" nor "error" - are grouped into cells
// (variant, end, cause); the end is part of the cell only so that v1 records
// (cause "unknown") keep collisions and timeouts apart. Within a cell the
// episodes are sorted by (end_time_s, key); with n episodes and m = (n - 1) / 2
// (the lower median) the chosen ones are, in this order, m, m + 1, m - 1,
// m + 2, m - 2, ... up to per_cause of them: the median end time, then its
// neighbours alternately above and below. Cells are ordered by variant, end,
// cause (string order).
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rappids {

struct GalleryCell {
  std::string variant, end, cause;
  std::size_t count = 0;          ///< failures in the cell
  std::vector<std::string> keys;  ///< the chosen episodes, in the rule's order
};

/// The cells of `records` (JSON episode records with key, variant, end,
/// cause (absent: "unknown") and end_time_s (null sorts first)). Throws
/// std::invalid_argument if per_cause < 1 or a record lacks key, variant or end.
std::vector<GalleryCell> select_gallery_episodes(const std::vector<nlohmann::json>& records, std::size_t per_cause);

}  // namespace rappids
