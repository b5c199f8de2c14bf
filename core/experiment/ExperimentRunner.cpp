#include "experiment/ExperimentRunner.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "model/Quintic.h"
#include "rig/SimulatedBackend.h"

namespace ehss::experiment {

namespace {
// A measurement stamped later than its tick by more than this is worked at its own time.
constexpr double kLateMeasurement_s = 1e-6;
}  // namespace

const LaneResult* RunResult::lane(model::SupplyKind kind) const {
    for (const auto& l : lanes) {
        if (l.supply == kind) return &l;
    }
    return nullptr;
}

ExperimentRunner::ExperimentRunner(const RunnerConfig& config,
                                   std::vector<std::unique_ptr<rig::Backend>> backends)
    : config_(config),
      active_(config.experiment.applyTo(config.params)),
      vspc_(active_),
      pending_(active_) {
    if (backends.size() != config_.supplies.size()) {
        throw std::invalid_argument("runner: " + std::to_string(backends.size()) + " backends for " +
                                    std::to_string(config_.supplies.size()) + " supplies");
    }
    if (!config_.experiment.reference) throw std::invalid_argument("runner: experiment has no reference");
    sampleTime_ = active_.get("control.sample_time");
    experimentTicks_ = static_cast<std::uint64_t>(std::llround(config_.experiment.duration_s / sampleTime_));
    totalTicks_.store(experimentTicks_);
    for (std::size_t i = 0; i < backends.size(); ++i) {
        Lane lane;
        lane.supply = config_.supplies[i];
        lane.backend = std::move(backends[i]);
        lane.controller = control::makeController(config_.controller, active_);
        lanes_.push_back(std::move(lane));
    }
}

ExperimentRunner::~ExperimentRunner() = default;

const char* runPhaseName(RunPhase phase) {
    switch (phase) {
        case RunPhase::Approach: return "approach";
        case RunPhase::Experiment: return "experiment";
        case RunPhase::Hold: return "hold";
        case RunPhase::Tripped: return "tripped";
    }
    return "?";
}

void ExperimentRunner::start() {
    const ReferenceSample r0 = config_.experiment.reference->evaluate(0.0);
    std::vector<model::Measurement> rest(lanes_.size());
    for (std::size_t i = 0; i < lanes_.size(); ++i) {
        Lane& lane = lanes_[i];
        if (lane.backend->state() != rig::BackendState::Active) lane.backend->activate();
        lane.backend->setParameters(active_);
        model::Measurement& y = rest[i];
        const rig::IoStatus st = lane.backend->read(0.0, y);
        if (st != rig::IoStatus::Ok) {
            throw std::runtime_error(std::string("backend '") + lane.backend->name() +
                                     "' failed its first read: " + rig::statusText(st) + ": " +
                                     lane.backend->lastError());
        }
        if (guard_) {
            if (const std::string why = guard_->checkStart(i, y); !why.empty()) {
                lane.backend->write({0.0, 0.0, false});
                throw std::runtime_error("cannot start on '" + lane.backend->name() + "': " + why);
            }
        }
        if (config_.twin.enabled) {
            rig::TwinConfig tc;
            tc.params = config_.twin.params ? *config_.twin.params : active_;
            tc.params.set("control.sample_time", active_.get("control.sample_time"));
            tc.supply = lane.supply;
            tc.hardware = !lane.backend->isSimulated();
            lane.twin = std::make_unique<rig::TwinWatch>(tc, config_.twin.monitor);
            lane.twin->anchor(y);
        }
    }
    // The approach: every lane moves from where it rests to x_d(0) in the same time, set by the
    // farthest one; a quintic q(s) = 10 s^3 - 15 s^4 + 6 s^5 peaks at 1.875 d / T in speed and
    // 5.7735 d / T^2 in acceleration.
    double farthest = 0.0;
    for (const auto& y : rest) farthest = std::max(farthest, std::fabs(y.position_m - r0.position_m));
    sampleTime_ = active_.get("control.sample_time");
    approach_s_ = approachMove_s_ = 0.0;
    if (farthest > active_.get("safety.approach_tolerance")) {
        approachMove_s_ = std::max({1.875 * farthest / active_.get("safety.approach_speed"),
                                    std::sqrt(5.7735 * farthest / active_.get("safety.approach_accel")), sampleTime_});
        approach_s_ = std::ceil((approachMove_s_ + active_.get("safety.approach_settle")) / sampleTime_ - 1e-9) *
                      sampleTime_;
    }
    offset_s_ = approach_s_;
    holdRequested_ = false;
    rate_ = 1.0;
    holdRamp_s_ = active_.get("safety.hold_ramp");
    lastLoopTime_s_ = 0.0;
    totalTicks_.store(experimentTicks_ + static_cast<std::uint64_t>(std::llround(approach_s_ / sampleTime_)),
                      std::memory_order_release);
    for (std::size_t i = 0; i < lanes_.size(); ++i) {
        Lane& lane = lanes_[i];
        lane.rest_m = rest[i].position_m;
        lane.controller->reset(rest[i], referenceAt(lane, -approach_s_));
        lane.metrics = LaneMetrics{};
        lane.lastValve_V = 0.0;
        lane.lastCmd = {0.0, 0.0, false};
        lane.estimatedSupply_J = 0.0;
        lane.lastTime_s = 0.0;
        lane.lastSampleTime_s = 0.0;
        lane.haveSample = false;
    }
    if (guard_) guard_->onStart(lanes_.size(), 0.0);
    valveCoeff_ = active_.get("valve.flow_gain") * std::sqrt(2.0 / active_.get("plant.oil_density"));
    valveMax_V = active_.get("valve.u_max");
    tick_ = 0;
    frozen_ = false;
    for (auto& lane : lanes_) lane.haveTruthAtTrip = false;
    experimentTicksDone_ = 0;
    lastExperimentTime_ = 0.0;
    phase_.store(static_cast<int>(approach_s_ > 0.0 ? RunPhase::Approach : RunPhase::Experiment));
    experimentTime_.store(-approach_s_);
    failure_.clear();
}

ReferenceSample ExperimentRunner::referenceAt(const Lane& lane, double te, double rate, double rateDot) const noexcept {
    ReferenceSample r{};
    if (te >= -0.5 * sampleTime_) {
        r = config_.experiment.reference->evaluate(te);
    } else {
        // Approach: the quintic from the rest position over approachMove_s_, then x_d(0) held.
        const double d = config_.experiment.reference->evaluate(0.0).position_m - lane.rest_m;
        const model::Quintic q = model::quintic((te + approach_s_) / approachMove_s_, approachMove_s_);
        r.position_m = lane.rest_m + d * q.q;
        r.velocity_m_s = d * q.dq;
        r.accel_m_s2 = d * q.ddq;
        r.jerk_m_s3 = d * q.dddq;
    }
    if (rate != 1.0) {
        const double v = r.velocity_m_s, a = r.accel_m_s2, j = r.jerk_m_s3;
        r.velocity_m_s = rate * v;
        r.accel_m_s2 = rate * rate * a + rateDot * v;
        r.jerk_m_s3 = rate * rate * rate * j + 3.0 * rate * rateDot * a;
    }
    return r;
}

void ExperimentRunner::submitParameters(const model::ParameterSet& params) {
    std::lock_guard<std::mutex> lock(pendingMutex_);
    pending_ = params;
    ++pendingVersion_;
    hasPending_.store(true, std::memory_order_release);
}

void ExperimentRunner::applyPending() noexcept {
    if (!hasPending_.load(std::memory_order_acquire)) return;
    std::unique_lock<std::mutex> lock(pendingMutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;  // the GUI is writing it right now: next tick
    active_ = pending_;             // same size: copy-assignment reuses the storage
    const std::uint64_t version = pendingVersion_;
    hasPending_.store(false, std::memory_order_release);
    lock.unlock();
    vspc_.setParameters(active_);
    for (auto& lane : lanes_) {
        lane.controller->setParameters(active_);
        lane.backend->setParameters(active_);
    }
    appliedVersion_.store(version);
    const double t = tickTime(tick_);
    for (auto* sink : sinks_) sink->onParametersApplied(tick_, t, version);
}

TickStatus ExperimentRunner::tick(double t_s) noexcept {
    if (!failure_.empty()) return TickStatus::Failed;
    if (tick_ >= totalTicks()) return TickStatus::Finished;
    applyPending();
    // The experiment clock of this tick: the loop clock less the approach and what holds took.
    // A hold slows it to a stop over holdRamp_s_ (and a resume speeds it up), the offset growing
    // by the loop time the experiment did not get (trapezoid over the tick).
    const double dLoop = tick_ == 0 ? 0.0 : t_s - lastLoopTime_s_;
    lastLoopTime_s_ = t_s;
    // A latched trip stops the experiment clock where it tripped: the run has ended, the loop
    // only holds the safe output (and the guard watches for later faults or a re-arm).
    const bool frozen = guard_ && guard_->latched();
    if (frozen && !frozen_) {
        for (auto& lane : lanes_) {
            const rig::EnergyTruth* e = lane.backend->truth();
            lane.haveTruthAtTrip = e != nullptr;
            if (e) lane.truthAtTrip = *e;
        }
    }
    if (!frozen && frozen_) {
        for (auto& lane : lanes_) lane.haveTruthAtTrip = false;  // re-armed: the run goes on
    }
    frozen_ = frozen;
    const double target = holdRequested_ || frozen ? 0.0 : 1.0;
    double rateDot = 0.0;
    if (frozen) {
        // No ramp: the output is the safe one, not a reference to follow. The clock is held
        // bit for bit where it stopped (the offset takes up the loop time).
        offset_s_ = t_s - experimentTime_.load(std::memory_order_relaxed);
        rate_ = 0.0;
    } else if (rate_ != target || rate_ != 1.0) {
        const double step = dLoop / holdRamp_s_;
        const double next = target < rate_ ? std::max(target, rate_ - step) : std::min(target, rate_ + step);
        offset_s_ += (1.0 - 0.5 * (rate_ + next)) * dLoop;
        if (next != rate_) rateDot = target < rate_ ? -1.0 / holdRamp_s_ : 1.0 / holdRamp_s_;
        rate_ = next;
    }
    const double te = frozen ? experimentTime_.load(std::memory_order_relaxed) : t_s - offset_s_;
    const bool hold = holdRequested_ || rate_ < 1.0;
    const RunPhase ph = frozen ? RunPhase::Tripped
                        : hold ? RunPhase::Hold
                        : te < -0.5 * sampleTime_ ? RunPhase::Approach
                                                  : RunPhase::Experiment;
    if (hold || frozen || rateDot != 0.0) {
        // The run ends later by the hold: this tick, then what is left of the experiment.
        const double left = std::max(0.0, config_.experiment.duration_s - te);
        totalTicks_.store(static_cast<std::uint64_t>(std::llround(t_s / sampleTime_ + left / sampleTime_)),
                          std::memory_order_release);
    }
    phase_.store(static_cast<int>(ph), std::memory_order_release);
    experimentTime_.store(te, std::memory_order_release);
    if (guard_) guard_->onTick(te, ph == RunPhase::Approach);
    const std::uint32_t phaseFlags = ph == RunPhase::Approach ? kSampleApproach : ph == RunPhase::Hold ? kSampleHold : 0u;
    for (std::size_t i = 0; i < lanes_.size(); ++i) {
        Lane& lane = lanes_[i];
        model::Measurement y;
        const rig::IoStatus st = lane.backend->read(t_s, y);
        // A hardware read that waited for a slow reply returns a state newer than the tick's
        // wake-up: the lane works at the measurement's time (reference, guard, controller and
        // sample), so a late reply is not taken for a tracking error. Simulated backends
        // measure at t_s exactly.
        double tl = t_s;
        double tel = te;
        if (st == rig::IoStatus::Ok && y.t_s > t_s + kLateMeasurement_s) {
            tl = y.t_s;
            tel = te + rate_ * (tl - t_s);
        }
        ReferenceSample rl = referenceAt(lane, tel, rate_, rateDot);  // the reference this lane's controller sees
        // A rig's read-ahead sample describes the instant its request went out, before this
        // tick (by a period, or by a stall of the loop between that request and its reply):
        // the row, hence the metrics, pairs it with the reference of that instant, so a late
        // tick is not booked as tracking error. The controller keeps the tick's reference (and
        // the guard its time: a valve rate over time stamps that step back would be garbage).
        const bool earlier = st == rig::IoStatus::Ok && y.t_s < tl - kLateMeasurement_s;
        const double tem = earlier ? tel + rate_ * (y.t_s - tl) : tel;
        rig::ReferenceOffset rowOffset;
        const double dt = tick_ == 0 ? sampleTime_ : tl - lane.lastTime_s;
        lane.lastTime_s = tl;
        rig::TwinSample twin;
        if (lane.twin && st == rig::IoStatus::Ok) twin = lane.twin->observe(y);  // judged with its row below
        std::uint32_t flags = phaseFlags;
        model::ActuatorCommands cmd{0.0, 0.0, false};
        control::ControllerOutput out{};
        double psd = 0.0;
        control::SupplyCommand sc{};
        bool control = true;
        if (guard_) {
            if (st != rig::IoStatus::Ok) guard_->onBackendError(i, lane.backend->lastError());
            rig::ReferenceOffset off;
            const rig::GuardVerdict v = guard_->afterRead(
                i, tl, st, y, {rl.position_m, rl.velocity_m_s, rl.accel_m_s2, rl.jerk_m_s3}, off);
            if (v == rig::GuardVerdict::Safe || v == rig::GuardVerdict::Hold) {
                lane.lastCmd = v == rig::GuardVerdict::Safe ? guard_->safeOutput() : lane.lastCmd;
                lane.lastValve_V = lane.lastCmd.valve_V;
                lane.backend->write(lane.lastCmd);
                if (lane.twin) lane.twin->command(lane.lastCmd);
                // A held-over failure has no data (a gap); a trip with a clean reading is
                // recorded with the safe output that was written, once: after it the run has
                // ended (frozen) and nothing more is sampled.
                if (v == rig::GuardVerdict::Hold || st != rig::IoStatus::Ok || frozen) continue;
                cmd = lane.lastCmd;
                flags |= kSampleTripped;
                control = false;
            } else {
                rl.position_m += off.position_m;
                rl.velocity_m_s += off.velocity_m_s;
                rl.accel_m_s2 += off.accel_m_s2;
                rl.jerk_m_s3 += off.jerk_m_s3;
                rowOffset = off;
                if (v == rig::GuardVerdict::Rearm) {
                    lane.controller->reset(y, rl);
                    lane.lastValve_V = 0.0;
                }
            }
        } else if (st != rig::IoStatus::Ok) {
            // Allocation is acceptable here: the run is over.
            failure_ = std::string(model::supplyTitle(lane.supply)) + ": " + rig::statusText(st) +
                       " at t = " + model::formatValue(te) + " s: " + lane.backend->lastError();
            writeSafeOutput();
            return TickStatus::Failed;
        }
        if (control) {
            psd = vspc_.desiredPressure(rl.velocity_m_s, y.p1_Pa, y.p2_Pa, lane.lastValve_V);
            sc = vspc_.command(lane.supply, psd);
            out = lane.controller->step(y, rl, dt);
            cmd = {out.valve_V, sc.prv_V, true};
            if (guard_ && !guard_->beforeWrite(i, tl, cmd)) {
                cmd = guard_->safeOutput();
                flags |= kSampleVetoed | kSampleTripped;
            }
            lane.backend->write(cmd);
            lane.lastCmd = cmd;
            if (lane.twin) lane.twin->command(cmd);
        }

        Sample s;
        s.tick = tick_;
        s.lane = static_cast<std::int32_t>(i);
        s.supply = static_cast<std::int32_t>(lane.supply);
        s.t_s = tem;
        s.xd_m = rl.position_m;
        s.xdDot_m_s = rl.velocity_m_s;
        if (earlier) {
            const ReferenceSample rm = referenceAt(lane, tem, rate_, rateDot);
            s.xd_m = rm.position_m + rowOffset.position_m;
            s.xdDot_m_s = rm.velocity_m_s + rowOffset.velocity_m_s;
        }
        s.x_m = y.position_m;
        s.v_m_s = y.velocity_m_s;
        s.p1_Pa = y.p1_Pa;
        s.p2_Pa = y.p2_Pa;
        s.ps_Pa = y.ps_Pa;
        s.psd_Pa = psd;
        s.psCmd_Pa = sc.command_Pa;
        // What was written (a vetoed or tripped tick wrote the safe output, not the controller's).
        s.u_V = cmd.valve_V;
        s.urv_V = cmd.prv_V;
        // Margin for the valve's actual direction: the command in force while measured.
        s.margin_Pa = lane.lastValve_V >= 0.0 ? y.ps_Pa - y.p1_Pa : y.ps_Pa - y.p2_Pa;
        const bool experimentTick = (flags & kSampleNotExperiment) == 0;
        if (const rig::EnergyTruth* e = lane.backend->truth()) {
            s.pumpFlow_m3_s = e->pumpFlow_m3_s;
            s.supply_J = e->supply_J;
            s.useful_J = e->useful_J;
            s.metering_J = e->metering_J;
            s.relief_J = e->relief_J;
            s.leakage_J = e->leakage_J;
            s.friction_J = e->friction_J;
            s.stored_J = e->compression_J + e->kinetic_J + e->stopSpring_J;
            s.pilot_J = e->pilot_J;
        } else {
            // Hardware: pump-port flow of eq (1) from the measured pressures and the command in
            // force, QP = c u sqrt(ps - p1) (u >= 0) or -c u sqrt(ps - p2) (u < 0), QP >= 0.
            const double u = std::clamp(lane.lastValve_V, -valveMax_V, valveMax_V);
            const double dp = u >= 0.0 ? y.ps_Pa - y.p1_Pa : y.ps_Pa - y.p2_Pa;
            const double qp = std::fabs(u) * valveCoeff_ * std::sqrt(std::max(dp, 0.0));
            s.pumpFlow_m3_s = std::isfinite(qp) ? qp : 0.0;
            // The experiment's energy, over the time since its last sample, so held-over ticks
            // (no sample) are not lost; the approach and pauses are not the experiment's.
            const double sinceSample = tel - lane.lastSampleTime_s;
            if (experimentTick && lane.haveSample && sinceSample > 0.0 && std::isfinite(y.ps_Pa)) {
                lane.estimatedSupply_J += y.ps_Pa * s.pumpFlow_m3_s * sinceSample;
            }
            s.supply_J = lane.estimatedSupply_J;
        }
        s.theta1 = out.theta1;
        s.theta2 = out.theta2;
        s.flags = flags | (out.saturated ? kSampleSaturated : 0u);
        // The twin's monitor judges experiment rows that did not trip (TwinWatch's rule), on
        // loop time; an alarm reports the row's experiment time.
        if (lane.twin && st == rig::IoStatus::Ok) {
            lane.twin->judge(tl, tem, (flags & (kSampleNotExperiment | kSampleTripped)) == 0);
        }
        if (twin.valid) {
            s.rx_m = twin.residual[0];
            s.rv_m_s = twin.residual[1];
            s.rp1_Pa = twin.residual[2];
            s.rp2_Pa = twin.residual[3];
            s.rps_Pa = twin.residual[4];
            s.flags |= kSampleTwin;
        }
        if (experimentTick) {
            if ((flags & kSampleTripped) == 0) lane.metrics.add(s);
            lane.lastSampleTime_s = tel;
            lane.haveSample = true;
        }
        lane.lastValve_V = cmd.valve_V;
        for (auto* sink : sinks_) sink->onSample(s);
    }
    if (ph == RunPhase::Experiment) {
        lastExperimentTime_ = te;
        ++experimentTicksDone_;
    }
    ++tick_;
    return tick_ >= totalTicks() ? TickStatus::Finished : TickStatus::Running;
}

void ExperimentRunner::writeSafeOutput() noexcept {
    for (auto& lane : lanes_) lane.backend->write({0.0, 0.0, false});
}

RunResult ExperimentRunner::finish() {
    RunResult res;
    res.experiment = config_.experiment.id;
    res.controller = control::controllerName(config_.controller);
    res.alpha = active_.get("vspc.alpha");
    res.ticks = experimentTicksDone_;
    res.duration_s = static_cast<double>(experimentTicksDone_) * sampleTime_;
    // A paced live run may skip late deadlines: the run lasted up to its last tick + Ts.
    if (experimentTicksDone_ > 0 && lastExperimentTime_ + sampleTime_ > res.duration_s + 0.5 * sampleTime_) {
        res.duration_s = lastExperimentTime_ + sampleTime_;
    }
    res.ok = failure_.empty();
    res.error = failure_;
    res.plannedDuration_s = config_.experiment.duration_s;
    res.tripped = frozen_;
    // Complete: the experiment clock reached its last tick. A paced run that skipped late
    // deadlines on the way (counted as skipped ticks) still ran to its end.
    const bool reachedEnd = experimentTicksDone_ >= experimentTicks_ ||
                            (experimentTicksDone_ > 0 && lastExperimentTime_ + 1.5 * sampleTime_ >=
                                                             static_cast<double>(experimentTicks_) * sampleTime_);
    res.complete = res.ok && !frozen_ && reachedEnd;
    const double tEnd = res.duration_s;
    for (auto& lane : lanes_) {
        LaneResult lr;
        lr.supply = lane.supply;
        lr.backend = lane.backend->name();
        if (res.ok && !frozen_) {
            model::Measurement y;
            lane.backend->read(tEnd + offset_s_, y);  // the plant moves on to the end of the last interval
        }
        lr.metrics = lane.metrics;
        if (const rig::EnergyTruth* e = lane.backend->truth()) {
            lr.exactEnergy = true;
            // Tripped: the figures end where the clock stopped (the plant idling on the safe
            // output afterwards is not the experiment's).
            lr.energy = lane.haveTruthAtTrip ? lane.truthAtTrip : *e;
            lr.energy_J = lr.energy.supply_J;
        }
        if (const sim::IntegratorStats* solver = lane.backend->solverStats()) lr.solver = *solver;
        if (lane.twin) {
            lr.twin = true;
            lr.twinCommandDelay_s = lane.twin->twin().commandDelay_s();
            rig::ResidualMonitor& monitor = lane.twin->monitor();
            lr.twinBaseline = config_.twin.baseline;
            lr.twinThresholds = monitor.config().threshold;
            monitor.flushPending();  // a trip or the end came before a cause was read
            lr.twinStats = monitor.stats();
            for (std::size_t a = 0; a < monitor.alarmCount(); ++a) lr.twinAlarms.push_back(monitor.alarm(a));
            lr.twinAlarmsDropped = monitor.alarmsDropped();
        }
        res.lanes.push_back(lr);
    }
    writeSafeOutput();
    // Paper-style accounting from the load-sensing lane's ps trace (or the first lane's).
    const LaneResult* src = res.lane(model::SupplyKind::LoadSensing);
    if (!src && !res.lanes.empty()) src = &res.lanes.front();
    const double qFix = active_.get("supply.q_fix");
    res.paperFixed_J = active_.get("supply.p_fix") * qFix * tEnd;
    if (src) {
        res.paperVspc_J = qFix * (src->exactEnergy ? src->energy.psIntegral_Pa_s
                                                   : src->metrics.psIntegral_Pa_s);
    }
    for (std::size_t i = 0; i < res.lanes.size(); ++i) {
        auto& lr = res.lanes[i];
        if (!lr.exactEnergy) {
            lr.energy_J = lr.supply == model::SupplyKind::Fixed ? res.paperFixed_J
                          : lr.supply == model::SupplyKind::Vspc ? qFix * lr.metrics.psIntegral_Pa_s
                                                                 : lanes_[i].estimatedSupply_J;
        }
    }
    return res;
}

RunResult runSimulation(const RunnerConfig& config, const sim::IntegratorConfig& integrator,
                        std::vector<SampleSink*> sinks, const std::atomic<bool>* stop, rig::TickGuard* guard) {
    const auto wall0 = std::chrono::steady_clock::now();
    const model::ParameterSet params = config.experiment.applyTo(config.params);
    const double x0 = config.experiment.reference->evaluate(0.0).position_m;
    std::vector<std::unique_ptr<rig::Backend>> backends;
    for (const auto supply : config.supplies) {
        rig::SimulatedBackendConfig bc;
        bc.params = params;
        bc.supply = supply;
        bc.integrator = integrator;
        bc.initialPosition_m = x0;
        backends.push_back(std::make_unique<rig::SimulatedBackend>(bc));
    }
    ExperimentRunner runner(config, std::move(backends));
    for (auto* s : sinks) runner.addSink(s);
    if (guard) runner.setTickGuard(guard);
    runner.start();
    TickStatus st = TickStatus::Running;
    bool stopped = false;
    for (std::uint64_t k = 0; st == TickStatus::Running; ++k) {
        if (stop && stop->load(std::memory_order_relaxed)) {
            stopped = true;
            break;
        }
        st = runner.tick(runner.tickTime(k));
        if (runner.tripped()) break;  // the run ended at the trip, as a live one is stopped there
    }
    RunResult res = runner.finish();
    if (stopped) {
        res.ok = false;
        res.error = "stopped";
    }
    res.wallTime_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return res;
}

}  // namespace ehss::experiment
