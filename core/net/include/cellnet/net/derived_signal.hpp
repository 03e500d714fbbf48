// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Derived signals, the paper's sensing functions (section 2: "the sensing module tests a logical function of
/// sensor values and sends the result as a gate"): a named boolean expression over signals and the latest sample
/// values, written in the condition grammar of net/condition.hpp (`derived:` of a net file, nets/README.md
/// "Derived signals"). A name alone is a signal's truth; a name compared with a number is a sample value.

#include <cstdint>
#include <map>
#include <span>
#include <string>

#include "cellnet/base/diagnostic.hpp"
#include "cellnet/net/compiled_net.hpp"

namespace cellnet::net {

/// Checks the `derived:` section of an expanded net: names, what each expression reads (signals, `done:P`-style
/// status signals of action places, `DEVICE.SAMPLE[K]` values, derived signals declared before it), no
/// `enabled()` or `place:`. Problems go to `diagnostics` with FILE:LINE:COL.
void validate_derived(const Net& net, base::Diagnostics& diagnostics);

/// Adds the derived signals of a validated net to `compiled` (compile() calls it once the gates' signals are in):
/// their signals and inputs in the signal table, the samples they compare, who reads what.
void compile_derived(const Net& net, CompiledNet& compiled);

/// The value of a bound expression, from the signal values (0/1 per SignalId) and the latest sample values.
/// @note real-time safe: no allocation; recursion is bounded by MAX_CONDITION_DEPTH.
bool evaluate_derived(const Condition& expression, std::span<const std::uint8_t> signals,
                      std::span<const double> samples) noexcept;

/// `fixed` (signal name -> value, the analyser's `--gates`) with every derived signal whose inputs it all fixes
/// evaluated and added; a derived signal that reads a sample value, or a signal left free, stays free. A value
/// `fixed` gives a derived signal itself wins.
std::map<std::string, bool> fix_derived(const CompiledNet& net, const std::map<std::string, bool>& fixed);

}  // namespace cellnet::net
