// The shared validation helpers: one message format, values as the
// shortest text that reads back (never "0.000000").
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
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

TEST(Check, IntegersAndStringsHaveTheirOwnForms) {
  EXPECT_EQ(check::number(100000), "100000");  // an integer in full, not 1e+05 as a double
  EXPECT_EQ(check::number(100000.0), "1e+05");
  EXPECT_EQ(check::number(std::uint64_t{18446744073709551615u}), "18446744073709551615");
  EXPECT_EQ(message_of([] { check::at_least("S.n", 0, 1); }), "S.n must be >= 1, got 0");
  EXPECT_EQ(message_of([] { check::at_least("S.n", std::size_t{0}, 1); }), "S.n must be >= 1, got 0");
  EXPECT_EQ(message_of([] { check::in_range("S.k", 200000, 3, 100000); }), "S.k must be in [3, 100000], got 200000");
  EXPECT_EQ(message_of([] { check::fail("S.k", "must be even", 7); }), "S.k must be even, got 7");
  EXPECT_EQ(message_of([] { check::require(false, "S.k", "must be even", std::int64_t{-3}); }),
            "S.k must be even, got -3");
  EXPECT_NO_THROW(check::at_least("S.n", 1, 1));
  EXPECT_NO_THROW(check::in_range("S.k", 3, 3, 100000));
  EXPECT_EQ(message_of([] { check::non_empty("S.name", ""); }), "S.name must not be empty, got \"\"");
  EXPECT_EQ(message_of([] { check::one_of("S.isa", "avx3", {"auto", "sse2", "avx2"}); }),
            "S.isa must be one of auto, sse2, avx2, got \"avx3\"");
  EXPECT_NO_THROW(check::one_of("S.isa", "sse2", {"auto", "sse2", "avx2"}));
  EXPECT_EQ(message_of([] { check::fail_text("S.c", "must be present", "absent"); }), "S.c must be present, got absent");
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
