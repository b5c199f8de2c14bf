// Run phases of the one tick loop (ExperimentRunner): the approach to x_d(0) before the
// experiment clock starts, the hold of a paused hardware run, a start refused by the tick
// guard, and what is recorded when the guard vetoes a command. On the simulated plant, which
// here starts away from x_d(0) as a rig does after a stop.
#include <QtTest>

#include <cmath>
#include <limits>

#include "experiment/ExperimentRunner.h"
#include "experiment/LiveRun.h"
#include "session/BackendFactory.h"
#include "rig/SafetySupervisor.h"
#include "rig/SimulatedBackend.h"

using namespace ehss;
using experiment::RunPhase;
using experiment::Sample;

namespace {

struct Log : experiment::SampleSink {
    std::vector<Sample> s;
    Log() { s.reserve(40000); }
    void onSample(const Sample& x) noexcept override { s.push_back(x); }
};

experiment::RunnerConfig harmonicLs() {
    experiment::RunnerConfig cfg;
    cfg.experiment = experiment::makeBuiltinExperiment("harmonic");
    cfg.supplies = {model::SupplyKind::LoadSensing};
    return cfg;
}

std::unique_ptr<experiment::ExperimentRunner> runnerAt(const experiment::RunnerConfig& cfg, double rest_m) {
    rig::SimulatedBackendConfig bc;
    bc.params = cfg.experiment.applyTo(cfg.params);
    bc.supply = cfg.supplies.front();
    bc.integrator = sim::defaultIntegratorConfig(sim::IntegratorKind::Rk4);
    bc.initialPosition_m = rest_m;
    std::vector<std::unique_ptr<rig::Backend>> b;
    b.push_back(std::make_unique<rig::SimulatedBackend>(bc));
    return std::make_unique<experiment::ExperimentRunner>(cfg, std::move(b));
}

// A guard that lets everything through but vetoes the writes of chosen ticks (as a rate limit
// would), the first veto latching nothing: a probe of what the runner records.
class VetoGuard final : public rig::TickGuard {
public:
    explicit VetoGuard(std::uint64_t from, std::uint64_t to) : from_(from), to_(to) {}
    void onStart(std::size_t, double) noexcept override { n_ = 0; }
    rig::GuardVerdict afterRead(std::size_t, double, rig::IoStatus, const model::Measurement&,
                                const rig::ReferenceOffset&, rig::ReferenceOffset& off) noexcept override {
        off = {};
        return rig::GuardVerdict::Proceed;
    }
    bool beforeWrite(std::size_t, double, const model::ActuatorCommands&) noexcept override {
        const std::uint64_t k = n_++;
        return k < from_ || k >= to_;
    }

private:
    std::uint64_t from_, to_, n_ = 0;
};

}  // namespace

