#include "planners/cost_model.hpp"

#include <cmath>
#include <stdexcept>

#include "scenes/check.hpp"

namespace rappids {

void PlatformProfile::validate() const {
  check::non_empty("PlatformProfile.name", name);
  bool any = false;
  for (int i = 0; i < kNumCostKinds; ++i) {
    const double s = seconds_per[static_cast<std::size_t>(i)];
    check::require(std::isfinite(s) && s >= 0.0,
                   "PlatformProfile.seconds_per." + std::string(to_string(cost_kind(i))), "must be finite and >= 0 [s]",
                   s);
    any = any || s > 0.0;
  }
  if (!any) check::fail_text("PlatformProfile.seconds_per", "must hold a cost > 0 (profile '" + name + "')", "all 0");
}

double modelled_seconds(const PlanCostCounts& counts, const PlatformProfile& profile) {
  double s = 0.0;
  for (std::size_t i = 0; i < counts.n.size(); ++i) s += static_cast<double>(counts.n[i]) * profile.seconds_per[i];
  return s;
}

PlatformProfile scaled_profile(const PlatformProfile& profile, double factor, const std::string& name) {
  check::require(std::isfinite(factor) && factor > 0.0, "scaled_profile.factor", "must be finite and > 0", factor);
  PlatformProfile p = profile;
  p.name = name;
  for (double& s : p.seconds_per) s *= factor;
  return p;
}

}  // namespace rappids
