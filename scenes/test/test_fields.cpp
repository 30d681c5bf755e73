// scenes/fields.hpp on a struct with one field of every kind and rule: the
// table drives validate() (each rule rejects a bad value, naming the field
// and the value), the requirement texts, the ends of intervals, -1 as "off",
// the suite keys and the enum names.
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenes/fields.hpp"

namespace rappids {
namespace {

enum class Colour { kRed, kGreen, kBlue = 7 };
constexpr fields::Named<Colour> kColourNames[] = {{Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}};

struct Sample {
  double any = -3.0;
  double pos = 1.0;
  double nonneg = 0.0;
  double cc = 0.5;  // [0, 1]
  double oc = 1.0;  // (0, 1]
  double co = 0.0;  // [0, 1)
  double oo = 0.5;  // (0, 1)
  double limit = -1.0;
  int count = 3;
  int steps = 64;
  bool on = true;
  Colour colour = Colour::kGreen;

  static constexpr auto field_table() {
    using S = Sample;
    using namespace fields;
    return std::array{
        number("any", &S::any, finite()),
        number("pos", &S::pos, positive(), "m"),
        number("nonneg", &S::nonneg, non_negative(), "s"),
        number("cc", &S::cc, closed(0, 1)),
        number("oc", &S::oc, open_closed(0, 1)),
        number("co", &S::co, closed_open(0, 1)),
        number("oo", &S::oo, open(0, 1)),
        number("limit", &S::limit, positive().or_off(), "s").written_unless_default(),
        integer("count", &S::count, closed(1, 1'000'000).or_off()).suite_key("n"),
        integer("steps", &S::steps, positive()).not_in_suites(),
        flag("on", &S::on),
        choice<&S::colour>("colour", kColourNames).json_key("hue"),
    };
  }
  void validate() const { fields::validate(*this, "Sample"); }
};

std::string error_of(const Sample& s) {
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Fields, TheDefaultsPass) { EXPECT_EQ(error_of(Sample{}), ""); }

TEST(Fields, EachRuleRejectsABadValueNamingFieldRequirementAndValue) {
  struct Case {
    void (*set)(Sample&);
    const char* message;
  };
  const Case cases[] = {
      {[](Sample& s) { s.any = kNan; }, "Sample.any must be finite, got nan"},
      {[](Sample& s) { s.any = -kInf; }, "Sample.any must be finite, got -inf"},
      {[](Sample& s) { s.pos = 0.0; }, "Sample.pos must be finite and > 0, got 0"},
      {[](Sample& s) { s.pos = kInf; }, "Sample.pos must be finite and > 0, got inf"},
      {[](Sample& s) { s.nonneg = -0.25; }, "Sample.nonneg must be finite and >= 0, got -0.25"},
      {[](Sample& s) { s.cc = 1.5; }, "Sample.cc must be in [0, 1], got 1.5"},
      {[](Sample& s) { s.oc = 0.0; }, "Sample.oc must be in (0, 1], got 0"},
      {[](Sample& s) { s.co = 1.0; }, "Sample.co must be in [0, 1), got 1"},
      {[](Sample& s) { s.oo = 1.0; }, "Sample.oo must be in (0, 1), got 1"},
      {[](Sample& s) { s.oo = kNan; }, "Sample.oo must be in (0, 1), got nan"},
      {[](Sample& s) { s.limit = -2.0; }, "Sample.limit must be finite and > 0, or -1 (off), got -2"},
      {[](Sample& s) { s.limit = 0.0; }, "Sample.limit must be finite and > 0, or -1 (off), got 0"},
      {[](Sample& s) { s.count = 0; }, "Sample.count must be in [1, 1000000], or -1 (off), got 0"},
      {[](Sample& s) { s.count = 1'000'001; }, "Sample.count must be in [1, 1000000], or -1 (off), got 1000001"},
      {[](Sample& s) { s.steps = 0; }, "Sample.steps must be > 0, got 0"},
      {[](Sample& s) { s.colour = static_cast<Colour>(5); }, "Sample.colour must be one of red | green | blue, got 5"},
  };
  for (const Case& c : cases) {
    Sample s;
    c.set(s);
    EXPECT_EQ(error_of(s), c.message);
  }
}

TEST(Fields, IntervalEndsAndOffAreAsWritten) {
  const auto ok = [](void (*set)(Sample&)) {
    Sample s;
    set(s);
    return error_of(s).empty();
  };
  EXPECT_TRUE(ok([](Sample& s) { s.cc = 0.0; }));
  EXPECT_TRUE(ok([](Sample& s) { s.cc = 1.0; }));
  EXPECT_TRUE(ok([](Sample& s) { s.oc = 1.0; }));
  EXPECT_TRUE(ok([](Sample& s) { s.co = 0.0; }));
  EXPECT_TRUE(ok([](Sample& s) { s.oo = 1e-300; }));
  EXPECT_TRUE(ok([](Sample& s) { s.limit = 0.5; }));
  EXPECT_TRUE(ok([](Sample& s) { s.count = -1; }));
  EXPECT_TRUE(ok([](Sample& s) { s.count = 1'000'000; }));
  EXPECT_TRUE(ok([](Sample& s) { s.nonneg = 0.0; }));
  EXPECT_TRUE(ok([](Sample& s) { s.colour = Colour::kBlue; }));
  EXPECT_FALSE(ok([](Sample& s) { s.steps = -1; }));  // -1 is "off" only where the rule says so
  EXPECT_FALSE(ok([](Sample& s) { s.pos = -1.0; }));
}

TEST(Fields, RequirementTextsCarryTheUnit) {
  const auto table = Sample::field_table();
  EXPECT_EQ(table[1].requirement_with_unit(), "must be finite and > 0 [m]");
  EXPECT_EQ(table[2].requirement_with_unit(), "must be finite and >= 0 [s]");
  EXPECT_EQ(table[3].requirement_with_unit(), "must be in [0, 1]");
  EXPECT_EQ(table[7].requirement_with_unit(), "must be finite and > 0, or -1 (off) [s]");
  EXPECT_EQ(table[10].requirement(), "");  // a flag: any bool
}

TEST(Fields, KeysFollowTheTable) {
  EXPECT_EQ(fields::suite_keys<Sample>(),
            (std::vector<std::string>{"any", "pos", "nonneg", "cc", "oc", "co", "oo", "limit", "n", "on", "colour"}));
  const auto table = Sample::field_table();
  EXPECT_EQ(table[8].suite_name(), "n");
  EXPECT_EQ(table[8].json_name(), "count");
  EXPECT_EQ(table[11].suite_name(), "colour");
  EXPECT_EQ(table[11].json_name(), "hue");
  EXPECT_EQ(table[7].written, fields::Written::kUnlessDefault);
  EXPECT_EQ(table[0].written, fields::Written::kAlways);
}

TEST(Fields, ChoicesByName) {
  const auto table = Sample::field_table();
  const fields::Field<Sample>& colour = table[11];
  Sample s;
  EXPECT_STREQ(colour.choice_name(s), "green");
  EXPECT_TRUE(colour.set_choice_by_name(s, "blue"));
  EXPECT_EQ(s.colour, Colour::kBlue);
  EXPECT_FALSE(colour.set_choice_by_name(s, "Blue"));
  EXPECT_EQ(s.colour, Colour::kBlue);
  s.colour = static_cast<Colour>(5);
  EXPECT_EQ(colour.choice_name(s), nullptr);
  EXPECT_STREQ(fields::name_of(kColourNames, Colour::kRed), "red");
  Colour c{};
  EXPECT_TRUE(fields::value_of(kColourNames, "blue", c));
  EXPECT_EQ(c, Colour::kBlue);
  EXPECT_FALSE(fields::value_of(kColourNames, "purple", c));
  EXPECT_EQ(fields::names_text(kColourNames), "red | green | blue");
}

TEST(Fields, SameAndValueReadTheMember) {
  const auto table = Sample::field_table();
  Sample a, b;
  b.count = 9;
  b.on = false;
  for (const fields::Field<Sample>& f : table) {
    const bool differs = std::string(f.name) == "count" || std::string(f.name) == "on";
    EXPECT_EQ(f.same(a, b), !differs) << f.name;
  }
  EXPECT_EQ(table[8].value(b), 9.0);
  EXPECT_EQ(table[10].value(b), 0.0);
  EXPECT_EQ(table[11].value(a), 1.0);
  EXPECT_EQ(table[0].value(a), -3.0);
}

// The table is a constant expression: it costs nothing at start-up.
static_assert(Sample::field_table().size() == 12);
static_assert(Sample::field_table()[9].in_suites == false);

}  // namespace
}  // namespace rappids
