#include "session/RecordingPolicy.h"

#include <stdexcept>

namespace ehss::session {

const char* recordingFailureName(RecordingFailure policy) {
    return policy == RecordingFailure::Continue ? "continue" : "stop";
}

RecordingFailure parseRecordingFailure(const std::string& text, const std::string& field) {
    if (text == "stop") return RecordingFailure::Stop;
    if (text == "continue") return RecordingFailure::Continue;
    throw std::invalid_argument(field + " = '" + text + "' is not a choice; allowed: stop (end the run safely), "
                                "continue (run on unrecorded, with a warning)");
}

}  // namespace ehss::session
