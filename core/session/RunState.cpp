#include "session/RunState.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace ehss::session {

namespace {

double systemNow_s() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string isoLocal(double epoch_s) {
    const auto secs = static_cast<std::time_t>(std::floor(epoch_s));
    const int ms = std::min(999, static_cast<int>(std::lround((epoch_s - static_cast<double>(secs)) * 1000.0)));
    std::tm tm{};
    localtime_r(&secs, &tm);
    char buf[40];
    const std::size_t n = std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
    std::snprintf(buf + n, sizeof buf - n, ".%03d", ms);
    return buf;
}

bool inLoop(RunState s) {
    return s == RunState::Approaching || s == RunState::Running || s == RunState::Paused || s == RunState::Holding;
}

// Inputs that come from the loop, not the operator: refusing them is not news for the log.
bool internalInput(RunInput in) {
    return in == RunInput::Activated || in == RunInput::ActivationFailed || in == RunInput::ApproachDone ||
           in == RunInput::Trip || in == RunInput::Fault || in == RunInput::Ended || in == RunInput::Failed ||
           in == RunInput::Warning;
}

}  // namespace

const char* runStateName(RunState s) {
    switch (s) {
        case RunState::Idle: return "idle";
        case RunState::Connecting: return "connecting";
        case RunState::Approaching: return "approaching";
        case RunState::Running: return "running";
        case RunState::Paused: return "paused";
        case RunState::Holding: return "holding";
        case RunState::Tripped: return "tripped";
        case RunState::FinishedComplete: return "finished (complete)";
        case RunState::FinishedIncomplete: return "finished (incomplete)";
    }
    return "?";
}

const char* runStateKey(RunState s) {
    switch (s) {
        case RunState::FinishedComplete: return "finished_complete";
        case RunState::FinishedIncomplete: return "finished_incomplete";
        default: return runStateName(s);
    }
}

const char* runInputName(RunInput in) {
    switch (in) {
        case RunInput::Start: return "start";
        case RunInput::Activated: return "activated";
        case RunInput::ActivationFailed: return "activation failed";
        case RunInput::ApproachDone: return "approach done";
        case RunInput::Pause: return "pause";
        case RunInput::Resume: return "resume";
        case RunInput::Trip: return "trip";
        case RunInput::Fault: return "fault";
        case RunInput::EmergencyStop: return "emergency stop";
        case RunInput::Rearm: return "re-arm";
        case RunInput::Stop: return "stop";
        case RunInput::Ended: return "ended";
        case RunInput::Failed: return "failed";
        case RunInput::Warning: return "warning";
    }
    return "?";
}

std::string formatRunClock(const RunClock& c) {
    if (!std::isfinite(c.experimentTime_s)) return "t -";
    char buf[64];
    std::snprintf(buf, sizeof buf, "t = %.3f s%s", c.experimentTime_s, c.approach ? " (approach)" : "");
    return buf;
}

