// SPDX-License-Identifier: Apache-2.0
/* The LTTng-UST tracepoint provider `cellnet`: firings, commands and statuses of a running cell.
 * Read by lttng_probes.c (which instantiates the probes) only; C++ code calls detail/lttng_trace.hpp. */
#undef LTTNG_UST_TRACEPOINT_PROVIDER
#define LTTNG_UST_TRACEPOINT_PROVIDER cellnet

#undef LTTNG_UST_TRACEPOINT_INCLUDE
#define LTTNG_UST_TRACEPOINT_INCLUDE "trace/lttng/cellnet_tracepoints.h"

#if !defined(CELLNET_TRACEPOINTS_H) || defined(LTTNG_UST_TRACEPOINT_HEADER_MULTI_READ)
#define CELLNET_TRACEPOINTS_H

#include <lttng/tracepoint.h>
#include <stdint.h>

LTTNG_UST_TRACEPOINT_EVENT(cellnet, fire,
    LTTNG_UST_TP_ARGS(const char *, cell, const char *, transition, uint64_t, seq),
    LTTNG_UST_TP_FIELDS(lttng_ust_field_string(cell, cell) lttng_ust_field_string(transition, transition)
                            lttng_ust_field_integer(uint64_t, seq, seq)))

LTTNG_UST_TRACEPOINT_EVENT(cellnet, command,
    LTTNG_UST_TP_ARGS(const char *, cell, const char *, place, const char *, device, const char *, command,
                      uint64_t, seq),
    LTTNG_UST_TP_FIELDS(lttng_ust_field_string(cell, cell) lttng_ust_field_string(place, place)
                            lttng_ust_field_string(device, device) lttng_ust_field_string(command, command)
                                lttng_ust_field_integer(uint64_t, seq, seq)))

LTTNG_UST_TRACEPOINT_EVENT(cellnet, status,
    LTTNG_UST_TP_ARGS(const char *, cell, const char *, place, uint64_t, seq, int, done),
    LTTNG_UST_TP_FIELDS(lttng_ust_field_string(cell, cell) lttng_ust_field_string(place, place)
                            lttng_ust_field_integer(uint64_t, seq, seq) lttng_ust_field_integer(int, done, done)))

#endif /* CELLNET_TRACEPOINTS_H */

#include <lttng/tracepoint-event.h>
