#pragma once
// ehss-cli run: one run session (core/session) to its end, presented as the table or the one
// JSON object of --json. A simulation runs the lanes in lockstep as fast as possible; a rig
// (--backend modbus://HOST:PORT) is paced by LiveRun at 1x and guarded by the SafetySupervisor.
#include "session/Session.h"

namespace ehss::cli {

// Returns the exit code: 0 ok; 1 the run failed, tripped, was interrupted, its rig did not
// start or its recording failed (the report is printed all the same). Bad input throws
// std::invalid_argument (exit 2).
int runSession(const session::RunRequest& request, bool json);

}  // namespace ehss::cli
