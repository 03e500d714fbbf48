/* Instantiates the `cellnet` tracepoint provider inside the runtime library: linked into every program that
 * runs a cell, never a plugin, so it is never unloaded while a session may still refer to it. */
#define LTTNG_UST_TRACEPOINT_CREATE_PROBES
#define LTTNG_UST_TRACEPOINT_DEFINE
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
