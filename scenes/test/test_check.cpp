// The shared validation helpers: one message format, values as the
// shortest text that reads back (never "0.000000").
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/camera_model.hpp"
#include "scenes/check.hpp"

namespace rappids {
namespace {

std::string message_of(const auto& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Check, MessagesNameFieldRequirementAndShortestValue) {
  EXPECT_EQ(message_of([] { check::positive("S.x", 0.0); }), "S.x must be finite and > 0, got 0");
  EXPECT_EQ(message_of([] { check::non_negative("S.y", -0.25); }), "S.y must be finite and >= 0, got -0.25");
  EXPECT_EQ(message_of([] { check::finite("S.z", NAN); }), "S.z must be finite, got nan");
  EXPECT_EQ(message_of([] { check::in_range("S.p", 1.5, 0.0, 1.0); }), "S.p must be in [0, 1], got 1.5");
  EXPECT_EQ(message_of([] { check::greater("S.b", 1.0, 2.0, "S.a"); }), "S.b must be finite and > S.a (2), got 1");
  EXPECT_EQ(check::number(0.1), "0.1");
  EXPECT_EQ(check::number(-INFINITY), "-inf");
  EXPECT_EQ(check::indexed("cones", 3), "cones[3]");
  EXPECT_NO_THROW(check::in_range("S.p", 1.0, 0.0, 1.0));
}

TEST(Check, CameraIntrinsicsUseIt) {
  PinholeIntrinsics K;
  K.fx = 0.0;
  EXPECT_EQ(message_of([&] { K.validate(); }), "PinholeIntrinsics.fx must be finite and > 0, got 0");
  K = PinholeIntrinsics{};
  K.max_range = 0.05;
  EXPECT_EQ(message_of([&] { K.validate(); }),
            "PinholeIntrinsics.max_range must be finite and > min_range (0.1), got 0.05");
}

}  // namespace
}  // namespace rappids