RunStateMachine::Outcome RunStateMachine::check(RunInput in) const {
    const RunState s = state_;
    const auto refuse = [](const std::string& why) { return Outcome{false, why}; };
    const std::string noRun = "no run in progress";
    const std::string trippedWhy = "the run tripped (" + tripCause_ +
                                   "): it has ended; Stop or Re-arm ends it, then start a new run";
    switch (in) {
        case RunInput::Start:
            if (isLive(s)) return refuse(std::string("a run is already ") + runStateName(s));
            if (tripLatched_) return refuse("a trip is latched (" + tripCause_ + "): re-arm before starting");
            return {};
        case RunInput::Activated:
        case RunInput::ActivationFailed:
            return s == RunState::Connecting ? Outcome{} : refuse("not connecting");
        case RunInput::ApproachDone:
            return s == RunState::Approaching ? Outcome{} : refuse("not approaching");
        case RunInput::Pause:
            if (s == RunState::Approaching || s == RunState::Running) return {};
            if (s == RunState::Paused || s == RunState::Holding) return refuse("already paused");
            if (s == RunState::Tripped) return refuse(trippedWhy);
            if (s == RunState::Connecting) return refuse("connecting to the rig: nothing to pause yet");
            return refuse(noRun);
        case RunInput::Resume:
            if (s == RunState::Paused || s == RunState::Holding) return {};
            if (s == RunState::Tripped) return refuse(trippedWhy);
            if (s == RunState::Approaching || s == RunState::Running) return refuse("not paused");
            if (s == RunState::Connecting) return refuse("connecting to the rig: nothing to resume");
            return refuse(noRun);
        case RunInput::Trip:
            return inLoop(s) ? Outcome{} : refuse(std::string("no trip in state ") + runStateName(s));
        case RunInput::Fault:
            return s == RunState::Tripped ? Outcome{} : refuse("faults are reported while tripped");
        case RunInput::EmergencyStop:
            return {};  // in every state
        case RunInput::Rearm:
            if (s == RunState::Tripped || (!isLive(s) && tripLatched_)) return {};
            if (s == RunState::Connecting && estopPending_) {
                return refuse("connecting to the rig: re-arm once the connection is made (it ends tripped)");
            }
            return refuse("nothing to re-arm: no trip is latched");
        case RunInput::Stop:
            if (isLive(s)) return {};
            return refuse(noRun);
        case RunInput::Ended:
        case RunInput::Failed:
            return isLive(s) && s != RunState::Connecting ? Outcome{} : refuse("the loop is not running");
        case RunInput::Warning:
            return {};  // in every state
    }
    return refuse("unknown input");
}

void RunStateMachine::record(const std::string& kind, const std::string& text, const RunClock& clock, RunState from) {
    RunStateEvent e;
    e.kind = kind;
    e.text = text;
    e.wallTime_s = wallClock_ ? wallClock_() : systemNow_s();
    e.wallTime = isoLocal(e.wallTime_s);
    e.clock = clock;
    e.from = from;
    e.to = state_;
    events_.push_back(e);
    if (listener_) listener_(events_.back());
}

void RunStateMachine::finish(RunState to, const std::string& reason) {
    state_ = to;
    incompleteReason_ = to == RunState::FinishedIncomplete ? reason : std::string();
}

