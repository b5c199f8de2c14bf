#pragma once
// Export of one recorded run (RunHistory), with what that run ran with, never the current
// setup: a recording in core/io's format (io::writeRecording, Recording.h), CSV or MAT, so
// ehss-cli replay and io::readRecording read every export. One row per tick, the run's
// signals and every lane's (the columns of experiment/SignalCatalogue.h, SI units); the header
// holds the experiment, controller, profile, sample time, lanes and the run's effective
// parameter set at its start, and under "run" its label, backend, the parameter edits applied
// during it ("edits") and its run events ("events"). Qt-free.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "session/RunHistory.h"

namespace ehss::session {

// The header's "run" object of an export of run.
nlohmann::json runExportHeader(const RunRecord& run);

// Throws std::runtime_error naming the file and the reason (errno: e.g. "No space left on
// device") on an I/O failure (the file then holds what was flushed, without the end marker:
// replay reads it as incomplete); std::invalid_argument if the run has no samples or the path
// does not end in the function's extension. Returns the rows written (ticks every lane has).
std::size_t exportRunCsv(const std::string& path, const RunRecord& run);
std::size_t exportRunMat(const std::string& path, const RunRecord& run);

}  // namespace ehss::session
