#include "session/Session.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "experiment/RunReport.h"
#include "io/Recorder.h"
#include "model/PlantProfile.h"
#include "control/Controller.h"

namespace ehss::session {

namespace {

std::string supplyList(const std::vector<model::SupplyKind>& supplies) {
    std::string s;
    for (const auto k : supplies) s += (s.empty() ? "" : ", ") + std::string(model::supplyName(k));
    return s;
}

// The supplies a hardware run did not drive get the same keys as in a simulated run, with
// paper-style energies from the driven lane's ps trace (MODEL.md section 2) and no tracking
// figures (null): E_fixed = p_fix Q_fix T, E_vspc = Q_fix integral(ps dt).
void addPaperStyleSupplies(nlohmann::json& j, const experiment::RunResult& r) {
    const double ef = r.paperFixed_J;
    for (const auto kind : {model::SupplyKind::Fixed, model::SupplyKind::Vspc}) {
        const char* name = model::supplyName(kind);
        if (j["supplies"].contains(name)) continue;
        nlohmann::json s;
        s["backend"] = "paper-style from the driven lane's ps trace";
        s["energy_J"] = kind == model::SupplyKind::Fixed ? r.paperFixed_J : r.paperVspc_J;
        s["energy_exact"] = false;
        s["paper_style"] = true;
        for (const char* k : {"max_abs_error_m", "mean_abs_error_m", "rms_error_m", "max_pressure_margin_Pa",
                              "peak_pump_flow_m3_per_s", "valve_saturation_fraction"}) {
            s[k] = nullptr;
        }
        s["solver"] = {{"steps", 0}, {"rhs_evals", 0}, {"jac_evals", 0}};
        j["supplies"][name] = s;
    }
    // (load sensing needs its own pump: not derivable from another lane's trace)
    // experiment::saving: null (NaN) unless both energies are finite and the reference > 0.
    const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["saving_vs_fixed"]["vspc"] = num(experiment::saving(r.paperVspc_J, ef));
    if (const auto* ls = r.lane(model::SupplyKind::LoadSensing)) {
        j["saving_vs_fixed"]["load_sensing"] = num(experiment::saving(ls->energy_J, ef));
        j["saving_load_sensing_vs_vspc"] = num(experiment::saving(ls->energy_J, r.paperVspc_J));
    }
}

nlohmann::json nullIfEmpty(const std::string& s) { return s.empty() ? nlohmann::json(nullptr) : nlohmann::json(s); }

// A batch run's last sink: the caller's interrupt, or a failed recording whose setup says stop,
// ends the run at the next tick (runSimulation's stop flag; the loop thread is this thread).
class BatchStop final : public experiment::SampleSink {
public:
    BatchStop(const io::Recorder* recorder, const std::atomic<bool>* interrupt)
        : recorder_(recorder), interrupt_(interrupt), stop_(interrupt && interrupt->load()) {}  // set: no tick
    void onSample(const experiment::Sample&) noexcept override {
        if ((recorder_ && recorder_->failed()) || (interrupt_ && interrupt_->load(std::memory_order_relaxed))) {
            stop_.store(true, std::memory_order_relaxed);
        }
    }
    const std::atomic<bool>* flag() const { return &stop_; }

private:
    const io::Recorder* recorder_;
    const std::atomic<bool>* interrupt_;
    std::atomic<bool> stop_{false};
};

}  // namespace

std::vector<model::SupplyKind> hardwareSupplies(const std::vector<model::SupplyKind>& requested, bool chosen) {
    if (requested.empty()) throw std::invalid_argument("a hardware run drives one supply; none requested");
    if (requested.size() == 1) return requested;
    if (chosen) {
        throw std::invalid_argument("a hardware run drives one supply, " + std::to_string(requested.size()) +
                                    " requested (" + supplyList(requested) +
                                    "); choose one of fixed, vspc, load_sensing");
    }
    const bool ls = std::find(requested.begin(), requested.end(), model::SupplyKind::LoadSensing) != requested.end();
    return {ls ? model::SupplyKind::LoadSensing : requested.front()};
}

Session::Session(RunRequest request, RunStateMachine* machine)
    : request_(std::move(request)), url_(BackendUrl::parse(request_.backendUrl)) {
    if (machine) machine_ = machine;
    if (!isBackendSchemeAvailable(url_.scheme)) {
        throw BackendUnavailable("the hardware backend '" + url_.scheme + "' is not available in this build (" +
                                 url_.text + "); use the simulated backend 'sim'");
    }
    if (hardware()) {
        request_.runner.supplies = hardwareSupplies(request_.runner.supplies, request_.suppliesChosen);
        request_.speed = 1.0;  // a rig runs in real time
        // The register map, read once: the backend and the safety limits share it.
        try {
            registerMap_ = loadRigConnection(request_.rig);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(std::string("rig connection: ") + e.what());
        }
    } else if (request_.runner.supplies.empty()) {
        throw std::invalid_argument("a run needs at least one supply; allowed fixed, vspc, load_sensing");
    }
    experiment::LiveRun::validateSpeed(request_.speed);
    if (!request_.runner.experiment.reference) throw std::invalid_argument("a run needs an experiment (none given)");
    params_ = request_.runner.experiment.applyTo(request_.runner.params);
    if (!request_.recordPath.empty()) {
        const io::RecordingInfo info = io::recordingInfo(
            request_.runner, params_, hardware() ? "hardware " + url_.text : model::describeProfile(params_));
        // A rig's recording is fed from the drain (the GUI thread, or the CLI's): it drops and
        // counts rather than hold that thread up; a batch run waits for its writer instead.
        recorder_ = std::make_unique<io::Recorder>(request_.recordPath, info,
                                                   hardware() ? io::RingFullPolicy::Drop : io::RingFullPolicy::Wait);
    }
}

Session::~Session() {
    if (live_) live_->stop();
    live_.reset();  // joins the loop before the supervisor goes
    if (recorder_) recorder_->closeReportingError();
}

const rig::ResidualMonitor* Session::twinMonitor(std::size_t lane) const {
    if (!live_ || lane >= live_->runner().laneCount()) return nullptr;
    return live_->runner().twinMonitor(lane);
}

const rig::Backend& Session::backend() const {
    if (!backend_) throw std::logic_error("session: no backend before start()");
    return *backend_;
}

std::uint64_t Session::recordedRows() const { return recorder_ ? recorder_->rowsWritten() : 0; }
std::uint64_t Session::recordDropped() const { return recorder_ ? recorder_->dropped() : 0; }

BackendRequest Session::backendRequest() const {
    BackendRequest br;
    br.url = url_;
    br.rig = request_.rig;
    br.registerMap = registerMap_;
    br.params = params_;
    br.supplies = request_.runner.supplies;
    br.integrator = request_.integrator;
    br.integrator.nominalInterval_s = params_.get("control.sample_time");
    br.initialPosition_m = request_.runner.experiment.reference->evaluate(0.0).position_m;
    return br;
}

void Session::start() {
    if (live_) throw std::logic_error("session: start() called twice");
    const BackendRequest br = backendRequest();
    auto runner = std::make_unique<experiment::ExperimentRunner>(request_.runner, makeBackends(br));
    // The safety supervisor sits in the one tick path for every backend: limits from the
    // register map for a rig, from the stroke for the simulation.
    // Kept by the session from here (even if activation fails): emergencyStop() may reach it
    // from the controlling thread while this runs on a worker.
    supervisor_ = std::make_unique<rig::SafetySupervisor>(safetyLimitsFor(br));
    rig::SafetySupervisor* supervisor = supervisor_.get();
    supervisorPtr_.store(supervisor);
    // An emergency stop pressed before now trips the first tick: activation writes only the
    // safe output (enable off), then the loop holds it.
    if (estopLatched_.load()) supervisor->requestEmergencyStop();
    runner->setTickGuard(supervisor);
    const rig::Backend* backend = &runner->backend(0);
    experiment::LiveRunConfig lc;
    lc.speed = request_.speed;
    lc.realtimePriority = request_.realtimePriority;
    lc.lockMemory = request_.lockMemory;
    lc.nominalTicks = !hardware();        // a simulation keeps its own clock
    lc.holdWhilePaused = hardware();      // a rig is held, never left on its last command
    auto live = std::make_unique<experiment::LiveRun>(std::move(runner), lc);
    live->pauseAt(request_.pauseAt_s);
    live->start();  // may throw (activation): the session stays unstarted
    live_ = std::move(live);
    backend_ = backend;
    buffer_.resize(8192);
    liveReady_.store(true, std::memory_order_release);  // the controlling thread may use live_ now
}

std::size_t Session::drain(const SampleConsumer& consumer) {
    if (!live_) return 0;
    auto& ring = live_->samples();
    std::size_t n = 0;
    for (;;) {
        const std::size_t got = ring.popBulk(buffer_.data(), buffer_.size());
        if (recorder_) {
            for (std::size_t i = 0; i < got; ++i) recorder_->onSample(buffer_[i]);
        }
        if (consumer && got > 0) consumer(buffer_.data(), got);
        n += got;
        if (got < buffer_.size()) break;
    }
    return n;
}

std::size_t Session::finish(const SampleConsumer& consumer) {
    if (finished_) return 0;
    if (!live_) throw std::logic_error("session: finish() before start()");
    live_->join();
    const std::size_t n = drain(consumer);  // what the loop pushed after the last drain
    finished_ = true;
    if (recorder_) recordError_ = recorder_->closeReportingError();
    checkRecording();  // a failure only close() found: its event
    result_ = live_->result();
    finalStatus_ = live_->status();
    if (hardware()) {
        result_.wallTime_s = finalStatus_.wallRunning_s;  // the approach included
        releaseRig();
    }
    return n;
}

void Session::releaseRig() noexcept {
    // The run is over: its rig is released (the safe output again, enable off, disconnected),
    // so that the rig, which serves one controlling client, takes the next run's console (this
    // window's next run among them: the ended session lives on until the next one has started).
    // Its link figures stay readable (hardwareJson). A failure here leaves a connection the rig
    // will drop itself; the run's safe output was written at its end either way.
    auto& runner = live_->runner();
    for (std::size_t i = 0; i < runner.laneCount(); ++i) {
        rig::Backend& b = runner.backend(i);
        if (b.isSimulated() || b.state() != rig::BackendState::Active) continue;
        try {
            b.deactivate();
        } catch (const std::exception& e) {
            releaseError_ = e.what();
        }
    }
}

void Session::runToEnd(const std::atomic<bool>* interrupt, const std::vector<experiment::SampleSink*>& extraSinks) {
    std::string supplies;
    for (const auto& n : laneNames()) supplies += (supplies.empty() ? "" : ", ") + n;
    begin(request_.runner.experiment.id + ", " + control::controllerName(request_.runner.controller) + ", " + supplies +
          " on " + url_.text);
    if (!hardware()) {
        const bool stopOnFailure = request_.onRecordFailure == RecordingFailure::Stop;
        BatchStop batchStop(stopOnFailure ? recorder_.get() : nullptr, interrupt);
        std::vector<experiment::SampleSink*> sinks;
        if (recorder_) sinks.push_back(recorder_.get());
        sinks.insert(sinks.end(), extraSinks.begin(), extraSinks.end());
        sinks.push_back(&batchStop);
        machine_->apply(RunInput::Activated, RunClock{0.0, false});
        // The supervisor of a live run (limits from the stroke): a batch run trips where
        // ehss-lab would, and is reported the same way (the trip event, ok false, its cause).
        supervisor_ = std::make_unique<rig::SafetySupervisor>(safetyLimitsFor(backendRequest()));
        result_ = experiment::runSimulation(request_.runner, request_.integrator, sinks, batchStop.flag(),
                                            supervisor_.get());
        finished_ = true;
        if (supervisor_->tripped()) {
            const rig::TripInfo info = supervisor_->tripInfo();
            machine_->apply(RunInput::Trip, RunClock{info.experimentTime_s, false}, tripText(info));
            result_.ok = false;
            result_.error = "safety trip: " + tripText(info);
        }
        interrupted_ = interrupt && interrupt->load() && !result_.ok;
        const bool recordStopped = !interrupted_ && !result_.ok && recorder_ && recorder_->failed() && stopOnFailure;
        // A failed recording (full disk, I/O error) fails the run for the caller.
        if (recorder_) recordError_ = recorder_->closeReportingError();
        if (!recordError_.empty()) recordFailure_ = "recording failed: " + recordError_;
        if (interrupted_) result_.error = "interrupted by the operator";
        else if (recordStopped) result_.error = recordFailure_;
        const RunClock end{result_.duration_s, false};
        if (!recordFailure_.empty() && !recordStopped) machine_->apply(RunInput::Warning, end, recordFailure_);
        // A tripped run ends as a tripped live one does when ehss-cli stops it (the trip stays latched).
        if (interrupted_ || supervisor_->tripped()) machine_->apply(RunInput::Stop, end);
        else if (!result_.ok) machine_->apply(RunInput::Failed, end, result_.error);
        else machine_->apply(RunInput::Ended, end);
        settleResult();
        failForRecording();
        return;
    }
    const SampleConsumer toSinks = [&extraSinks](const experiment::Sample* samples, std::size_t count) {
        for (std::size_t i = 0; i < count; ++i) {
            for (auto* sink : extraSinks) sink->onSample(samples[i]);
        }
    };
    const SampleConsumer consumer = extraSinks.empty() ? SampleConsumer{} : toSinks;
    try {
        start();
    } catch (const std::exception& e) {
        activated(false, e.what());
        throw;
    }
    activated(true);
    while (!finished_) {
        live_->waitEnded(0.02);
        const bool stopNow = interrupt && interrupt->load();
        poll(consumer);  // into the recording, then the extra sinks; the machine hears the loop
        if (finished_) break;
        if (machine_->state() == RunState::Tripped || stopNow) {
            interrupted_ = interrupted_ || stopNow;
            stop();  // a tripped CLI run ends at once (the trip stays latched in its result)
        }
    }
    if (supervisor_->tripped()) {
        result_.ok = false;
        result_.error = "safety trip: " + tripText(supervisor_->tripInfo());
    } else if (interrupted_) {
        result_.ok = false;
        result_.error = "interrupted by the operator";
    }
}

std::vector<std::string> Session::laneNames() const {
    std::vector<std::string> names;
    for (const auto k : request_.runner.supplies) names.push_back(model::supplyTitle(k));
    return names;
}

void Session::begin(const std::string& describe) {
    machine_->setHardware(hardware());
    const auto out = machine_->apply(RunInput::Start, {}, describe);
    if (!out.accepted) throw std::logic_error(out.reason);
}

void Session::activated(bool ok, const std::string& message) {
    if (!ok) {
        machine_->apply(RunInput::ActivationFailed, {}, message);
        return;
    }
    const experiment::LiveStatus st = live_->status();
    const bool approach = st.approach_s > 0.0;
    char text[200];
    const double x0 = request_.runner.experiment.reference->evaluate(0.0).position_m;
    std::snprintf(text, sizeof text,
                  "moving to x_d(0) = %.1f mm at up to %.3g mm/s; the experiment clock starts at t = 0 in %.1f s",
                  x0 * 1e3, params_.get("safety.approach_speed") * 1e3, st.approach_s);
    machine_->apply(RunInput::Activated, RunClock{-st.approach_s, approach}, approach ? text : "");
    if (machine_->state() == RunState::FinishedIncomplete) live_->stop();  // stopped while connecting
}

void Session::emergencyStop() {
    estopLatched_.store(true);
    if (rig::SafetySupervisor* s = supervisorPtr_.load()) s->requestEmergencyStop();
    machine_->apply(RunInput::EmergencyStop, clock());
}

RunClock Session::clock() const {
    const experiment::LiveRun* live = readyLive();
    if (!live) return {};
    const double te = live->runner().experimentTime_s();
    return RunClock{te, te < 0.0 && live->runner().approachDuration_s() > 0.0};
}

RunStateMachine::Outcome Session::pause() {
    const auto out = machine_->apply(RunInput::Pause, clock());
    if (out.accepted && readyLive()) readyLive()->pause();
    return out;
}

RunStateMachine::Outcome Session::resume() {
    const auto out = machine_->apply(RunInput::Resume, clock());
    if (out.accepted && readyLive()) readyLive()->resume();
    return out;
}

RunStateMachine::Outcome Session::step() {
    const RunState s = machine_->state();
    if (s == RunState::Paused && readyLive()) {
        readyLive()->step();
        return {};
    }
    if (s == RunState::Running || s == RunState::Approaching) {
        const auto out = machine_->apply(RunInput::Pause, clock());
        if (out.accepted && readyLive()) readyLive()->step();  // running: a step is "pause now"
        return out;
    }
    return machine_->apply(RunInput::Pause, clock(), {}, "step");  // refused with its reason, as a step
}

RunStateMachine::Outcome Session::stop() {
    const auto out = machine_->apply(RunInput::Stop, clock());
    if (out.accepted && readyLive()) readyLive()->stop();
    return out;
}

RunStateMachine::Outcome Session::rearm() {
    const bool wasTripped = machine_->state() == RunState::Tripped;
    const auto out = machine_->apply(RunInput::Rearm, clock());
    // A tripped run ends: the loop stops with the safe output it holds (no control resumes).
    if (out.accepted && wasTripped && readyLive()) readyLive()->stop();
    return out;
}

void Session::pollLoop() {
    if (!live_) return;
    checkRecording();  // before the trips: a recording trip is worded from it
    const rig::SafetySupervisor& sup = *supervisor_;
    if (const std::uint64_t trips = sup.tripCount(); trips != tripsSeen_) {
        tripsSeen_ = trips;
        const rig::TripInfo info = sup.tripInfo();
        const bool approach = info.experimentTime_s < 0.0 && live_->runner().approachDuration_s() > 0.0;
        machine_->apply(RunInput::Trip, RunClock{info.experimentTime_s, approach}, tripText(info));
    }
    for (const std::size_t n = sup.laterFaultCount(); faultsSeen_ < n; ++faultsSeen_) {
        const rig::TripInfo& f = sup.laterFault(faultsSeen_);
        machine_->apply(RunInput::Fault, RunClock{f.experimentTime_s, false}, f.describe(laneNames()));
    }
    if (machine_->state() == RunState::Approaching && live_->status().phase == experiment::RunPhase::Experiment) {
        machine_->apply(RunInput::ApproachDone, RunClock{0.0, false});
    }
}

std::size_t Session::poll(const SampleConsumer& consumer) {
    if (!live_ || finished_) return 0;
    const bool endedNow = live_->isEnded();  // read first: everything pushed before is in the ring
    std::size_t n = drain(consumer);
    pollLoop();
    if (endedNow) {
        n += finish(consumer);
        pollLoop();  // the last reports
        const RunClock end{result_.duration_s, false};
        if (!result_.ok) machine_->apply(RunInput::Failed, end, result_.error);
        else if (result_.complete) machine_->apply(RunInput::Ended, end);
        else machine_->apply(RunInput::Ended, clock());
        settleResult();
        failForRecording();
    }
    return n;
}

std::string Session::tripText(const rig::TripInfo& info) const {
    if (info.cause == rig::TripCause::RecordingFailed && !recordFailure_.empty()) return recordFailure_;
    return info.describe(laneNames());
}

void Session::checkRecording() {
    if (!recorder_ || !recordFailure_.empty()) return;
    const bool writerFailed = recorder_->failed();
    if (!writerFailed && recordError_.empty()) return;
    recordFailure_ = "recording failed: " + (writerFailed ? recorder_->error() : recordError_);
    const RunState state = machine_->state();
    const bool loopRuns = live_ && !finished_ && !live_->isEnded();
    if (loopRuns && state == RunState::Tripped) {
        machine_->apply(RunInput::Fault, clock(), recordFailure_);  // the output is held safe already
    } else if (loopRuns && isLive(state) && request_.onRecordFailure == RecordingFailure::Stop) {
        supervisor_->requestRecordingTrip();  // the trip event follows in pollLoop (tripText)
    } else {
        machine_->apply(RunInput::Warning, clock(),
                        loopRuns ? recordFailure_ + "; the run goes on unrecorded (recording.on_failure = continue)"
                                 : recordFailure_);
    }
}

void Session::failForRecording() {
    if (recordFailure_.empty() || !result_.ok) return;
    result_.ok = false;
    result_.error = recordFailure_;
}

void Session::settleResult() {
    // The machine is the one judge of complete: a stop, a trip or a failure ends incomplete
    // even on the run's last tick.
    result_.complete = result_.complete && machine_->complete();
    result_.incompleteReason = result_.complete ? std::string() : machine_->incompleteReason();
    if (!result_.complete && result_.incompleteReason.empty()) {
        result_.incompleteReason = "the experiment did not run to its end";
    }
}

nlohmann::json Session::hardwareJson() const {
    const experiment::LiveStatus& st = finalStatus_;
    const rig::TripInfo trip = supervisor_->tripInfo();
    nlohmann::json hwj;
    hwj["url"] = url_.text;
    hwj["supply"] = model::supplyName(request_.runner.supplies.front());
    hwj["approach_s"] = st.approach_s;
    if (!releaseError_.empty()) hwj["release_error"] = releaseError_;  // the rig not released at the end  // the move to x_d(0) before the experiment clock started
    hwj["ticks_done"] = st.ticksDone;
    hwj["ticks_skipped"] = st.ticksSkipped;
    hwj["overruns"] = st.overruns;
    hwj["lateness_s"] = {{"p50", st.lateness.p50_s}, {"p99", st.lateness.p99_s},
                         {"p999", st.lateness.p999_s}, {"max", st.lateness.max_s}};
    hwj["realtime"] = {{"fifo_granted", st.fifoGranted}, {"mlock_granted", st.mlockGranted}};
    hwj["safety"] = {{"tripped", supervisor_->tripped()},
                     {"cause", rig::tripCauseName(trip.cause)},
                     {"detail", tripText(trip)},
                     {"trips", supervisor_->tripCount()},
                     {"held_ticks", supervisor_->heldTicks()},
                     {"max_consecutive_failures", supervisor_->maxConsecutiveFailures()}};
    if (recorder_) {
        hwj["recording"] = {{"path", request_.recordPath},
                            {"rows", recorder_->rowsWritten()},
                            {"samples_dropped_by_loop_ring", st.samplesDropped},
                            {"samples_dropped_by_recorder", recorder_->dropped()},
                            {"on_failure", recordingFailureName(request_.onRecordFailure)},
                            {"error", nullIfEmpty(recordError_)}};
    }
    // Which rig: the register map by name and source, the device as it identifies itself.
    rig::RigIdentity id;
    if (backend_ && backend_->identity(id)) {
        hwj["register_map"] = {{"device", id.mapDevice}, {"source", id.mapSource}};
        hwj["device"] = nullIfEmpty(id.device);
    }
    rig::LinkStats ls;
    if (backend_ && backend_->linkStats(ls)) {
        hwj["modbus"] = {{"transactions", ls.transactions}, {"failures", ls.failures},
                         {"timeouts", ls.timeouts},         {"comm_errors", ls.commErrors},
                         {"bad_replies", ls.badReplies},    {"stale_replies", ls.staleReplies},
                         {"sample_rereads", ls.sampleRereads},
                         {"reconnects", ls.reconnects},     {"device_faults", ls.deviceFaults},
                         {"round_trip_s", {{"p50", ls.roundTripP50_s}, {"p99", ls.roundTripP99_s},
                                           {"p999", ls.roundTripP999_s}, {"max", ls.roundTripMax_s},
                                           {"mean", ls.roundTripMean_s}}}};
    }
    return hwj;
}

nlohmann::json runEventsJson(const RunStateMachine& machine, std::size_t from) {
    nlohmann::json list = nlohmann::json::array();
    const auto& events = machine.events();
    for (std::size_t i = from; i < events.size(); ++i) {
        const RunStateEvent& e = events[i];
        const bool t = std::isfinite(e.clock.experimentTime_s);
        list.push_back({{"kind", e.kind},
                        {"text", e.text},
                        {"wall_time", e.wallTime},
                        {"t_s", t ? nlohmann::json(e.clock.experimentTime_s) : nlohmann::json(nullptr)},
                        {"clock", !t ? "none" : e.clock.approach ? "approach" : "experiment"},
                        {"state", runStateKey(e.to)}});
    }
    return list;
}

nlohmann::json Session::resultJson() const {
    if (!finished_) throw std::logic_error("session: resultJson() before the run finished");
    auto j = experiment::toJson(result_, &request_.runner.experiment);
    j["state"] = runStateKey(machine_->state());
    j["events"] = runEventsJson(*machine_, machine_->runFirstEvent());
    if (hardware()) {
        addPaperStyleSupplies(j, result_);
        j["integrator"] = nullptr;
        j["profile"] = "hardware";  // the plant is the rig's own, not a simulated profile
        j["backend"] = url_.text;
        j["hardware"] = hardwareJson();
        return j;
    }
    j["integrator"] = sim::integratorName(request_.integrator.kind);
    j["profile"] = model::describeProfile(params_);
    if (recorder_) {
        j["recording"] = {{"path", request_.recordPath},
                          {"rows", recorder_->rowsWritten()},
                          {"on_failure", recordingFailureName(request_.onRecordFailure)},
                          {"error", nullIfEmpty(recordError_)}};
    }
    return j;
}

nlohmann::json Session::activationFailedJson(const std::string& why) const {
    nlohmann::json j;
    j["ok"] = false;
    j["error"] = "activation failed: " + why;
    j["experiment"] = request_.runner.experiment.id;
    j["backend"] = url_.text;
    j["hardware"] = {{"url", url_.text}, {"activated", false}};
    j["complete"] = false;
    j["state"] = runStateKey(machine_->state());
    j["events"] = runEventsJson(*machine_, machine_->runFirstEvent());
    return j;
}

}  // namespace ehss::session
