// SPDX-License-Identifier: Apache-2.0
/* The `cellnet` tracepoints' call sites, in the runtime. The probes themselves are the provider library
 * libcellnet_lttng_provider.so (lttng_provider.c), which lttng_provider.cpp loads when a cell starts: only a
 * process that runs a cell maps LTTng-UST (its constructor starts two threads and reads every loaded library's
 * ELF headers), and until the provider is loaded every tracepoint here is off. */
#define LTTNG_UST_TRACEPOINT_DEFINE
#define LTTNG_UST_TRACEPOINT_PROBE_DYNAMIC_LINKAGE
#include "trace/lttng/cellnet_tracepoints.h"

#include "trace/lttng/lttng_calls.h"

void cellnet_lttng_fire(const char *cell, const char *transition, uint64_t seq) {
  lttng_ust_tracepoint(cellnet, fire, cell, transition, seq);
}

void cellnet_lttng_command(const char *cell, const char *place, const char *device, const char *command,
                           uint64_t seq) {
  lttng_ust_tracepoint(cellnet, command, cell, place, device, command, seq);
}

void cellnet_lttng_status(const char *cell, const char *place, uint64_t seq, int done) {
  lttng_ust_tracepoint(cellnet, status, cell, place, seq, done);
}

int cellnet_lttng_enabled(void) {
  return lttng_ust_tracepoint_enabled(cellnet, fire) || lttng_ust_tracepoint_enabled(cellnet, command) ||
         lttng_ust_tracepoint_enabled(cellnet, status);
}
