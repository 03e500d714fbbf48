// SPDX-License-Identifier: Apache-2.0
/* The `cellnet` tracepoint provider package: the probes of cellnet_tracepoints.h, in a library of their own that
 * links LTTng-UST, loaded by a process only when it runs a cell (lttng_provider.cpp) and never unloaded, so no
 * session can refer to a probe that is gone. */
#define LTTNG_UST_TRACEPOINT_CREATE_PROBES
#include "trace/lttng/cellnet_tracepoints.h"
