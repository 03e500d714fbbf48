// SPDX-License-Identifier: Apache-2.0
// What a split cell's parts are named by: each part's journal beside the cell's (issue 15).
#include <gtest/gtest.h>

#include "cellnet/runtime/split_plan.hpp"

namespace cellnet::runtime {
namespace {

TEST(SplitPlanNames, APartJournalHasItsControllerBeforeTheExtension) {
  EXPECT_EQ(part_journal_path("/var/lib/cellnet/cell.journal", "arm"), "/var/lib/cellnet/cell.arm.journal");
  EXPECT_EQ(part_journal_path("cell.journal", "mobile"), "cell.mobile.journal");
  EXPECT_EQ(part_journal_path("/tmp/log", "arm"), "/tmp/log.arm");
}

TEST(SplitPlanNames, NoJournalGivesNoPartJournal) { EXPECT_EQ(part_journal_path("", "arm"), ""); }

}  // namespace
}  // namespace cellnet::runtime