class TestRunPhases : public QObject {
    Q_OBJECT
private slots:
    void approachBeforeTheExperimentClock() {
        // Resting at 300 mm, x_d(0) = 50 mm: a quintic move at <= 50 mm/s and <= 0.5 m/s^2
        // (safety.approach_*), settled for 0.3 s, with the experiment clock at -T..0; then the
        // harmonic from t = 0 as if it had started at rest at x_d(0).
        const auto cfg = harmonicLs();
        const double x0 = cfg.experiment.reference->evaluate(0.0).position_m;
        auto runner = runnerAt(cfg, 0.300);
        Log log;
        runner->addSink(&log);
        rig::SafetySupervisor sup(rig::SafetyLimits::defaults(cfg.experiment.applyTo(cfg.params)));
        runner->setTickGuard(&sup);
        runner->start();
        const double d = 0.300 - x0;
        const double move = std::max(1.875 * d / 0.05, std::sqrt(5.7735 * d / 0.5));
        QVERIFY(std::fabs(runner->approachDuration_s() - (std::ceil((move + 0.3) * 1000 - 1e-9) / 1000)) < 1e-12);
        QCOMPARE(runner->phase(), RunPhase::Approach);
        const std::uint64_t approachTicks = static_cast<std::uint64_t>(std::llround(runner->approachDuration_s() * 1e3));
        QCOMPARE(runner->totalTicks(), 15000 + approachTicks);
        experiment::TickStatus st = experiment::TickStatus::Running;
        for (std::uint64_t k = 0; st == experiment::TickStatus::Running; ++k) st = runner->tick(runner->tickTime(k));
        QCOMPARE(st, experiment::TickStatus::Finished);
        const auto res = runner->finish();
        QVERIFY2(!sup.tripped(), sup.tripInfo().describe().c_str());  // no following-error trip on the way
        QCOMPARE(log.s.size(), std::size_t(15000 + approachTicks));
        double vmax = 0.0, amax = 0.0, maxErr = 0.0;
        for (std::size_t i = 0; i < approachTicks; ++i) {
            const Sample& s = log.s[i];
            QVERIFY(s.flags & experiment::kSampleApproach);
            QVERIFY(s.t_s < 0.0);
            vmax = std::max(vmax, std::fabs(s.xdDot_m_s));
            if (i > 0) amax = std::max(amax, std::fabs(s.xdDot_m_s - log.s[i - 1].xdDot_m_s) / 1e-3);
            maxErr = std::max(maxErr, std::fabs(s.x_m - s.xd_m));
        }
        qInfo("approach %.3f s: peak reference speed %.1f mm/s, acceleration %.0f mm/s^2, max |e| %.2f mm",
              runner->approachDuration_s(), vmax * 1e3, amax * 1e3, maxErr * 1e3);
        QVERIFY(vmax <= 0.05 * (1 + 1e-6));
        QVERIFY(amax <= 0.5 * 1.01);  // finite differences of the exact quintic
        QVERIFY(std::fabs(log.s.front().xd_m - 0.300) < 1e-4);  // starts where it rests
        // The experiment starts at t = 0 at x_d(0), at rest, and is counted alone.
        const Sample& first = log.s[approachTicks];
        QCOMPARE(first.flags & experiment::kSampleNotExperiment, 0u);
        QVERIFY(std::fabs(first.t_s) < 1e-9);
        QVERIFY2(std::fabs(first.x_m - x0) < 1e-3, qPrintable(QString::number(first.x_m - x0)));
        QCOMPARE(res.ticks, std::uint64_t(15000));
        QCOMPARE(res.duration_s, 15.0);
        QCOMPARE(res.lanes.front().metrics.samples, std::uint64_t(15000));
        // Tracking as a run that started at x_d(0) (absmcTracksHarmonic: < 1 mm).
        QVERIFY2(res.lanes.front().metrics.maxAbsError_m < 1e-3,
                 qPrintable(QString::number(res.lanes.front().metrics.maxAbsError_m)));
    }

    void noApproachFromRest() {
        const auto cfg = harmonicLs();
        auto runner = runnerAt(cfg, cfg.experiment.reference->evaluate(0.0).position_m + 0.5e-3);
        runner->start();
        QCOMPARE(runner->approachDuration_s(), 0.0);
        QCOMPARE(runner->phase(), RunPhase::Experiment);
        QCOMPARE(runner->totalTicks(), std::uint64_t(15000));
    }

    void startRefusedOutsideTheSoftLimits() {
        const auto cfg = harmonicLs();
        auto runner = runnerAt(cfg, 0.398);  // soft limits: 5..395 mm of the 400 mm stroke
        rig::SafetySupervisor sup(rig::SafetyLimits::defaults(cfg.experiment.applyTo(cfg.params)));
        runner->setTickGuard(&sup);
        try {
            runner->start();
            QFAIL("started outside the soft limits");
        } catch (const std::runtime_error& e) {
            QVERIFY2(QString(e.what()).contains("position 398.0 mm is outside the soft limits [5.0, 395.0] mm"), e.what());
        }
    }

