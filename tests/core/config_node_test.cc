// SPDX-License-Identifier: BSD-3-Clause
#include "core/config_node.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"

namespace dexplan {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ConfigNodeTest, ReadsTypedValues) {
  const ConfigNode root = ConfigNode::LoadString(
      "a: 1.5\nb: 3\nc: true\nd: hello\ne: [1, 2, 3]\n", "t.yaml");
  EXPECT_EQ(root.GetDouble("a"), 1.5);
  EXPECT_EQ(root.GetInt("b"), 3);
  EXPECT_TRUE(root.GetBool("c", false));
  EXPECT_EQ(root.GetString("d"), "hello");
  EXPECT_EQ(root.GetVector3("e"), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(root.GetDouble("missing", 7.0), 7.0);
  EXPECT_EQ(root.Child("e").key_path(), "e");
  EXPECT_EQ(root.Child("e").line(), 5);
}

TEST(ConfigNodeTest, MissingKeyNamesFileLineAndKey) {
  const ConfigNode root = ConfigNode::LoadString("outer:\n  x: 1\n", "t.yaml");
  const std::string msg = ErrorOf([&] { root.Child("outer").GetDouble("y"); });
  EXPECT_THAT(msg, HasSubstr("t.yaml:2: outer.y: missing required key 'y'"));
}

TEST(ConfigNodeTest, WrongTypeNamesKeyAndValue) {
  const ConfigNode root = ConfigNode::LoadString("x: 1\ny: abc\nz: [1, 2]\n", "t.yaml");
  EXPECT_THAT(ErrorOf([&] { root.GetDouble("y"); }),
              HasSubstr("t.yaml:2: y: expected a finite number, got 'abc'"));
  EXPECT_THAT(ErrorOf([&] { root.GetVector3("z"); }),
              HasSubstr("t.yaml:3: z: expected a list of 3 finite numbers"));
  EXPECT_THAT(ErrorOf([&] { root.GetInt("y"); }), HasSubstr("expected an integer"));
  EXPECT_THAT(ErrorOf([&] { root.Child("x").Elements(); }), HasSubstr("expected a list"));
}

TEST(ConfigNodeTest, RejectsNonFiniteNumbers) {
  const ConfigNode root = ConfigNode::LoadString("a: .nan\nb: .inf\nc: -.inf\n", "t.yaml");
  for (const char* key : {"a", "b", "c"}) {
    EXPECT_THAT(ErrorOf([&] { root.GetDouble(key); }), HasSubstr("expected a finite number"))
        << key;
  }
}

TEST(ConfigNodeTest, UnknownAndDuplicateKeys) {
  const ConfigNode root = ConfigNode::LoadString("a: 1\nbogus: 2\n", "t.yaml");
  EXPECT_THAT(ErrorOf([&] { root.ExpectKeys({"a", "b"}); }),
              HasSubstr("t.yaml:2: bogus: unknown key 'bogus' (allowed here: a, b)"));
  const ConfigNode dup = ConfigNode::LoadString("a: 1\na: 2\n", "t.yaml");
  EXPECT_THAT(ErrorOf([&] { dup.ExpectKeys({"a"}); }), HasSubstr("duplicate key"));
}

TEST(ConfigNodeTest, ExpectOneOf) {
  const ConfigNode both = ConfigNode::LoadString("p: 1\nq: 2\n", "t.yaml");
  EXPECT_THAT(ErrorOf([&] { both.ExpectOneOf({"p", "q"}); }), HasSubstr("exclude each other"));
  const ConfigNode none = ConfigNode::LoadString("r: 1\n", "t.yaml");
  EXPECT_THAT(ErrorOf([&] { none.ExpectOneOf({"p", "q"}); }),
              HasSubstr("expected one of the keys: p, q"));
  EXPECT_EQ(ConfigNode::LoadString("q: 1\n", "t.yaml").ExpectOneOf({"p", "q"}), "q");
}

TEST(ConfigNodeTest, SequenceElementsCarryIndexInKeyPath) {
  const ConfigNode root = ConfigNode::LoadString("list:\n  - {v: 1}\n  - {v: x}\n", "t.yaml");
  const auto elements = root.Child("list").Elements();
  ASSERT_EQ(elements.size(), 2u);
  EXPECT_THAT(ErrorOf([&] { elements[1].GetDouble("v"); }),
              HasSubstr("t.yaml:3: list[1].v: expected a finite number, got 'x'"));
}

TEST(ConfigNodeTest, SyntaxErrorNamesLine) {
  EXPECT_THAT(ErrorOf([] { ConfigNode::LoadString("a: [1, 2\nb: 3\n", "bad.yaml"); }),
              HasSubstr("bad.yaml:"));
  EXPECT_THAT(ErrorOf([] { ConfigNode::LoadString("", "empty.yaml"); }),
              HasSubstr("empty.yaml: expected a YAML map"));
  EXPECT_THAT(ErrorOf([] { ConfigNode::LoadFile("/nonexistent/dir/x.yaml"); }),
              HasSubstr("/nonexistent/dir/x.yaml: cannot open file"));
}

TEST(ConfigNodeTest, ReadPoseForms) {
  const ConfigNode root = ConfigNode::LoadString(
      "a: {xyz: [1, 2, 3], rpy_deg: [0, 0, 90]}\n"
      "b: {rpy: [0, 0, 1.5707963267948966]}\n"
      "c: {quat: [0.7071067811865476, 0, 0, 0.7071067811865476]}\n"
      "d: {rpy: [0, 0, 0], quat: [1, 0, 0, 0]}\n"
      "e: {quat: [1, 1, 0, 0]}\n"
      "f: {xyz: [0, 0, 0], scale: 2}\n",
      "t.yaml");
  const Eigen::Isometry3d a = ReadPose(root.Child("a"));
  EXPECT_TRUE(a.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE((a.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(ReadPose(root.Child("b")).linear().isApprox(a.linear(), 1e-12));
  EXPECT_TRUE(ReadPose(root.Child("c")).linear().isApprox(a.linear(), 1e-12));
  EXPECT_THAT(ErrorOf([&] { ReadPose(root.Child("d")); }),
              HasSubstr("at most one of rpy, rpy_deg, quat"));
  EXPECT_THAT(ErrorOf([&] { ReadPose(root.Child("e")); }), HasSubstr("a unit quaternion"));
  EXPECT_THAT(ErrorOf([&] { ReadPose(root.Child("f")); }), HasSubstr("unknown key 'scale'"));
}

TEST(ConfigNodeTest, ResolvePathIsRelativeToTheFile) {
  const ConfigNode root = ConfigNode::LoadString("a: 1\n", "some/dir/t.yaml");
  EXPECT_EQ(root.ResolvePath("x.stl"), std::filesystem::path("some/dir/x.stl"));
  EXPECT_EQ(root.ResolvePath("/abs/x.stl"), std::filesystem::path("/abs/x.stl"));
}

}  // namespace
}  // namespace dexplan
