// SPDX-License-Identifier: BSD-3-Clause
#include "core/option_table.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/checks.h"
#include "core/config_node.h"
#include "core/errors.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using ::testing::HasSubstr;
using test::InputErrorMessage;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Inner {
  int count = 3;
  bool flag = true;
};

enum class Colour { kRed, kGreen };

struct Outer {
  double rate = 0.5;
  double budget = kInf;
  Colour colour = Colour::kRed;
  Inner inner;
};

const OptionTable<Inner>& InnerTable() {
  static const OptionTable<Inner> table =
      OptionTable<Inner>().Integer("count", &Inner::count, AtLeast(1)).Flag("flag", &Inner::flag);
  return table;
}

const OptionTable<Outer>& OuterTable() {
  static const OptionTable<Outer> table =
      OptionTable<Outer>()
          .Number("rate", &Outer::rate, OpenUnitInterval())
          .Number("budget", &Outer::budget, NonNegativeOrInfinity("a time >= 0 (or .inf)"))
          .Choice("colour", &Outer::colour, {{"red", Colour::kRed}, {"green", Colour::kGreen}})
          .Struct("inner", &Outer::inner, InnerTable())
          .Check([](const Outer& o, const std::string& where) {
            if (o.inner.count > 5 && o.rate > 0.9) {
              throw InputError(JoinKeyPath(where, "rate") + ": expected <= 0.9 with count > 5");
            }
          });
  return table;
}

Outer Read(const std::string& text) {
  Outer o;
  OuterTable().Read(ConfigNode::LoadString(text, "t.yaml"), &o);
  return o;
}

TEST(NumberRangeTest, EndsInfinitiesAndNan) {
  EXPECT_TRUE(Positive().Contains(1e-300));
  EXPECT_FALSE(Positive().Contains(0.0));
  EXPECT_FALSE(Positive().Contains(kInf));
  EXPECT_FALSE(Positive().Contains(std::nan("")));
  EXPECT_TRUE(NonNegative().Contains(0.0));
  EXPECT_FALSE(NonNegative().Contains(kInf));
  EXPECT_TRUE(NonNegativeOrInfinity("x").Contains(kInf));
  EXPECT_FALSE(NonNegativeOrInfinity("x").Contains(std::nan("")));
  EXPECT_FALSE(OpenUnitInterval().Contains(1.0));
  EXPECT_TRUE(AtLeast(2).Contains(2));
  EXPECT_FALSE(AtLeast(2).Contains(1));
  EXPECT_EQ(AtLeast(2).expected, "an integer >= 2");
  EXPECT_FALSE(Positive().AcceptsInfinity());
  EXPECT_TRUE(NonNegativeOrInfinity("x").AcceptsInfinity());
}

TEST(NumberRangeTest, RequireNamesThePathAndTheValue) {
  EXPECT_NO_THROW(Require(0.5, OpenUnitInterval(), "a.b"));
  EXPECT_EQ(InputErrorMessage([] { Require(0.0, Positive(), "solver.tolerance"); }),
            "solver.tolerance: expected a finite number > 0, got 0");
  EXPECT_EQ(JoinKeyPath("", "k"), "k");
  EXPECT_EQ(JoinKeyPath("a.b", "k"), "a.b.k");
  EXPECT_EQ(JoinKeyPath("f.yaml: ", "k"), "f.yaml: k");
}

TEST(OptionTableTest, FormatYamlNumberRoundTripsExactly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-300.0, 300.0);
  std::uniform_real_distribution<double> mantissa(1.0, 10.0);
  for (int i = 0; i < 2000; ++i) {
    const double value = mantissa(rng) * std::pow(10.0, exponent(rng)) * (i % 2 ? -1.0 : 1.0);
    const std::string text = "v: " + FormatYamlNumber(value);
    EXPECT_EQ(ConfigNode::LoadString(text, "t").GetDouble("v"), value) << text;
  }
  EXPECT_EQ(FormatYamlNumber(kInf), ".inf");
  EXPECT_EQ(FormatYamlNumber(-kInf), "-.inf");
  // Integral values keep a '.0', so readers that type scalars by spelling see a float.
  EXPECT_EQ(FormatYamlNumber(1.0), "1.0");
  EXPECT_EQ(FormatYamlNumber(-3.0), "-3.0");
  EXPECT_EQ(FormatYamlNumber(0.25), "0.25");
  EXPECT_EQ(FormatYamlNumber(1e300), "1e+300");
  EXPECT_EQ(ConfigNode::LoadString("v: .inf", "t").Child("v").AsDoubleOrInfinity(), kInf);
  EXPECT_EQ(ConfigNode::LoadString("v: -.inf", "t").Child("v").AsDoubleOrInfinity(), -kInf);
}

