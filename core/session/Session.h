#pragma once
// A run session: the one Qt-free place that assembles a run from a request, for ehss-cli,
// ehss-lab (ui/LoopBridge is a Qt adapter over it) and later the Python package, a calibration
// fit and a shadow-twin lane; they add only their presentation.
//
//   request -> backends (session/BackendFactory) -> ExperimentRunner + SafetySupervisor
//           -> LiveRun (paced loop thread) or the batch runner (simulation, this thread)
//           -> samples: ring -> drain() -> recorder (optional) -> consumer (GUI store)
//           -> result JSON (experiment::toJson + integrator/profile/recording, and for a rig
//              the paper-style supplies and the "hardware" section: link and safety figures)
//
// The one-supply rule of a hardware run (a rig has one pump): hardwareSupplies().
// The run's state is the run state machine (session/RunState.h) the session drives: the one it
// is given (a console's, spanning runs: ehss-lab), else its own (ehss-cli, the Python package).
// Operator inputs go through the session (begin, emergencyStop, pause, resume, step, stop,
// rearm), which asks the machine first; what the loop reports reaches the machine in poll().
// Threads: construct, start() and the rest from one controlling thread at a time; start() may
// block up to the rig's connect timeout, so a GUI calls it on a worker thread and, while it
// runs, calls only emergencyStop() and stop() (they latch what activation must honour).
// drain(), poll() and finish() on the controlling thread.
#include <atomic>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment/ExperimentRunner.h"
#include "experiment/LiveRun.h"
#include "rig/SafetySupervisor.h"
#include "session/BackendFactory.h"
#include "session/RecordingPolicy.h"
#include "session/RunState.h"
#include "sim/Integrator.h"

namespace ehss::io {
class Recorder;
}

namespace ehss::session {

struct RunRequest {
    experiment::RunnerConfig runner;  // experiment, controller, supplies, the user's params
    std::string backendUrl = "sim";   // BackendUrl forms
    RigConnection rig;                // register map, reply timeout, unit id (modbus)
    double speed = 1.0;               // experiment::kAsFastAsPossible or [0.1, 10]; a rig runs at 1x
    sim::IntegratorConfig integrator = sim::defaultIntegratorConfig(sim::IntegratorKind::Rk4);
    bool realtimePriority = false;    // SCHED_FIFO for the loop thread (reported if refused)
    bool lockMemory = false;          // mlockall
    double pauseAt_s = std::numeric_limits<double>::infinity();  // breakpoint (LiveRun::pauseAt)
    std::string recordPath;           // FILE.csv | FILE.mat, or empty: no recording
    // A recording that fails: the run stops (a rig: a safety trip) or goes on with a warning
    // (session/RecordingPolicy.h); the run's result fails either way.
    RecordingFailure onRecordFailure = RecordingFailure::Stop;
    // Several supplies for a rig: true = the user named them (refused), false = the rule picks.
    bool suppliesChosen = false;
};

// The one supply a hardware run drives: the only one requested; of several, the load-sensing
// lane if requested, else the first, unless chosen is set (the user named several supplies
// explicitly), which throws std::invalid_argument naming the supplies and the allowed choice.
// The events of a run state machine from index `from` on, as the "events" array of run --json:
// kind, text, wall_time (ISO 8601), t_s (the experiment clock, null: none), clock
// ("experiment", "approach" or "none"), state (after the event).
nlohmann::json runEventsJson(const RunStateMachine& machine, std::size_t from = 0);

std::vector<model::SupplyKind> hardwareSupplies(const std::vector<model::SupplyKind>& requested, bool chosen);

class Session {
public:
    // Validates the request (URL, speed, rig connection, supplies by the one-supply rule) and
    // opens the recording, if any, so a bad path costs nothing. No rig I/O. Throws
    // std::invalid_argument (bad input), BackendUnavailable (scheme not built in).
    explicit Session(RunRequest request, RunStateMachine* machine = nullptr);
    ~Session();  // stops and joins the loop; closes a recording still open
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    const RunRequest& request() const { return request_; }  // effective (supplies, speed)
    const BackendUrl& url() const { return url_; }
    bool hardware() const { return !url_.simulated(); }
    const model::ParameterSet& params() const { return params_; }  // experiment overrides applied

    // --- The run state (controlling thread) ---
    RunStateMachine& machine() { return *machine_; }
    const RunStateMachine& machine() const { return *machine_; }
    RunState state() const { return machine_->state(); }
    // The machine's Start: Idle or Finished -> Connecting (refused: std::logic_error with the
    // machine's reason, nothing changed). describe: the start's event text.
    void begin(const std::string& describe);
    // After start() returned (ok) or threw (the message): Activated (Approaching, Running, or
    // Tripped if the emergency stop was pressed meanwhile) or ActivationFailed (Idle).
    void activated(bool ok, const std::string& message = {});
    // Accepted in every state. With a loop the supervisor forces the safe output at the next
    // tick; before activation it is latched so that the first tick trips. Thread-safe part: the
    // latch (may be called while start() runs on another thread).
    void emergencyStop();
    RunStateMachine::Outcome pause();
    RunStateMachine::Outcome resume();
    RunStateMachine::Outcome step();   // simulation: one tick when paused, else pause
    RunStateMachine::Outcome stop();
    RunStateMachine::Outcome rearm();  // tripped: the run ends (incomplete); ended: clears the latch
    // The clock the run is at: the experiment clock of the last tick (approach: negative).
    RunClock clock() const;

