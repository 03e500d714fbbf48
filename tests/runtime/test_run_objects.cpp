// SPDX-License-Identifier: Apache-2.0
// A fresh start removes the plugins' run objects of its cell, whichever plugin made them, and nobody else's.
#include "device/run_objects.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <string>

#include "cellnet/plugin/run_objects.hpp"
#include "unique_cell.hpp"

namespace cellnet::runtime::detail {
namespace {

bool make_object(const std::string& name) {
  const int fd = ::shm_open(("/" + name).c_str(), O_CREAT | O_RDWR, 0600);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

bool exists(const std::string& name) {
  const int fd = ::shm_open(("/" + name).c_str(), O_RDONLY, 0);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

TEST(RunObjects, AFreshStartRemovesEveryRunObjectOfItsCellAndNoOther) {
  const std::string cell = test::unique_cell("runobj");
  const std::string other = cell + "x";  // a longer name with the same beginning
  ASSERT_TRUE(make_object(plugin::run_object_name(cell, "world")));
  ASSERT_TRUE(make_object(plugin::run_object_name(cell, "model")));
  ASSERT_TRUE(make_object(plugin::run_object_name(other, "world")));
  EXPECT_EQ(remove_run_objects(cell), 2);
  EXPECT_FALSE(exists(plugin::run_object_name(cell, "world")));
  EXPECT_FALSE(exists(plugin::run_object_name(cell, "model")));
  EXPECT_TRUE(exists(plugin::run_object_name(other, "world"))) << "another cell's objects stay";
  EXPECT_EQ(remove_run_objects(other), 1);
  EXPECT_EQ(remove_run_objects(cell), 0) << "nothing left";
}

}  // namespace
}  // namespace cellnet::runtime::detail
