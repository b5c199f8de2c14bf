#pragma once
// The one run state of EHSS Lab: every front end (ehss-lab, ehss-cli, the Python package)
// renders this machine; none keeps a copy of its own. A session (session/Session.h) feeds it
// what the operator asks and what the loop reports; refused inputs come back with the reason.
//
//                    Start                 Activated            ApproachDone
//   Idle ------------------> Connecting ------------> Approaching ---------> Running
//    ^   ActivationFailed        |  (at x_d(0): Running)   | Pause ^ Resume    | Pause ^ Resume
//    +-----------------------+   |                          v       |           v       |
//                                |                        Paused / Holding (a rig is held)
//                                | EmergencyStop: latched; Activated then ends in Tripped
//                                v
//   Approaching, Running, Paused, Holding --Trip--> Tripped --Stop / Rearm--> Finished (incomplete)
//   Running, Paused --Ended--> Finished (complete)
//   Approaching, Running, Paused, Holding --Stop / Failed--> Finished (incomplete)
//   Finished (either) --Start--> Connecting (a new run)
//
// Tripped: the supervisor forces the safe output and the experiment clock stands still; the
// loop goes on only to hold the safe output and to report later faults (Fault: logged, no
// transition). The run is over: it ends incomplete, whatever follows. Rearm acknowledges the
// trip (the banner and "TRIPPED" clear) in Tripped (the loop then ends) or after the run ended.
// EmergencyStop is accepted in every state: with a loop it trips the supervisor at the next
// tick; while connecting it is latched so that activation ends in Tripped without a single
// control command; with no run it latches the console, and no run starts until Rearm.
//
// Every transition and report is a RunStateEvent stamped with wall time and the experiment clock
// (negative and labelled "approach" before the experiment starts). Not thread-safe: one
// controlling thread (the GUI thread, the CLI's main thread) applies every input.
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ehss::session {

enum class RunState : int {
    Idle = 0,
    Connecting,
    Approaching,
    Running,
    Paused,   // a simulation: the loop waits
    Holding,  // a rig: paused, the loop holds the actuator where the reference stopped
    Tripped,
    FinishedComplete,
    FinishedIncomplete,
};
// "idle", "connecting", "approaching", "running", "paused", "holding", "tripped",
// "finished (complete)", "finished (incomplete)".
const char* runStateName(RunState state);
// The JSON spelling: idle, connecting, ..., finished_complete, finished_incomplete.
const char* runStateKey(RunState state);
inline bool isFinished(RunState s) { return s == RunState::FinishedComplete || s == RunState::FinishedIncomplete; }
// A run exists and has not ended (a loop may be running, or a rig connecting).
inline bool isLive(RunState s) { return s != RunState::Idle && !isFinished(s); }

enum class RunInput : int {
    Start,             // the operator starts a run
    Activated,         // the backend is active and the loop runs (approach planned, or not)
    ActivationFailed,  // the connect or activation failed: nothing ran
    ApproachDone,      // at x_d(0): the experiment clock starts
    Pause,
    Resume,
    Trip,              // the safety supervisor latched (detail: its cause)
    Fault,             // a fault while tripped (reported, no transition)
    EmergencyStop,     // the operator's emergency stop
    Rearm,             // the operator acknowledges a trip or a latched emergency stop
    Stop,              // the operator ends the run
    Ended,             // the loop ended by itself at the end of the experiment
    Failed,            // the loop ended on a failure (detail: why)
    Warning,           // something the operator must know, no transition (detail: what), in any
                       // state: a recording that failed while the run goes on
};
const char* runInputName(RunInput input);

// The clock an input happens at: the experiment clock (NaN: no run clock), negative before
// the experiment starts (the approach to x_d(0)).
struct RunClock {
    double experimentTime_s = std::numeric_limits<double>::quiet_NaN();
    bool approach = false;  // experimentTime_s is on the approach (before t = 0)
};

struct RunStateEvent {
    std::string kind;       // start, connecting, approach, running, pause, resume, trip, fault, estop,
                            // rearm, stop, finish, failure, warning, refused
    std::string text;       // plain words, for the operator
    std::string wallTime;   // local wall time, ISO 8601 with milliseconds
    double wallTime_s = 0;  // seconds since the epoch
    RunClock clock;
    RunState from = RunState::Idle, to = RunState::Idle;
};

// "t = 3.902 s", "t = -1.250 s (approach)", or "t -" (no run clock).
std::string formatRunClock(const RunClock& clock);

class RunStateMachine {
public:
    struct Outcome {
        bool accepted = true;
        std::string reason;  // refused: why, in plain words
    };

    explicit RunStateMachine(bool hardware = false) : hardware_(hardware) {}

    // Applies an input; a refused input changes nothing and is logged as a "refused" event.
    // detail: the trip's or failure's cause, a start's description, the connect error.
    // operatorName: what the operator asked for, where it is another input's (a Step is a Pause
    // for the machine): a refusal reads "step refused: ...", never "pause refused".
    Outcome apply(RunInput input, const RunClock& clock = {}, const std::string& detail = {},
                  const char* operatorName = nullptr);
    // Whether apply(input) would be accepted, and why not (no event).
    Outcome check(RunInput input) const;

    RunState state() const { return state_; }
    bool hardware() const { return hardware_; }
    void setHardware(bool hardware) { hardware_ = hardware; }  // before Start
    // An e-stop pressed while connecting, to be honoured at activation.
    bool emergencyStopPending() const { return estopPending_; }
    // The trip (or a console e-stop) has not been acknowledged with Rearm.
    bool tripLatched() const { return tripLatched_; }
    const std::string& tripCause() const { return tripCause_; }
    // The run ended by an operator Stop while connecting: the session stops it at activation.
    bool stopPending() const { return stopPending_; }
    // The current (or last) run ended complete: the whole experiment ran.
    bool complete() const { return state_ == RunState::FinishedComplete; }
    // Why the last run is incomplete ("stopped by the operator at t = 3.9 s", the trip, the
    // failure), empty if complete or not ended.
    const std::string& incompleteReason() const { return incompleteReason_; }

    // Events since construction (the CLI, Python) or since the last Start (a run's own list).
    const std::vector<RunStateEvent>& events() const { return events_; }
    std::size_t runFirstEvent() const { return runFirstEvent_; }  // index of the last Start's event
    // Called with every new event (the GUI's event log); set on the controlling thread.
    void setListener(std::function<void(const RunStateEvent&)> listener) { listener_ = std::move(listener); }
    // Tests: a fixed wall clock (seconds since the epoch).
    void setWallClock(std::function<double()> clock) { wallClock_ = std::move(clock); }

private:
    void record(const std::string& kind, const std::string& text, const RunClock& clock, RunState from);
    void finish(RunState to, const std::string& reason);

    RunState state_ = RunState::Idle;
    RunState resumeTo_ = RunState::Running;
    bool hardware_ = false;
    bool estopPending_ = false;
    bool tripLatched_ = false;
    bool stopPending_ = false;
    std::string tripCause_;
    std::string incompleteReason_;
    std::vector<RunStateEvent> events_;
    std::size_t runFirstEvent_ = 0;
    std::function<void(const RunStateEvent&)> listener_;
    std::function<double()> wallClock_;
};

}  // namespace ehss::session
