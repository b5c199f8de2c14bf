#include "LoopBridge.h"

#include <algorithm>
#include <stdexcept>

#include "rig/BackendFactory.h"

namespace ehss::ui {

LoopBridge::LoopBridge(QObject* parent) : QObject(parent) {
    buffer_.resize(8192);
    timer_.setInterval(33);
    timer_.setTimerType(Qt::PreciseTimer);
    connect(&timer_, &QTimer::timeout, this, &LoopBridge::drain);
}

LoopBridge::~LoopBridge() {
    if (live_) live_->stop();
}

void LoopBridge::begin(const LiveRequest& request, SampleStore& store) {
    if (isActive()) throw std::logic_error("a run is active: stop it before starting another");
    experiment::LiveRun::validateSpeed(request.speed);
    LiveRequest req = request;
    BackendRequest br;
    br.url = BackendUrl::parse(request.backendUrl);
    br.rig = request.rig;
    if (br.url.scheme != "sim") {
        // A rig has one real supply and runs in real time: the load-sensing lane if selected.
        auto& sup = req.runner.supplies;
        const bool ls = std::find(sup.begin(), sup.end(), model::SupplyKind::LoadSensing) != sup.end();
        if (sup.size() > 1) sup = {ls ? model::SupplyKind::LoadSensing : sup.front()};
        req.speed = 1.0;
    }
    br.params = req.runner.experiment.applyTo(req.runner.params);
    br.supplies = req.runner.supplies;
    br.integrator = req.integrator;
    br.integrator.nominalInterval_s = br.params.get("control.sample_time");
    br.initialPosition_m = req.runner.experiment.reference->evaluate(0.0).position_m;
    auto backends = makeBackends(br);
    auto runner = std::make_unique<experiment::ExperimentRunner>(req.runner, std::move(backends));
    // The safety supervisor sits in the one tick path for every backend (issue 5): limits
    // from the register map for a rig, from the stroke for the simulation.
    rig::BackendOptions limitsFor;
    limitsFor.supplies = br.supplies;
    limitsFor.params = br.params;
    auto supervisor = std::make_unique<rig::SafetySupervisor>(rig::safetyLimitsFor(br.url.text, limitsFor));
    runner->setTickGuard(supervisor.get());
    const rig::Backend* backend = &runner->backend(0);
    experiment::LiveRunConfig lc;
    lc.speed = req.speed;
    lc.realtimePriority = req.realtimePriority;
    lc.lockMemory = req.lockMemory;
    lc.nominalTicks = br.url.scheme == "sim";  // a simulation keeps its own clock
    lc.holdWhilePaused = !lc.nominalTicks;     // a rig is held, never left on its last command
    auto live = std::make_unique<experiment::LiveRun>(std::move(runner), lc);
    live->pauseAt(req.pauseAt_s);
    live->start();  // may throw (backend activation): nothing of the previous run touched yet

    // Started: the samples wait in the ring until the first drain (this thread).
    std::vector<int> lanes;
    for (auto s : req.runner.supplies) lanes.push_back(static_cast<int>(s));
    store.setLanes(lanes);
    const double ts = br.params.get("control.sample_time");
    store.reserve(static_cast<std::size_t>(req.runner.experiment.duration_s / ts) + 16);
    store_ = &store;
    frameTimes_.clear();
    frameTimes_.reserve(1 << 14);
    drained_ = 0;
    ended_ = false;
    live_ = std::move(live);  // the previous (ended) run's loop is joined here
    supervisor_ = std::move(supervisor);
    backend_ = backend;
    lastState_ = -1;
    lastPhase_ = -1;
    tripsSeen_ = rearmsSeen_ = 0;
    timer_.start();
    drain();
}

experiment::LiveState LoopBridge::state() const {
    return live_ ? live_->state() : experiment::LiveState::Idle;
}

experiment::LiveStatus LoopBridge::status() const {
    return live_ ? live_->status() : experiment::LiveStatus{};
}

void LoopBridge::pause() {
    if (isActive()) live_->pause();
}
void LoopBridge::resume() {
    if (isActive()) live_->resume();
}
void LoopBridge::step() {
    if (isActive()) live_->step();
}
void LoopBridge::stop() {
    if (isActive()) live_->stop();
}
void LoopBridge::setSpeed(double speed) {
    experiment::LiveRun::validateSpeed(speed);
    if (isActive()) live_->setSpeed(speed);
}

void LoopBridge::pauseAt(double t_s) {
    if (isActive()) live_->pauseAt(t_s);
}

bool LoopBridge::submitParameters(const model::ParameterSet& params) {
    if (!isActive()) return false;
    live_->runner().submitParameters(params);
    return true;
}

void LoopBridge::drain() {
    if (!live_) return;
    QElapsedTimer frame;
    frame.start();
    // Read "ended" before draining: everything pushed before the end is then in the ring.
    const bool endedNow = live_->isEnded();
    int n = 0;
    auto& ring = live_->samples();
    for (;;) {
        const std::size_t got = ring.popBulk(buffer_.data(), buffer_.size());
        if (store_) {
            for (std::size_t i = 0; i < got; ++i) store_->append(buffer_[i]);
        }
        n += static_cast<int>(got);
        if (got < buffer_.size()) break;
    }
    drained_ += static_cast<std::uint64_t>(n);
    experiment::ParameterAppliedEvent ev;
    while (live_->parameterEvents().pop(ev)) emit parametersApplied(ev.version, ev.tick, ev.t_s);
    // Trips and re-arms after the samples that led to them, so a chart shows them in place.
    const experiment::LiveStatus ls = live_->status();
    if (supervisor_) {
        const std::uint64_t trips = supervisor_->tripCount(), rearms = supervisor_->rearmCount();
        if (trips != tripsSeen_) {
            tripsSeen_ = trips;
            const rig::TripInfo info = supervisor_->tripInfo();
            emit tripped(QString::fromStdString(info.describe()), info.experimentTime_s);
        }
        if (rearms != rearmsSeen_) {
            rearmsSeen_ = rearms;
            emit rearmed(ls.experimentTime_s);
        }
    }
    const int phase = static_cast<int>(ls.phase);
    if (phase != lastPhase_) {
        lastPhase_ = phase;
        emit phaseChanged(phase);
    }
    const int st = static_cast<int>(live_->state());
    if (st != lastState_) {
        lastState_ = st;
        emit stateChanged(st);
    }
    if (n > 0) {
        emit batchArrived(n);
        frameTimes_.push_back(static_cast<double>(frame.nsecsElapsed()) * 1e-9);
    }
    emit statusUpdated();
    if (endedNow && !ended_) {
        ended_ = true;
        timer_.stop();
        const auto& res = live_->result();
        emit runEnded(res.ok, QString::fromStdString(res.ok ? std::string() : res.error));
    }
}

void LoopBridge::emergencyStop() {
    if (supervisor_) supervisor_->requestEmergencyStop();
    emit statusUpdated();
}

void LoopBridge::resetInterlock() {
    if (supervisor_) supervisor_->requestReset();
    emit statusUpdated();
}

QString LoopBridge::interlockCause() const {
    if (!supervisor_ || !supervisor_->tripped()) return {};
    return QString::fromStdString(supervisor_->tripInfo().describe());
}

}  // namespace ehss::ui