    void holdStopsTheExperimentClockOnItsPath() {
        // Pause at t = 2 s for 1 s: the experiment clock slows to a stop over the 100 ms ramp
        // (safety.hold_ramp), the reference stopping on its own path, stands still, and speeds
        // up again on resume. The actuator is held within 1 mm of it; the reference never jumps.
        const auto cfg = harmonicLs();
        auto runner = runnerAt(cfg, cfg.experiment.reference->evaluate(0.0).position_m);
        Log log;
        runner->addSink(&log);
        runner->start();
        std::uint64_t k = 0;
        for (; k < 2000; ++k) runner->tick(runner->tickTime(k));  // moving at t = 2 s
        runner->setHold(true);
        for (; k < 3000; ++k) runner->tick(runner->tickTime(k));  // 1 s held
        QCOMPARE(runner->phase(), RunPhase::Hold);
        const Sample held = log.s.back();
        // The ramp to a stop costs half its length of experiment time: t stops at 2.05 s.
        QVERIFY2(std::fabs(held.t_s - 2.05) < 2e-3, qPrintable(QString::number(held.t_s)));
        double maxDev = 0.0;
        for (std::size_t i = 2000; i < 3000; ++i) {
            const Sample& s = log.s[i];
            QVERIFY(s.flags & experiment::kSampleHold);
            maxDev = std::max(maxDev, std::fabs(s.x_m - s.xd_m));
            if (i >= 2101) {
                QCOMPARE(s.t_s, held.t_s);    // the experiment clock stands still
                QCOMPARE(s.xd_m, held.xd_m);  // and so does the reference
                QCOMPARE(s.xdDot_m_s, 0.0);
            }
        }
        qInfo("held 1 s at t = %.4f s: max |x - x_d| %.3f mm", held.t_s, maxDev * 1e3);
        QVERIFY2(maxDev < 1e-3, qPrintable(QString::number(maxDev)));
        runner->setHold(false);
        experiment::TickStatus st = experiment::TickStatus::Running;
        for (; st == experiment::TickStatus::Running; ++k) st = runner->tick(runner->tickTime(k));
        // No step in the reference anywhere (harmonic peak speed 188 mm/s: <= 0.19 mm a tick),
        // and its velocity changes by at most the ramp's share per tick.
        for (std::size_t i = 1; i < log.s.size(); ++i) {
            QVERIFY(std::fabs(log.s[i].xd_m - log.s[i - 1].xd_m) < 1.9e-4);
            QVERIFY(std::fabs(log.s[i].xdDot_m_s - log.s[i - 1].xdDot_m_s) < 0.2 * 0.01 + 0.005);
        }
        const auto res = runner->finish();
        // 15 s of experiment + the 1 s the experiment clock lost (half of each 100 ms ramp and
        // the 0.9 s it stood still in between).
        QVERIFY2(k >= 15999 && k <= 16001, qPrintable(QString::number(k)));
        QCOMPARE(res.duration_s, 15.0);
        const auto counted = res.lanes.front().metrics.samples;
        QVERIFY2(counted >= 14895 && counted <= 14905, qPrintable(QString::number(counted)));  // not the ramps
        QVERIFY(std::fabs(log.s.back().t_s - 14.999) < 1e-6);
    }

    void vetoedCommandsAreRecordedAsWritten() {
        // Ticks 500..509 vetoed: the sample shows the safe output that went out (0 V), flagged,
        // and the next tick's margin direction follows what was written, not the veto'd value.
        const auto cfg = harmonicLs();
        auto runner = runnerAt(cfg, cfg.experiment.reference->evaluate(0.0).position_m);
        Log log;
        runner->addSink(&log);
        VetoGuard guard(500, 510);
        runner->setTickGuard(&guard);
        runner->start();
        for (std::uint64_t k = 0; k < 600; ++k) runner->tick(runner->tickTime(k));
        for (std::size_t i = 490; i < 520; ++i) {
            const bool vetoed = i >= 500 && i < 510;
            QCOMPARE((log.s[i].flags & experiment::kSampleVetoed) != 0, vetoed);
            if (vetoed) {
                QCOMPARE(log.s[i].u_V, 0.0);
                QCOMPARE(log.s[i].urv_V, 0.0);
            } else {
                QVERIFY(log.s[i].u_V != 0.0);
            }
        }
        // The margin of tick 501 is taken for the command in force (0 V: chamber 1 side).
        QCOMPARE(log.s[501].margin_Pa, log.s[501].ps_Pa - log.s[501].p1_Pa);
    }

