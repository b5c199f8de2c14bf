#pragma once
// Export of one recorded run (RunHistory), with what that run ran with, never the current
// setup. CSV (SI units, stated in the header): '#' header lines with the experiment,
// controller, backend, profile, lanes, one '# param KEY=VALUE UNIT' line per parameter (the
// run's effective set at its start), the parameter edits applied during the run
// ('# event ...') and its run events ('# run_event ...'), then one row per lane and tick.
// MAT through core/io's recorder (one row per tick, the run's parameters in header_json).
// Qt-free.
#include <cstddef>
#include <string>

#include "RunHistory.h"

namespace ehss::ui {

// Throws std::runtime_error naming the file on I/O failure, std::invalid_argument if the run
// has no samples. Returns the rows written (CSV: lanes x ticks; MAT: ticks).
std::size_t exportRunCsv(const std::string& path, const RunRecord& run);
std::size_t exportRunMat(const std::string& path, const RunRecord& run);

}  // namespace ehss::ui