TEST(OptionTableTest, ReadsPresentKeysAndKeepsTheOthers) {
  const Outer o = Read("rate: 0.25\ninner: {count: 4}\ncolour: green\n");
  EXPECT_EQ(o.rate, 0.25);
  EXPECT_EQ(o.budget, kInf);
  EXPECT_EQ(o.colour, Colour::kGreen);
  EXPECT_EQ(o.inner.count, 4);
  EXPECT_TRUE(o.inner.flag);
  EXPECT_EQ(Read("budget: .inf\n").budget, kInf);
  EXPECT_EQ(Read("budget: 2\n").budget, 2.0);
  EXPECT_EQ(Read("inner: null\n").inner.count, 3);
}

TEST(OptionTableTest, ReadErrorsNameFileLineKeyPathAndValue) {
  EXPECT_EQ(InputErrorMessage([] { Read("inner:\n  count: 0\n"); }),
            "t.yaml:2: inner.count: expected an integer >= 1, got '0'");
  EXPECT_EQ(InputErrorMessage([] { Read("rate: .inf\n"); }),
            "t.yaml:1: rate: expected a finite number, got '.inf'");
  EXPECT_EQ(InputErrorMessage([] { Read("budget: .nan\n"); }),
            "t.yaml:1: budget: expected a number (or .inf), got '.nan'");
  EXPECT_EQ(InputErrorMessage([] { Read("colour: blue\n"); }),
            "t.yaml:1: colour: expected one of red, green, got 'blue'");
  EXPECT_THAT(InputErrorMessage([] { Read("inner: {cuont: 2}\n"); }),
              HasSubstr("inner.cuont: unknown key 'cuont' (allowed here: count, flag)"));
  EXPECT_THAT(InputErrorMessage([] { Read("inner: 3\n"); }), HasSubstr("expected a mapping of options"));
}

TEST(OptionTableTest, ValidateNamesTheFullKeyPathAndChecksRules) {
  Outer o;
  EXPECT_NO_THROW(OuterTable().Validate(o, "outer"));
  o.inner.count = 0;
  EXPECT_EQ(InputErrorMessage([&] { OuterTable().Validate(o, "outer"); }),
            "outer.inner.count: expected an integer >= 1, got 0");
  o = {};
  o.rate = 0.95;
  o.inner.count = 6;
  EXPECT_EQ(InputErrorMessage([&] { OuterTable().Validate(o, "outer"); }),
            "outer.rate: expected <= 0.9 with count > 5");
}

TEST(OptionTableTest, WriteReadsBackAndFirstDifferenceFindsEveryField) {
  Outer o;
  o.rate = 0.1 + 0.2;  // not a short decimal
  o.colour = Colour::kGreen;
  o.inner.flag = false;
  std::string yaml;
  OuterTable().Write(o, "", &yaml);
  EXPECT_EQ(yaml,
            "rate: 0.30000000000000004\nbudget: .inf\ncolour: green\ninner:\n  count: 3\n"
            "  flag: false\n");
  EXPECT_EQ(OuterTable().FirstDifference(Read(yaml), o), "");
  Outer other = o;
  other.inner.flag = true;
  EXPECT_EQ(OuterTable().FirstDifference(other, o, "outer"), "outer.inner.flag");
  other = o;
  other.budget = 1.0;
  EXPECT_EQ(OuterTable().FirstDifference(other, o), "budget");
  EXPECT_EQ(OuterTable().KeyPaths(),
            (std::vector<std::string>{"rate", "budget", "colour", "inner.count", "inner.flag"}));
}

}  // namespace
}  // namespace dexplan
