// The paced live loop: every tick accounted (done + skipped = expected) at several speeds,
// pause / step / resume, stop, speed validation and the lateness statistics. No timing
// assertions: pacing quality is measured by the GUI benchmark, not asserted here.
#include <QtTest>

#include <chrono>
#include <cmath>
#include <thread>
#include <memory>
#include <vector>

#include "experiment/LiveRun.h"
#include "rig/SimulatedBackend.h"

using namespace ehss;
using experiment::LiveRun;
using experiment::LiveRunConfig;
using experiment::LiveState;

namespace {

std::unique_ptr<experiment::ExperimentRunner> makeRunner(double duration_s) {
    experiment::RunnerConfig cfg;
    cfg.experiment = experiment::makeBuiltinExperiment("harmonic");
    cfg.experiment.duration_s = duration_s;
    const model::ParameterSet params = cfg.experiment.applyTo(cfg.params);
    std::vector<std::unique_ptr<rig::Backend>> backends;
    for (const auto supply : cfg.supplies) {
        rig::SimulatedBackendConfig bc;
        bc.params = params;
        bc.supply = supply;
        bc.integrator.kind = sim::IntegratorKind::Rk4;
        bc.integrator.rk4Substeps = 5;
        bc.initialPosition_m = cfg.experiment.reference->evaluate(0.0).position_m;
        backends.push_back(std::make_unique<rig::SimulatedBackend>(bc));
    }
    return std::make_unique<experiment::ExperimentRunner>(cfg, std::move(backends));
}

// Drains the ring and checks the sample times never go backwards per lane.
struct Drain {
    std::uint64_t count = 0;
    bool monotone = true;
    double last[3] = {-1.0, -1.0, -1.0};
    void from(experiment::SampleRing& ring) {
        experiment::Sample s;
        while (ring.pop(s)) {
            ++count;
            if (s.lane >= 0 && s.lane < 3) {
                monotone = monotone && s.t_s > last[s.lane];
                last[s.lane] = s.t_s;
            }
        }
    }
};

}  // namespace

class TestLiveRun : public QObject {
    Q_OBJECT
private slots:
    void allTicksAccounted_data() {
        QTest::addColumn<double>("speed");
        QTest::addColumn<double>("duration");
        QTest::newRow("paced-10x") << 10.0 << 2.0;
        QTest::newRow("paced-5x") << 5.0 << 1.0;
        QTest::newRow("as-fast-as-possible") << experiment::kAsFastAsPossible << 2.0;
    }
    void allTicksAccounted() {
        QFETCH(double, speed);
        QFETCH(double, duration);
        LiveRunConfig cfg;
        cfg.speed = speed;
        LiveRun live(makeRunner(duration), cfg);
        live.start();
        Drain drain;
        // Bounded: 10x the nominal wall time plus 20 s for a loaded machine.
        const auto deadline = std::chrono::steady_clock::now() +
                              std::chrono::duration<double>(20.0 + (speed > 0 ? 10 * duration / speed : 0));
        while (!live.isEnded() && std::chrono::steady_clock::now() < deadline) {
            drain.from(live.samples());
            QTest::qWait(5);
        }
        QVERIFY(live.waitEnded(1.0));
        drain.from(live.samples());
        const auto st = live.status();
        QCOMPARE(st.state, LiveState::Finished);
        QCOMPARE(st.ticksExpected, std::uint64_t{static_cast<std::uint64_t>(std::llround(duration / 1e-3))});
        QCOMPARE(st.ticksDone + st.ticksSkipped, st.ticksExpected);
        if (speed == experiment::kAsFastAsPossible) QCOMPARE(st.ticksSkipped, std::uint64_t{0});
        QVERIFY(st.ticksDone > 0);
        // Every tick pushed one sample per lane; none dropped (the ring holds the whole run).
        QCOMPARE(st.samplesDropped, std::uint64_t{0});
        QCOMPARE(st.samplesPushed, 3 * st.ticksDone);
        QCOMPARE(drain.count, st.samplesPushed);
        QVERIFY(drain.monotone);
        QCOMPARE(live.result().ticks, st.ticksDone);
        QVERIFY(live.result().ok);
        // Last tick inside the run: the paced clock never hands out a time past the end.
        QVERIFY(st.simTime_s < duration);
        if (speed > 0) {
            QVERIFY(st.lateness.count > 0);
            QVERIFY(st.lateness.p50_s <= st.lateness.p99_s);
            QVERIFY(st.lateness.p99_s <= st.lateness.p999_s);
            QVERIFY(st.lateness.p999_s <= st.lateness.max_s);
        }
    }