RunStateMachine::Outcome RunStateMachine::apply(RunInput in, const RunClock& clock, const std::string& detail,
                                                const char* operatorName) {
    const Outcome ok = check(in);
    const RunState from = state_;
    if (!ok.accepted) {
        if (!internalInput(in)) {
            record("refused", std::string(operatorName ? operatorName : runInputName(in)) + " refused: " + ok.reason,
                   clock, from);
        }
        return ok;
    }
    const std::string at = formatRunClock(clock);
    switch (in) {
        case RunInput::Start:
            runFirstEvent_ = events_.size();
            state_ = RunState::Connecting;
            estopPending_ = stopPending_ = false;
            incompleteReason_.clear();
            tripCause_.clear();
            record("start", detail.empty() ? std::string("run started") : detail, clock, from);
            if (hardware_) record("connecting", "connecting to the rig", clock, from);
            break;
        case RunInput::Activated:
            if (estopPending_) {
                state_ = RunState::Tripped;
                tripLatched_ = true;
                tripCause_ = "emergency stop pressed while connecting";
                record("trip",
                     "emergency stop pressed while connecting: the rig is held at the safe output; no control "
                     "command was sent",
                     clock, from);
            } else if (stopPending_) {
                finish(RunState::FinishedIncomplete, "stopped by the operator while connecting");
                record("stop", "stopped by the operator while connecting: no control command was sent", clock, from);
            } else if (clock.approach) {
                state_ = RunState::Approaching;
                record("approach", detail.empty() ? std::string("approach to x_d(0)") : detail, clock, from);
            } else {
                state_ = RunState::Running;
                record("running", detail.empty() ? std::string("the experiment clock starts") : detail, clock, from);
            }
            break;
        case RunInput::ActivationFailed:
            state_ = RunState::Idle;
            if (estopPending_) {
                tripLatched_ = true;
                tripCause_ = "emergency stop pressed while connecting";
            }
            record("failure",
                 "connect failed: " + detail +
                     (estopPending_ ? "; the emergency stop stays latched: re-arm before starting" : ""),
                 clock, from);
            estopPending_ = stopPending_ = false;
            break;
        case RunInput::ApproachDone:
            state_ = RunState::Running;
            record("running", "at x_d(0): the experiment clock starts", clock, from);
            break;
        case RunInput::Pause:
            resumeTo_ = from;
            state_ = hardware_ ? RunState::Holding : RunState::Paused;
            record("pause",
                 hardware_ ? "paused: the loop holds the actuator where the reference stopped" : std::string("paused"),
                 clock, from);
            break;
        case RunInput::Resume:
            state_ = resumeTo_;
            record("resume", resumeTo_ == RunState::Approaching ? "resumed the approach to x_d(0)" : "resumed", clock,
                 from);
            break;
        case RunInput::Trip:
            state_ = RunState::Tripped;
            tripLatched_ = true;
            tripCause_ = detail;
            record("trip", "safety trip: " + detail + "; the run has ended, the output is held safe", clock, from);
            break;
        case RunInput::Fault:
            record("fault", detail + " (while tripped)", clock, from);
            break;
        case RunInput::EmergencyStop:
            if (from == RunState::Connecting) {
                estopPending_ = true;
                record("estop",
                     "emergency stop while connecting: latched; once connected the rig is held at the safe output "
                     "and no control command is sent",
                     clock, from);
            } else if (inLoop(from)) {
                state_ = RunState::Tripped;
                tripLatched_ = true;
                tripCause_ = "emergency stop";
                record("estop", "EMERGENCY STOP: the safe output is forced; the run has ended", clock, from);
            } else if (from == RunState::Tripped) {
                record("estop", "emergency stop: already tripped, the output is safe", clock, from);
            } else {
                if (!tripLatched_) tripCause_ = "emergency stop";
                tripLatched_ = true;
                record("estop", "emergency stop latched with no run in progress: re-arm before the next start", clock,
                     from);
            }
            break;
        case RunInput::Rearm:
            tripLatched_ = false;
            if (from == RunState::Tripped) {
                finish(RunState::FinishedIncomplete, "tripped: " + tripCause_);
                record("rearm", "trip acknowledged (" + tripCause_ + "): the run ends incomplete at " + at +
                                  "; start a new run when ready",
                     clock, from);
            } else {
                record("rearm", "trip acknowledged (" + tripCause_ + "): ready for a new run", clock, from);
            }
            break;
        case RunInput::Stop:
            if (from == RunState::Connecting) {
                stopPending_ = true;
                record("stop", "stop requested while connecting: the run ends once the connection is made", clock, from);
            } else if (from == RunState::Tripped) {
                finish(RunState::FinishedIncomplete, "tripped: " + tripCause_);
                record("stop", "stopped after the trip (" + tripCause_ + "); the trip stays latched until re-armed",
                     clock, from);
            } else {
                finish(RunState::FinishedIncomplete, "stopped by the operator at " + at);
                record("stop", "stopped by the operator; the run ends incomplete at " + at, clock, from);
            }
            break;
        case RunInput::Ended:
            if (from == RunState::Tripped) {
                finish(RunState::FinishedIncomplete, "tripped: " + tripCause_);
                record("finish", "the loop ended after the trip (" + tripCause_ + ")", clock, from);
            } else if (from == RunState::Approaching) {
                finish(RunState::FinishedIncomplete, "ended during the approach");
                record("finish", "ended during the approach: the experiment never started", clock, from);
            } else {
                finish(RunState::FinishedComplete, {});
                record("finish", "finished: the whole experiment ran (" + at + ")", clock, from);
            }
            break;
        case RunInput::Failed:
            finish(RunState::FinishedIncomplete, "failed: " + detail);
            record("failure", "the run failed at " + at + ": " + detail, clock, from);
            break;
        case RunInput::Warning:
            record("warning", detail, clock, from);
            break;
    }
    return ok;
}

}  // namespace ehss::session
