// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The vocabulary of the cell's trace ring: what each event kind's subject and values mean.

#include <cstddef>
#include <cstdint>

namespace cellnet::runtime {

/// Bytes of a status's message one STATUS_TEXT trace event carries (in its values[1..4]).
inline constexpr std::size_t STATUS_TEXT_BYTES = 4 * sizeof(std::uint64_t);
/// Values a SAMPLE event carries itself; the rest of a sample's values go in SAMPLE_VALUES events before it.
inline constexpr std::size_t SAMPLE_EVENT_VALUES = 3;
/// Values one SAMPLE_VALUES trace event carries (in its values[1..4]).
inline constexpr std::size_t SAMPLE_MORE_VALUES = 4;

/// Kinds of the events the supervisor writes to the cell's trace ring (ipc::TraceEvent::kind).
enum class TraceKind : std::uint32_t {
  FIRE = 1,     ///< subject: transition; values[0]: firing seq
  COMMAND = 2,  ///< subject: place; values[0]: command seq; values[1]: device index
  STATUS = 3,   ///< subject: place; values[0]: command seq; values[1]: 1 done, 2 failed
  SIGNAL = 4,   ///< subject: signal; values[0]: new value
  ALARM = 5,    ///< subject: alarm signal; values[0]: place
  DEVICE = 6,   ///< subject: device index; values[0]: 1 attached, 2 lost, 3 detached
  SAMPLE = 7,   ///< subject: sample id (`status --json` "samples" names it); values[0]: device index;
                ///< values[1]: value count; values[2..4]: the first three values (IEEE doubles as bits); the
                ///< rest come in the SAMPLE_VALUES events right before it
  FORCE = 8,    ///< subject: signal; values[0]: 1 forced, 0 released; values[1]: the value it has now
  RELOAD = 9,   ///< subject: new generation; values[0]: old content hash; values[1]: new content hash;
                ///< values[2]: places, values[3]: transitions of the new net (ids of later events refer to it)
  STATUS_TEXT = 10,  ///< part of the message of the STATUS event that follows: subject: its byte offset;
                     ///< values[0]: command seq; values[1..4]: up to STATUS_TEXT_BYTES bytes of text (0-padded)
  CHOICE = 11,  ///< the upper level chose a transition of an external conflict (it fires next): subject: the
                ///< transition; values[0]: its decision place
  SAMPLE_VALUES = 12,  ///< more values of the SAMPLE event that follows: subject: its sample id; values[0]: the
                       ///< index of the first value here (3, 7, 11, ...); values[1..4]: up to SAMPLE_MORE_VALUES
                       ///< values (IEEE doubles as bits)
  // 20 and up: breakpoints (kept apart from the kinds other parts append after 6).
  HOLD = 20,    ///< subject: transition; values[0]: 1 the engine holds before it, 0 it was continued
};

}  // namespace cellnet::runtime
