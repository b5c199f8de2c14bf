#include "LoopBridge.h"

#include <stdexcept>

namespace ehss::ui {

LoopBridge::LoopBridge(QObject* parent) : QObject(parent) {
    timer_.setInterval(33);
    timer_.setTimerType(Qt::PreciseTimer);
    connect(&timer_, &QTimer::timeout, this, &LoopBridge::drain);
}

LoopBridge::~LoopBridge() {
    if (starter_.joinable()) starter_.join();
    if (session_ && session_->started()) session_->live().stop();
}

bool LoopBridge::begin(const session::RunRequest& request, session::SampleStore& store) {
    if (isActive() || isStarting()) throw std::logic_error("a run is active: stop it before starting another");
    auto session = std::make_unique<session::Session>(request);  // validates; no rig I/O yet
    if (!session->hardware()) {
        session->start();  // a simulation activates at once
        commit(std::move(session), &store);
        return true;
    }
    // A rig connects (up to its timeout and retries) off the GUI thread.
    if (starter_.joinable()) starter_.join();
    pending_ = std::move(session);
    pendingStore_ = &store;
    session::Session* s = pending_.get();
    starter_ = std::thread([this, s] {
        bool ok = true;
        QString message;
        try {
            s->start();
        } catch (const std::exception& e) {
            ok = false;
            message = QString::fromStdString(e.what());
        }
        QMetaObject::invokeMethod(this, [this, ok, message] { onStartDone(ok, message); }, Qt::QueuedConnection);
    });
    return false;
}

void LoopBridge::onStartDone(bool ok, const QString& message) {
    if (starter_.joinable()) starter_.join();
    auto session = std::move(pending_);
    session::SampleStore* store = pendingStore_;
    pendingStore_ = nullptr;
    if (!ok) {
        session.reset();  // never started: discarded (its recording closed) before anyone hears
        emit startFailed(message);  // the previous run kept
        return;
    }
    commit(std::move(session), store);
    emit started();
}

void LoopBridge::commit(std::unique_ptr<session::Session> session, session::SampleStore* store) {
    // Started: the samples wait in the ring until the first drain (this thread).
    const auto& req = session->request();
    if (store) {
        std::vector<int> lanes;
        for (auto s : req.runner.supplies) lanes.push_back(static_cast<int>(s));
        store->setLanes(lanes);
        const double ts = session->params().get("control.sample_time");
        store->reserve(static_cast<std::size_t>(req.runner.experiment.duration_s / ts) + 16);
    }
    store_ = store;
    frameTimes_.clear();
    frameTimes_.reserve(1 << 14);
    drained_ = 0;
    ended_ = false;
    session_ = std::move(session);  // the previous (ended) run's loop is joined here
    lastState_ = -1;
    lastPhase_ = -1;
    tripsSeen_ = rearmsSeen_ = 0;
    twinAlarmsSeen_.assign(session_->request().runner.supplies.size(), 0);
    timer_.start();
    drain();
}

experiment::LiveState LoopBridge::state() const {
    return session_ ? session_->live().state() : experiment::LiveState::Idle;
}

experiment::LiveStatus LoopBridge::status() const {
    return session_ ? session_->live().status() : experiment::LiveStatus{};
}

void LoopBridge::pause() {
    if (isActive()) session_->live().pause();
}
void LoopBridge::resume() {
    if (isActive()) session_->live().resume();
}
void LoopBridge::step() {
    if (isActive()) session_->live().step();
}
void LoopBridge::stop() {
    if (isActive()) session_->live().stop();
}
void LoopBridge::setSpeed(double speed) {
    experiment::LiveRun::validateSpeed(speed);
    if (isActive()) session_->live().setSpeed(speed);
}

void LoopBridge::pauseAt(double t_s) {
    if (isActive()) session_->live().pauseAt(t_s);
}

bool LoopBridge::submitParameters(const model::ParameterSet& params) {
    if (!isActive()) return false;
    session_->live().runner().submitParameters(params);
    return true;
}

void LoopBridge::appendToStore(const experiment::Sample* samples, std::size_t count) {
    if (!store_) return;
    for (std::size_t i = 0; i < count; ++i) store_->append(samples[i]);
}

void LoopBridge::drain() {
    if (!session_) return;
    QElapsedTimer frame;
    frame.start();
    auto& live = session_->live();
    // Read "ended" before draining: everything pushed before the end is then in the ring.
    const bool endedNow = live.isEnded();
    const auto toStore = [this](const experiment::Sample* s, std::size_t n) { appendToStore(s, n); };
    int n = static_cast<int>(session_->drain(toStore));
    if (endedNow && !ended_) {
        n += static_cast<int>(session_->finish(toStore));  // joins the ended loop; closes a recording
    }
    drained_ += static_cast<std::uint64_t>(n);
    experiment::ParameterAppliedEvent ev;
    while (live.parameterEvents().pop(ev)) emit parametersApplied(ev.version, ev.tick, ev.t_s);
    // Trips and re-arms after the samples that led to them, so a chart shows them in place.
    const experiment::LiveStatus ls = live.status();
    const rig::SafetySupervisor& sup = session_->supervisor();
    const std::uint64_t trips = sup.tripCount(), rearms = sup.rearmCount();
    if (trips != tripsSeen_) {
        tripsSeen_ = trips;
        const rig::TripInfo info = sup.tripInfo();
        emit tripped(QString::fromStdString(info.describe()), info.experimentTime_s);
    }
    if (rearms != rearmsSeen_) {
        rearmsSeen_ = rearms;
        emit rearmed(ls.experimentTime_s);
    }
    pollTwinAlarms();
    const int phase = static_cast<int>(ls.phase);
    if (phase != lastPhase_) {
        lastPhase_ = phase;
        emit phaseChanged(phase);
    }
    const int st = static_cast<int>(live.state());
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
        const auto& res = session_->result();
        emit runEnded(res.ok, QString::fromStdString(res.ok ? std::string() : res.error));
    }
}

void LoopBridge::pollTwinAlarms() {
    const auto& supplies = session_->request().runner.supplies;
    for (std::size_t lane = 0; lane < twinAlarmsSeen_.size() && lane < supplies.size(); ++lane) {
        const rig::ResidualMonitor* monitor = session_->twinMonitor(lane);
        if (!monitor) continue;
        // Written in full before counted (ResidualMonitor.h): safe while the loop runs.
        const std::size_t count = monitor->alarmCount();
        for (std::size_t& seen = twinAlarmsSeen_[lane]; seen < count; ++seen) {
            emit twinAlarm(static_cast<int>(supplies[lane]), monitor->alarm(seen));
        }
    }
}

void LoopBridge::emergencyStop() {
    if (session_) session_->supervisor().requestEmergencyStop();
    emit statusUpdated();
}

void LoopBridge::resetInterlock() {
    if (session_) session_->supervisor().requestReset();
    emit statusUpdated();
}

QString LoopBridge::interlockCause() const {
    if (!session_ || !session_->supervisor().tripped()) return {};
    return QString::fromStdString(session_->supervisor().tripInfo().describe());
}

}  // namespace ehss::ui
