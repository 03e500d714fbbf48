// SPDX-License-Identifier: Apache-2.0
// A split cell's shared segment, made by its launcher, or by the first of its parts started one by one.
#include "split/split_segment.hpp"

#include <string>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/ipc/names.hpp"
#include "supervisor/cell_variables.hpp"

namespace cellnet::runtime::detail {

std::optional<ipc::CellSegment> make_split_segment(const CellConfig& config, const net::CompiledNet& whole,
                                                   bool resume, std::ostream& err, ipc::ErrorCode* code_out) {
  const auto unknown = unknown_writers(whole, config.devices, config.cell);
  for (const auto& d : unknown) err << base::format_compiler_style(d) << "\n";
  if (!unknown.empty()) return std::nullopt;
  const auto mode = static_cast<unsigned>(std::stoul(config.segment_mode, nullptr, 8));
  ipc::SegmentOptions options{ipc::segment_name(config.cell), config.cell, mode, resume};
  options.keep_holders = true;
  // The variables go in before the segment is ready: a part started on its own attaches the moment it is, and
  // its devices write at once; defining them after would race those writes (and another part's own defines)
  // for the table's cells.
  std::string error;
  const auto define = [&](ipc::SegmentLayout& layout) {
    define_net_variables(
        layout.variables, whole,
        [&config](const std::string& name) {
          return static_cast<ipc::EndpointId>(find_device(config.devices, name).value_or(ipc::no_endpoint));
        },
        error);
  };
  options.before_ready = define;
  auto segment = ipc::CellSegment::create(options);
  if (!segment) {
    if (code_out != nullptr) *code_out = segment.error().code;
    err << base::format_compiler_style({{config.file}, "cell '" + config.cell + "': " + segment.error().message})
        << "\n";
    return std::nullopt;
  }
  // A segment taken over (resumed) was ready already: its variables are kept, and one the net adds is defined
  // now, as before.
  if (segment.value().origin() == ipc::SegmentOrigin::RESUMED) define(segment.value().layout());
  if (!error.empty()) {
    err << error << "\n";
    return std::nullopt;
  }
  return std::move(segment.value());
}

}  // namespace cellnet::runtime::detail
