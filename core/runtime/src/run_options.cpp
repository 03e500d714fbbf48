// The process-wide stop requests of `cellnet run`.
#include "cellnet/runtime/run_options.hpp"

namespace cellnet::runtime {
namespace {

// At namespace scope, not a function's static: a signal handler may be the first to touch it.
StopRequests g_requests;

}  // namespace

StopRequests& stop_requests() { return g_requests; }

}  // namespace cellnet::runtime
