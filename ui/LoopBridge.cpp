#include "LoopBridge.h"

#include <stdexcept>

namespace ehss::ui {

LoopBridge::LoopBridge(QObject* parent) : QObject(parent) {
    timer_.setInterval(33);
    timer_.setTimerType(Qt::PreciseTimer);
    connect(&timer_, &QTimer::timeout, this, &LoopBridge::drain);
    machine_.setListener([this](const session::RunStateEvent& e) {
        emit runEvent(e);
        if (e.from != e.to) emit stateChanged(static_cast<int>(e.to));
    });
}

LoopBridge::~LoopBridge() {
    machine_.setListener({});  // nothing is told about the teardown
    if (starter_.joinable()) starter_.join();
    if (session_ && session_->started()) session_->live().stop();
}

session::Session* LoopBridge::liveSession() {
    if (pending_) return pending_.get();
    if (session_ && !session_->ended() && session::isLive(machine_.state())) return session_.get();
    return nullptr;
}

bool LoopBridge::begin(const session::RunRequest& request, session::SampleStore& store, const std::string& describe) {
    if (isActive() || isStarting()) throw std::logic_error("a run is active: stop it before starting another");
    // The machine refuses first (a latched trip), before any rig I/O or recording file.
    if (const auto why = machine_.check(session::RunInput::Start); !why.accepted) {
        machine_.apply(session::RunInput::Start);  // logs the refusal
        throw std::logic_error(why.reason);
    }
    auto session = std::make_unique<session::Session>(request, &machine_);  // validates; no rig I/O yet
    session->begin(describe);
    if (!session->hardware()) {
        try {
            session->start();  // a simulation activates at once
        } catch (const std::exception& e) {
            session->activated(false, e.what());
            throw;
        }
        session->activated(true);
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
    session->activated(ok, message.toStdString());  // Approaching / Running / Tripped, or Idle
    if (!ok) {
        session.reset();  // never started: discarded (its recording closed)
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
    endSeen_ = false;
    session_ = std::move(session);  // the previous (ended) run's loop is joined here
    twinAlarmsSeen_.assign(session_->request().runner.supplies.size(), 0);
    timer_.start();
    drain();
}

experiment::LiveStatus LoopBridge::status() const {
    return session_ && session_->started() ? session_->live().status() : experiment::LiveStatus{};
}

namespace {
QString reasonOf(const session::RunStateMachine::Outcome& o) {
    return o.accepted ? QString() : QString::fromStdString(o.reason);
}
}  // namespace

QString LoopBridge::pause() {
    if (auto* s = liveSession()) return reasonOf(s->pause());
    return reasonOf(machine_.apply(session::RunInput::Pause));
}
QString LoopBridge::resume() {
    if (auto* s = liveSession()) return reasonOf(s->resume());
    return reasonOf(machine_.apply(session::RunInput::Resume));
}
QString LoopBridge::step() {
    if (auto* s = liveSession()) return reasonOf(s->step());
    return reasonOf(machine_.apply(session::RunInput::Pause, {}, {}, "step"));
}
QString LoopBridge::stop() {
    if (auto* s = liveSession()) return reasonOf(s->stop());
    return reasonOf(machine_.apply(session::RunInput::Stop));
}
QString LoopBridge::setSpeed(double speed) {
    experiment::LiveRun::validateSpeed(speed);
    if (isActive()) session_->live().setSpeed(speed);
    return {};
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
    if (!session_ || !session_->started()) return;
    QElapsedTimer frame;
    frame.start();
    auto& live = session_->live();
    const auto toStore = [this](const experiment::Sample* s, std::size_t n) { appendToStore(s, n); };
    // Drains, then feeds the machine what the loop reported (trip, faults while tripped, the
    // end of the approach, the end of the loop), after the samples that led to it.
    const int n = static_cast<int>(session_->poll(toStore));
    drained_ += static_cast<std::uint64_t>(n);
    experiment::ParameterAppliedEvent ev;
    while (live.parameterEvents().pop(ev)) emit parametersApplied(ev.version, ev.tick, ev.t_s);
    pollTwinAlarms();
    if (n > 0) {
        emit batchArrived(n);
        frameTimes_.push_back(static_cast<double>(frame.nsecsElapsed()) * 1e-9);
    }
    emit statusUpdated();
    if (session_->ended() && !endSeen_) {
        endSeen_ = true;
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
    // A loop still stopping (its run just ended) gets it too: nothing reaches the rig after.
    if (auto* s = liveSession()) s->emergencyStop();
    else if (session_ && session_->started() && !session_->ended()) session_->emergencyStop();
    else machine_.apply(session::RunInput::EmergencyStop);
    emit statusUpdated();
}

QString LoopBridge::rearm() {
    QString why;
    if (auto* s = liveSession()) why = reasonOf(s->rearm());
    else why = reasonOf(machine_.apply(session::RunInput::Rearm));
    emit statusUpdated();
    return why;
}

}  // namespace ehss::ui