    // A simulated backend keeps its own clock: at 10x on a loaded 2-vCPU machine some
    // wake-ups are late, yet no tick is skipped and the result equals the batch run exactly.
    void nominalTicksEqualBatchRun() {
        LiveRunConfig cfg;
        cfg.speed = 10.0;
        cfg.nominalTicks = true;
        LiveRun live(makeRunner(2.0), cfg);
        live.start();
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
        Drain drain;
        while (!live.isEnded() && std::chrono::steady_clock::now() < deadline) {
            drain.from(live.samples());
            QTest::qWait(5);
        }
        QVERIFY(live.waitEnded(1.0));
        const auto st = live.status();
        QCOMPARE(st.ticksSkipped, std::uint64_t{0});
        QCOMPARE(st.ticksDone, std::uint64_t{2000});
        auto batch = makeRunner(2.0);
        batch->start();
        for (std::uint64_t k = 0; batch->tick(batch->tickTime(k)) == experiment::TickStatus::Running; ++k) {
        }
        const auto ref = batch->finish();
        QCOMPARE(live.result().lanes.size(), ref.lanes.size());
        for (std::size_t i = 0; i < ref.lanes.size(); ++i) {
            QCOMPARE(live.result().lanes[i].energy_J, ref.lanes[i].energy_J);
            QCOMPARE(live.result().lanes[i].metrics.maxAbsError_m, ref.lanes[i].metrics.maxAbsError_m);
        }
    }

    // step() while running pauses at once and queues nothing: before, the step was saved up
    // and run at the next pause (a breakpoint at 0.2 s and five steps ended at 205 ticks),
    // and a step while running did not stop the run at all.
    void pauseStepResumeStop_data() {
        QTest::addColumn<bool>("pauseByStep");
        QTest::newRow("pause()") << false;
        QTest::newRow("step() while running") << true;
    }
    void pauseStepResumeStop() {
        QFETCH(bool, pauseByStep);
        LiveRunConfig cfg;
        cfg.speed = 1.0;
        LiveRun live(makeRunner(30.0), cfg);
        live.start();
        QTRY_VERIFY(live.status().ticksDone > 10);
        if (pauseByStep) live.step();
        else live.pause();
        QTRY_COMPARE(live.state(), LiveState::Paused);
        const std::uint64_t atPause = live.status().ticksDone;
        QTest::qWait(50);
        QCOMPARE(live.status().ticksDone, atPause);  // no tick while paused
        live.step();
        QTRY_COMPARE(live.status().ticksDone, atPause + 1);
        live.step();
        live.step();
        QTRY_COMPARE(live.status().ticksDone, atPause + 3);
        QTest::qWait(50);
        QCOMPARE(live.status().ticksDone, atPause + 3);  // exactly one tick a step
        QCOMPARE(live.state(), LiveState::Paused);
        live.resume();
        QTRY_COMPARE(live.state(), LiveState::Running);
        QTRY_VERIFY(live.status().ticksDone > atPause + 20);
        live.stop();
        QVERIFY(live.waitEnded(5.0));
        const auto st = live.status();
        QCOMPARE(st.state, LiveState::Stopped);
        QCOMPARE(live.result().ticks, st.ticksDone);
        QVERIFY(st.ticksDone + st.ticksSkipped < st.ticksExpected);
    }