    // --- Live run (loop thread; the GUI, and ehss-cli for a rig) ---
    // Builds the backends, the supervisor and the LiveRun and starts it: activates (connects to)
    // the rig, so it may block up to the connect timeout; throws with host, port and cause.
    void start();
    bool started() const { return live_ != nullptr; }
    experiment::LiveRun& live() { return *live_; }
    const experiment::LiveRun& live() const { return *live_; }
    rig::SafetySupervisor& supervisor() { return *supervisor_; }
    const rig::Backend& backend() const;  // lane 0's
    // The residual monitor of a lane's shadow twin in a live run (nullptr: no twin, or not
    // started); its alarms can be read while the loop runs (rig/ResidualMonitor.h).
    const rig::ResidualMonitor* twinMonitor(std::size_t lane) const;
    // Pops what the loop pushed: every sample goes to the recording, then to consumer in
    // batches. Returns the number of samples drained.
    using SampleConsumer = std::function<void(const experiment::Sample* samples, std::size_t count)>;
    std::size_t drain(const SampleConsumer& consumer = {});
    // drain(), then what the loop reported: a trip, faults while tripped, the end of the
    // approach, the end of the loop (then finish()). Returns the samples drained.
    std::size_t poll(const SampleConsumer& consumer = {});
    bool ended() const { return finished_; }
    // After the loop ended: joins it, drains the rest (to consumer too), closes the recording
    // and takes the result. Returns the samples drained here.
    std::size_t finish(const SampleConsumer& consumer = {});

    // --- Unattended run to the end (ehss-cli, the Python package) ---
    // Simulation: the batch runner in this thread (lanes in lockstep; the recording, then
    // extraSinks, as sinks). Rig: start(), then drain every 20 ms into the recording, then
    // extraSinks. A safety trip or interrupt (set by a signal handler or another thread) stops
    // the run, which then fails with the trip's cause or "interrupted by the operator"; so does
    // a failed recording whose request says stop (a rig: through a recording trip). The
    // sinks see every sample of the run (on this thread; they outlive the call). Throws what
    // start() throws (activation failed).
    void runToEnd(const std::atomic<bool>* interrupt = nullptr,
                  const std::vector<experiment::SampleSink*>& extraSinks = {});

    // --- Results (after finish() or runToEnd()) ---
    // A failed recording fails the result (ok false; error "recording failed: FILE: ...: strerror
    // (errno N)", or the safety trip it caused), whatever the run itself did.
    const experiment::RunResult& result() const { return result_; }
    const std::string& recordError() const { return recordError_; }  // empty: complete or none
    std::uint64_t recordedRows() const;
    std::uint64_t recordDropped() const;  // samples the recording's ring had no room for
    // The run's JSON object (the keys of `ehss-cli run --json`).
    nlohmann::json resultJson() const;
    // The one JSON object of a run whose rig never started.
    nlohmann::json activationFailedJson(const std::string& why) const;

private:
    nlohmann::json hardwareJson() const;
    void pollLoop();  // the loop's reports into the machine
    std::vector<std::string> laneNames() const;  // the supplies in lane order, in words
    // The machine's verdict on the run, into the result (complete, incompleteReason).
    void settleResult();
    // A trip in words: the supervisor's, or for a recording trip the recording's failure.
    std::string tripText(const rig::TripInfo& info) const;
    // Controlling thread: the recording's failure, once it shows (the writer stopped, or close()
    // threw): the setup's choice for a live run (a recording trip, or a warning event), then a
    // failed result. Sets recordFailure_.
    void checkRecording();
    void failForRecording();  // a failed recording fails a result that is ok otherwise

    RunRequest request_;
    BackendUrl url_;
    model::ParameterSet params_;
    std::unique_ptr<io::Recorder> recorder_;
    // Declared before live_: the loop thread uses the supervisor until live_ is destroyed.
    void releaseRig() noexcept;
    BackendRequest backendRequest() const;  // this run's backends, as start() makes them
    std::string releaseError_;  // a failure of releaseRig(), for the record
    std::unique_ptr<rig::SafetySupervisor> supervisor_;
    std::shared_ptr<const rig::RegisterMap> registerMap_;  // a rig's map, read once by the constructor
    std::unique_ptr<experiment::LiveRun> live_;
    const rig::Backend* backend_ = nullptr;
    std::vector<experiment::Sample> buffer_;
    experiment::RunResult result_;
    experiment::LiveStatus finalStatus_;
    std::string recordError_;
    std::string recordFailure_;  // "recording failed: ..." once the failure showed, else empty
    bool finished_ = false;
    bool interrupted_ = false;
    RunStateMachine ownMachine_;
    RunStateMachine* machine_ = &ownMachine_;
    // The emergency stop before the supervisor existed (start() honours it), and the supervisor
    // once start() made it (emergencyStop() from the controlling thread reaches it directly).
    std::atomic<bool> estopLatched_{false};
    std::atomic<rig::SafetySupervisor*> supervisorPtr_{nullptr};
    // start() (maybe on a worker) has set live_: operator inputs from the controlling thread
    // (emergencyStop, stop while connecting) touch the loop only after it.
    std::atomic<bool> liveReady_{false};
    experiment::LiveRun* readyLive() const { return liveReady_.load(std::memory_order_acquire) ? live_.get() : nullptr; }
    std::uint64_t tripsSeen_ = 0;
    std::size_t faultsSeen_ = 0;
};

}  // namespace ehss::session