    // The following-error interlock (20 mm for 100 ms) never trips a simulated run of a
    // built-in experiment with any controller: it is for a rig that cannot follow.
    void noFollowingErrorTripInSimulation_data() {
        QTest::addColumn<QString>("id");
        QTest::addColumn<int>("controller");
        for (const auto& id : experiment::builtinExperimentIds()) {
            for (auto k : {control::ControllerKind::Absmc, control::ControllerKind::Smc, control::ControllerKind::Pid}) {
                QTest::newRow((id + "/" + control::controllerName(k)).c_str()) << QString::fromStdString(id) << int(k);
            }
        }
    }
    void noFollowingErrorTripInSimulation() {
        QFETCH(QString, id);
        QFETCH(int, controller);
        experiment::RunnerConfig cfg;
        cfg.experiment = experiment::makeBuiltinExperiment(id.toStdString());
        cfg.controller = static_cast<control::ControllerKind>(controller);
        cfg.supplies = {model::SupplyKind::LoadSensing};
        auto runner = runnerAt(cfg, cfg.experiment.reference->evaluate(0.0).position_m);
        session::BackendRequest bo;
        bo.url = session::BackendUrl::parse("sim");
        bo.params = cfg.experiment.applyTo(cfg.params);
        bo.supplies = cfg.supplies;
        rig::SafetySupervisor sup(session::safetyLimitsFor(bo));  // as the GUI runs a simulation
        runner->setTickGuard(&sup);
        runner->start();
        experiment::TickStatus st = experiment::TickStatus::Running;
        for (std::uint64_t k = 0; st == experiment::TickStatus::Running && !sup.tripped(); ++k) {
            st = runner->tick(runner->tickTime(k));
        }
        QVERIFY2(!sup.tripped(), sup.tripInfo().describe().c_str());
    }

    void liveHardwarePauseKeepsTheLoopRunning() {
        // A LiveRun in hardware mode (true clock, holdWhilePaused) on the simulated plant: the
        // loop ticks on while paused (fresh commands every period), the state is Paused, and
        // after resume the run completes with every tick accounted for.
        auto cfg = harmonicLs();
        cfg.experiment.duration_s = 1.5;
        auto runner = runnerAt(cfg, cfg.experiment.reference->evaluate(0.0).position_m);
        experiment::LiveRunConfig lc;
        lc.speed = 1.0;
        lc.holdWhilePaused = true;
        experiment::LiveRun live(std::move(runner), lc);
        live.start();
        QTRY_VERIFY_WITH_TIMEOUT(live.status().experimentTime_s > 0.3, 5000);
        live.pause();
        QTRY_COMPARE_WITH_TIMEOUT(live.state(), experiment::LiveState::Paused, 2000);
        QTRY_COMPARE_WITH_TIMEOUT(live.status().phase, RunPhase::Hold, 2000);
        const auto a = live.status();
        QTest::qWait(400);
        const auto b = live.status();
        QCOMPARE(b.phase, RunPhase::Hold);
        QVERIFY2(b.ticksDone > a.ticksDone + 100, qPrintable(QString("%1 %2").arg(a.ticksDone).arg(b.ticksDone)));
        QVERIFY(b.experimentTime_s - a.experimentTime_s < 0.051);  // it stops within the ramp
        live.step();                                        // ignored while holding
        live.resume();
        QVERIFY(live.waitEnded(10.0));
        live.join();
        const auto end = live.status();
        QCOMPARE(live.state(), experiment::LiveState::Finished);
        QCOMPARE(end.ticksDone + end.ticksSkipped, end.ticksExpected);
        QVERIFY(end.ticksExpected > 1500 + 300);  // the hold lengthened the run
        QVERIFY(live.result().ok);
        QVERIFY(std::fabs(live.result().duration_s - 1.5) < 0.01);
    }
};

QTEST_GUILESS_MAIN(TestRunPhases)
#include "tst_run_phases.moc"
