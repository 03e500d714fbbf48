// SPDX-License-Identifier: Apache-2.0
// A split cell's outcome from its parts'.
#include <gtest/gtest.h>

#include "cellnet/runtime/outcome.hpp"

namespace cellnet::runtime {
namespace {

TEST(Outcome, AFaultAnywhereIsAFaultElseARefusalElseOk) {
  EXPECT_EQ(worse(Outcome::OK, Outcome::OK), Outcome::OK);
  EXPECT_EQ(worse(Outcome::OK, Outcome::REFUSED), Outcome::REFUSED);
  EXPECT_EQ(worse(Outcome::REFUSED, Outcome::OK), Outcome::REFUSED);
  EXPECT_EQ(worse(Outcome::REFUSED, Outcome::FAULT), Outcome::FAULT);
  EXPECT_EQ(worse(Outcome::FAULT, Outcome::OK), Outcome::FAULT);
  EXPECT_EQ(worse(Outcome::OK, Outcome::USAGE), Outcome::FAULT) << "a part that could not run";
  EXPECT_EQ(worse(Outcome::NO_CELL, Outcome::REFUSED), Outcome::FAULT);
}

}  // namespace
}  // namespace cellnet::runtime
