#pragma once
// What a run does when its recording fails (a full disk, a file size limit, an I/O error):
// the setup's "recording": {"on_failure": "stop" | "continue"}, ehss-cli's --record-failure,
// the GUI setup's "On recording failure" box.
//   stop      (the default) the run ends at once: a rig through the safety supervisor's trip
//             (valve to safe, cause "recording failed: FILE: ...: strerror (errno N)"), a
//             simulation at the next tick
//   continue  the run goes on unrecorded, with a warning event (and the GUI's banner)
// Either way the run's result fails (ok false, exit code 1) naming the file and errno.
#include <string>

namespace ehss::session {

enum class RecordingFailure { Stop, Continue };

const char* recordingFailureName(RecordingFailure policy);  // "stop", "continue"
// Throws std::invalid_argument naming field, the value and the allowed values.
RecordingFailure parseRecordingFailure(const std::string& text, const std::string& field);

}  // namespace ehss::session
