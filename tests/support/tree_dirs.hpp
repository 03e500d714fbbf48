// SPDX-License-Identifier: Apache-2.0
#pragma once
// The checkout's source and build folders, for the tests (every test object includes this header through
// -include). Their text lives in one generated file per test binary (tree_dirs.cpp.in) rather than in -D flags,
// so that every other object is the same in every checkout and the compiler cache shares it between them.

/// CMAKE_SOURCE_DIR of the tree the test was built in.
extern "C" const char cellnet_tree_source_dir[];
/// CMAKE_BINARY_DIR of the tree the test was built in.
extern "C" const char cellnet_tree_binary_dir[];

#define CELLNET_SOURCE_DIR cellnet_tree_source_dir
#define CELLNET_BINARY_DIR cellnet_tree_binary_dir
