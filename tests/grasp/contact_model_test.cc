// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/contact_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"

namespace dexplan {
namespace {

TEST(ContactModelTest, NamesRoundTrip) {
  for (ContactType t : {ContactType::kPointWithFriction, ContactType::kSoftFinger,
                        ContactType::kFrictionless}) {
    EXPECT_EQ(ParseContactType(ToString(t), "x"), t);
  }
  try {
    ParseContactType("sticky", "q.yaml:3: contact.type");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("q.yaml:3: contact.type"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'sticky'"));
  }
}

TEST(ContactModelTest, DefaultsAreTheSeedPapersAndValidate) {
  const ContactModelOptions options;
  EXPECT_EQ(options.type, ContactType::kPointWithFriction);
  EXPECT_EQ(options.mu, 0.8);
  EXPECT_EQ(options.cone_edges, 8);
  EXPECT_NO_THROW(options.Validate("x"));
  ContactModelOptions bad = options;
  bad.cone_edges = 2;
  EXPECT_THROW(bad.Validate("x"), InputError);
  bad = options;
  bad.mu = -0.1;
  EXPECT_THROW(bad.Validate("x"), InputError);
  bad = options;
  bad.torsional_friction = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(bad.Validate("x"), InputError);
}

}  // namespace
}  // namespace dexplan
