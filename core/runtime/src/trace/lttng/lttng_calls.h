// SPDX-License-Identifier: Apache-2.0
/* The C functions the runtime calls to emit the `cellnet` LTTng tracepoints (lttng_probes.c). */
#ifndef CELLNET_LTTNG_CALLS_H
#define CELLNET_LTTNG_CALLS_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** A transition fired. */
void cellnet_lttng_fire(const char *cell, const char *transition, uint64_t seq);
/** An action place sent its command. */
void cellnet_lttng_command(const char *cell, const char *place, const char *device, const char *command,
                           uint64_t seq);
/** A command ended (done 1, failed 0). */
void cellnet_lttng_status(const char *cell, const char *place, uint64_t seq, int done);
/** Non-zero while an LTTng session has any cellnet event enabled. */
int cellnet_lttng_enabled(void);

#ifdef __cplusplus
}
#endif

#endif