    void pauseAtBreakpointIsExact_data() {
        QTest::addColumn<double>("speed");
        QTest::newRow("as-fast-as-possible") << experiment::kAsFastAsPossible;
        QTest::newRow("paced-10x") << 10.0;
    }
    void pauseAtBreakpointIsExact() {
        QFETCH(double, speed);
        LiveRunConfig cfg;
        cfg.speed = speed;
        LiveRun live(makeRunner(2.0), cfg);
        live.pauseAt(0.5);
        live.start();
        QTRY_COMPARE_WITH_TIMEOUT(live.state(), LiveState::Paused, 20000);
        const auto st = live.status();
        // Every tick before t = 0.5 s is done or skipped, none after.
        QCOMPARE(st.ticksDone + st.ticksSkipped, std::uint64_t{500});
        QVERIFY(st.simTime_s < 0.5);
        live.resume();
        QVERIFY(live.waitEnded(30.0));
        QCOMPARE(live.status().ticksDone + live.status().ticksSkipped, std::uint64_t{2000});
    }

    void breakpointThenStepsIsExact() {
        LiveRunConfig cfg;
        cfg.speed = experiment::kAsFastAsPossible;
        LiveRun live(makeRunner(2.0), cfg);
        live.pauseAt(0.2);
        live.start();
        QTRY_COMPARE_WITH_TIMEOUT(live.state(), LiveState::Paused, 20000);
        QCOMPARE(live.status().ticksDone, std::uint64_t{200});
        for (int i = 0; i < 5; ++i) live.step();
        QTRY_COMPARE(live.status().ticksDone, std::uint64_t{205});
        QCOMPARE(live.status().simTime_s, 0.204);  // the last step ran at 204 Ts
        live.pauseAt(0.3);
        live.resume();
        QTRY_COMPARE_WITH_TIMEOUT(live.status().ticksDone, std::uint64_t{300}, 20000);
        QTest::qWait(50);
        QCOMPARE(live.state(), LiveState::Paused);
        QCOMPARE(live.status().ticksDone, std::uint64_t{300});
        live.resume();
        QVERIFY(live.waitEnded(30.0));
        QCOMPARE(live.status().ticksDone, std::uint64_t{2000});
    }

    void stopWhilePausedAndAtSlowSpeed_data() {
        QTest::addColumn<bool>("paused");
        QTest::newRow("running-0.1x") << false;
        QTest::newRow("paused-0.1x") << true;
    }
    void stopWhilePausedAndAtSlowSpeed() {
        QFETCH(bool, paused);
        LiveRunConfig cfg;
        cfg.speed = 0.1;
        LiveRun live(makeRunner(10.0), cfg);
        live.start();
        QTRY_VERIFY(live.status().ticksDone > 0);
        if (paused) {
            live.pause();
            QTRY_COMPARE(live.state(), LiveState::Paused);
        }
        live.stop();
        QVERIFY(live.waitEnded(5.0));
        QCOMPARE(live.state(), LiveState::Stopped);
    }

    void speedChangeKeepsAccounting() {
        LiveRunConfig cfg;
        cfg.speed = 10.0;
        LiveRun live(makeRunner(20.0), cfg);
        live.start();
        // Done or skipped: a slow (sanitizer) build skips most ticks at 10x.
        QTRY_VERIFY(live.status().ticksDone + live.status().ticksSkipped > 100);
        live.setSpeed(experiment::kAsFastAsPossible);
        QVERIFY(live.waitEnded(120.0));
        const auto st = live.status();
        QCOMPARE(st.state, LiveState::Finished);
        QCOMPARE(st.ticksDone + st.ticksSkipped, st.ticksExpected);
    }

