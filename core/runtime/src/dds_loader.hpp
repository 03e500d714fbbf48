// SPDX-License-Identifier: Apache-2.0
#pragma once
// Cyclone DDS on demand: the DDS parts a cell asks for (`split.transport: dds`, a part started alone, `ros.topics`)
// come from libcellnet_ipc_dds.so, opened the first time one is needed, so that a command or a cell that uses no
// DDS never maps Cyclone, libssl, libcrypto or iceoryx.

#include <string_view>

#include "cellnet/ipc/dds_library.hpp"
#include "cellnet/ipc/result.hpp"

namespace cellnet::runtime::detail {

/// libcellnet_ipc_dds.so's table, from this program's own library directories. Refused when it cannot be loaded:
/// the message says what asked for DDS (`asked_by`, e.g. "`split.transport: dds`"), then names the library, the
/// directories searched, or what dlopen said.
/// @note Any thread; the first call blocks while the library and Cyclone DDS are mapped; it stays loaded.
ipc::Result<const ipc::DdsLibrary*> dds_library(std::string_view asked_by);

}  // namespace cellnet::runtime::detail