    // A paced run whose loop stalls (a sink that blocks 30 ms once, as a loaded machine does)
    // skips the deadlines it missed, yet runs to the end of its experiment: it is complete, as
    // its state (Finished) says, and its skipped ticks are counted.
    void skippedTicksStillComplete() {
        struct Stall : experiment::SampleSink {
            bool done = false;
            void onSample(const experiment::Sample& s) noexcept override {
                if (!done && s.tick == 200) {
                    done = true;
                    std::this_thread::sleep_for(std::chrono::milliseconds(30));
                }
            }
        } stall;
        auto runner = makeRunner(0.5);
        runner->addSink(&stall);
        LiveRunConfig cfg;
        cfg.speed = 1.0;
        LiveRun live(std::move(runner), cfg);
        live.start();
        QVERIFY(live.waitEnded(30.0));
        const auto st = live.status();
        QCOMPARE(st.state, LiveState::Finished);
        QVERIFY2(st.ticksSkipped >= 10, qPrintable(QString::number(st.ticksSkipped)));
        QCOMPARE(st.ticksDone + st.ticksSkipped, st.ticksExpected);
        QVERIFY(live.result().ok);
        QVERIFY(live.result().complete);
        QVERIFY(live.result().ticks < st.ticksExpected);
    }

    void badSpeedRefused_data() {
        QTest::addColumn<double>("speed");
        QTest::newRow("too-slow") << 0.05;
        QTest::newRow("too-fast") << 20.0;
        QTest::newRow("negative") << -1.0;
        QTest::newRow("nan") << std::nan("");
    }
    void badSpeedRefused() {
        QFETCH(double, speed);
        LiveRunConfig cfg;
        cfg.speed = 1.0;
        LiveRun live(makeRunner(1.0), cfg);
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, live.setSpeed(speed));
        cfg.speed = speed;
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, LiveRun(makeRunner(1.0), cfg));
    }

    void realtimeRequestsReported() {
        LiveRunConfig cfg;
        cfg.speed = 10.0;
        cfg.realtimePriority = true;
        cfg.lockMemory = false;  // mlockall(MCL_FUTURE) would pin the test process
        LiveRun live(makeRunner(0.2), cfg);
        live.start();
        QVERIFY(live.waitEnded(20.0));
        const auto st = live.status();
        QVERIFY(st.fifoRequested);
        // Either granted, or refused with the errno the OS gave.
        QVERIFY(st.fifoGranted != (st.fifoErrno != 0));
        QVERIFY(!st.mlockRequested);
    }

    void histogramPercentiles() {
        rig::DurationHistogram h;  // the one histogram: LiveRun lateness and Modbus round trips
        for (int i = 0; i < 1000; ++i) h.record(i < 990 ? 10000 : 5000000);  // 10 us, 5 ms
        const auto st = h.stats();
        QCOMPARE(st.count, std::uint64_t{1000});
        // Bin upper edges: 1 us bins below 1 ms, 100 us bins above.
        QCOMPARE(st.p50_s, 11e-6);
        QCOMPARE(st.p99_s, 11e-6);
        QCOMPARE(st.p999_s, st.max_s);  // the 5.1 ms bin edge is clamped to the exact max
        QCOMPARE(st.max_s, 5e-3);
        // Exact mean: (990 * 10 us + 10 * 5 ms) / 1000 = 59.9 us (rounding of the sum only).
        QVERIFY(std::abs(st.mean_s - 59.9e-6) < 1e-12);
        h.record(-5);  // a clock step backwards counts as 0, never as a huge duration
        QCOMPARE(h.stats().count, std::uint64_t{1001});
        QCOMPARE(h.stats().max_s, 5e-3);
        h.reset();
        QCOMPARE(h.stats().count, std::uint64_t{0});
        QCOMPARE(h.stats().p99_s, 0.0);
    }
};

QTEST_GUILESS_MAIN(TestLiveRun)
#include "tst_live_run.moc"
