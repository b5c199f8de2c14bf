// Safe operation of a hardware run against ehss-virtual-rig on loopback: the approach from
// where the rig rests to x_d(0), a start refused outside the soft limits, pause holding the
// position with the loop and the heartbeat going on (no watchdog trip), a slow rig tripping as
// a loop overload with its reply time, a rig that cannot follow tripping on following
// error, and the rig's watchdog firing on a stalled client: the trip names the status word,
// its watchdog bit and what to do, and the re-arm it advises works. Child processes on free
// ports; every wait bounded.
#include <QtTest>

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "HardwareRunSupport.h"
#include "RigTestSupport.h"

using namespace ehss;
using namespace ehss::rigtest;
using rig::TripCause;

namespace {

// The valve command of the rig-stall test: a few tens of mm/s, so that 2 s of it stays within
// the stroke from mid-stroke.
constexpr double kStallValve_V = 1.5;

// Drains the run's ring into v until pred() or timeoutMs.
template <typename Pred>
bool collect(HardwareRun& hw, std::vector<experiment::Sample>& v, Pred pred, int timeoutMs) {
    experiment::Sample s;
    return waitFor(
        [&] {
            while (hw.live->samples().pop(s)) v.push_back(s);
            return pred();
        },
        timeoutMs);
}

// The supervisor in the tick path, with one stall of the loop thread on request: the client's
// heartbeat stops for stall_ms (a preempted or overloaded control loop) while the link stays up.
class StallingGuard final : public rig::TickGuard {
public:
    StallingGuard(rig::SafetySupervisor& sup, int stall_ms) : sup_(sup), stall_ms_(stall_ms) {}
    void stallOnce() { stall_.store(true); }
    bool stalled() const { return done_.load(); }

    void onStart(std::size_t lanes, double t_s) noexcept override { sup_.onStart(lanes, t_s); }
    rig::GuardVerdict afterRead(std::size_t lane, double t_s, rig::IoStatus st, const model::Measurement& y,
                                const rig::ReferenceOffset& nominal, rig::ReferenceOffset& off) noexcept override {
        if (stall_.exchange(false)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(stall_ms_));
            done_.store(true);
        }
        return sup_.afterRead(lane, t_s, st, y, nominal, off);
    }
    bool beforeWrite(std::size_t lane, double t_s, const model::ActuatorCommands& cmd) noexcept override {
        return sup_.beforeWrite(lane, t_s, cmd);
    }
    model::ActuatorCommands safeOutput() const noexcept override { return sup_.safeOutput(); }
    std::string checkStart(std::size_t lane, const model::Measurement& y) const override { return sup_.checkStart(lane, y); }
    void onTick(double experimentTime_s, bool approach) noexcept override { sup_.onTick(experimentTime_s, approach); }
    void onLoopLoad(double t_s, std::uint64_t skipped, std::uint64_t scheduled, double window_s,
                    const rig::RecentReplies& replies, double period_s) noexcept override {
        sup_.onLoopLoad(t_s, skipped, scheduled, window_s, replies, period_s);
    }
    void onBackendError(std::size_t lane, const char* text) noexcept override { sup_.onBackendError(lane, text); }

private:
    rig::SafetySupervisor& sup_;
    const int stall_ms_;
    std::atomic<bool> stall_{false}, done_{false};
};

}  // namespace

class TestRigSafety : public QObject {
    Q_OBJECT
private slots:
    void approachFromWhereTheRigRests() {
        // After a stop the rig rests at 300 mm; the harmonic starts at x_d(0) = 50 mm. The run
        // first moves there (<= 50 mm/s), then starts the experiment clock: no slam, no trip.
        auto rigProc = startRig({"--supply", "load_sensing", "--initial-position-mm", "300"});
        auto cfg = harmonic(3.0);
        HardwareRun hw(rigProc.url(), cfg);
        const double approach = hw.live->runner().approachDuration_s();
        QVERIFY2(approach > 5.0 && approach < 12.0, qPrintable(QString::number(approach)));
        std::vector<experiment::Sample> v;
        v.reserve(20000);
        // A trip ends the experiment but not the loop (it holds the safe output): stop waiting
        // at either, and name the trip.
        QVERIFY(collect(hw, v, [&] { return hw.live->isEnded() || hw.supervisor.tripped(); }, 30000));
        collect(hw, v, [] { return true; }, 0);
        QVERIFY2(!hw.supervisor.tripped(), hw.supervisor.tripInfo().describe().c_str());
        QVERIFY2(hw.live->result().ok, hw.live->result().error.c_str());
        const double x0 = cfg.experiment.reference->evaluate(0.0).position_m;
        double maxSpeed = 0.0, maxU = 0.0;
        std::size_t approachSamples = 0;
        const experiment::Sample* first = nullptr;
        for (const auto& s : v) {
            if (s.flags & experiment::kSampleApproach) {
                QVERIFY(s.t_s < 0.0);
                QVERIFY(!first);  // the approach comes first
                ++approachSamples;
                maxSpeed = std::max(maxSpeed, std::fabs(s.v_m_s));
                maxU = std::max(maxU, std::fabs(s.u_V));
            } else if (!first) {
                first = &s;
            }
        }
        QVERIFY(first);
        qInfo("approach %.2f s (%zu samples): peak speed %.1f mm/s, peak |u| %.2f V; at t = %.3f s x = %.2f mm "
              "(x_d(0) = %.1f mm); experiment max |e| %.2f mm",
              approach, approachSamples, maxSpeed * 1e3, maxU, first->t_s, first->x_m * 1e3, x0 * 1e3,
              hw.live->result().lanes.front().metrics.maxAbsError_m * 1e3);
        QVERIFY(approachSamples > 4000);
        // The reference peaks at 50 mm/s; the cylinder follows it within a few mm/s (16-bit
        // velocity quantisation and the fieldbus cycle), and the valve never saturates.
        QVERIFY2(maxSpeed < 0.065, qPrintable(QString::number(maxSpeed)));
        QVERIFY2(maxU < 9.9, qPrintable(QString::number(maxU)));
        QVERIFY2(std::fabs(first->x_m - x0) < 2e-3, qPrintable(QString::number(first->x_m - x0)));
        QVERIFY(first->t_s < 0.01);
        // Only the experiment is in its metrics: 3 s, not the approach.
        QVERIFY(std::fabs(hw.live->result().duration_s - 3.0) < 0.01);
        QVERIFY2(hw.live->result().lanes.front().metrics.maxAbsError_m < 5e-3,
                 qPrintable(QString::number(hw.live->result().lanes.front().metrics.maxAbsError_m)));
    }

    void startRefusedOutsideTheSoftLimits() {
        auto rigProc = startRig({"--initial-position-mm", "399"});
        try {
            HardwareRun hw(rigProc.url(), harmonic(3.0));
            QFAIL("a run started at 399 mm, outside the soft limits");
        } catch (const std::runtime_error& e) {
            QVERIFY2(QString(e.what()).contains("outside the soft limits"), e.what());
        }
        Monitor mon(rigProc.port());
        QVERIFY(!(mon.readHolding(rig::RegisterMap::defaultMap()[rig::SignalId::Status].address) & rig::kStatusEnabled));
    }

    void pauseHoldsThePosition() {
        // Pause for 1 s mid-run: the loop keeps writing (heartbeat, fresh commands) with the
        // reference frozen, the rig's 100 ms watchdog never fires, the position stays within
        // 1 mm, and the run resumes and ends normally.
        auto rigProc = startRig({"--supply", "load_sensing", "--watchdog-ms", "100"});
        HardwareRun hw(rigProc.url(), harmonic(4.0));
        Monitor mon(rigProc.port());
        const int statusReg = rig::RegisterMap::defaultMap()[rig::SignalId::Status].address;
        std::vector<experiment::Sample> v;
        v.reserve(20000);
        QVERIFY(collect(hw, v, [&] { return !v.empty() && v.back().t_s > 1.5; }, 10000));
        hw.live->pause();
        QVERIFY(collect(hw, v, [&] { return !v.empty() && (v.back().flags & experiment::kSampleHold); }, 2000));
        const std::size_t holdStart = v.size() - 1;
        const auto before = hw.live->status();
        int watchdog = 0;
        for (int i = 0; i < 10; ++i) {  // 1 s, looking at the rig's status word
            QThread::msleep(100);
            watchdog |= mon.readHolding(statusReg) & rig::kStatusWatchdog;
        }
        collect(hw, v, [] { return true; }, 0);
        const auto during = hw.live->status();
        QCOMPARE(during.state, experiment::LiveState::Paused);
        hw.live->resume();
        QVERIFY(collect(hw, v, [&] { return hw.live->isEnded() || hw.supervisor.tripped(); }, 15000));
        QVERIFY2(!hw.supervisor.tripped(), hw.supervisor.tripInfo().describe().c_str());
        collect(hw, v, [] { return true; }, 0);
        // The reference slows to a stop on its path within the 100 ms ramp (safety.hold_ramp)
        // and stands still; the actuator is held within 1 mm of it (and tracks it on the ramps
        // as in the experiment).
        double maxDev = 0.0, rampDev = 0.0;
        std::size_t still = 0, held = 0;
        const experiment::Sample* stop = nullptr;
        for (std::size_t i = holdStart; i < v.size() && (v[i].flags & experiment::kSampleHold); ++i, ++held) {
            const double dev = std::fabs(v[i].x_m - v[i].xd_m);
            if (v[i].xdDot_m_s != 0.0) {
                rampDev = std::max(rampDev, dev);
                continue;
            }
            if (!stop) stop = &v[i];
            QCOMPARE(v[i].xd_m, stop->xd_m);
            maxDev = std::max(maxDev, dev);
            ++still;
        }
        qInfo("paused 1 s: %llu loop ticks, %zu held samples (%zu standing still), max |x - x_d| %.3f mm still, "
              "%.3f mm on the ramps, watchdog %s",
              static_cast<unsigned long long>(during.ticksDone - before.ticksDone), held, still, maxDev * 1e3,
              rampDev * 1e3, watchdog ? "fired" : "quiet");
        QVERIFY(still > 500);
        QVERIFY2(rampDev < 3e-3, qPrintable(QString::number(rampDev)));
        QVERIFY(during.ticksDone - before.ticksDone > 500);  // the loop went on (1 kHz, some skipped)
        QCOMPARE(watchdog, 0);
        QVERIFY2(maxDev < 1e-3, qPrintable(QString::number(maxDev)));
        QVERIFY2(!hw.supervisor.tripped(), hw.supervisor.tripInfo().describe().c_str());
        QVERIFY2(hw.live->result().ok, hw.live->result().error.c_str());
        QVERIFY(std::fabs(hw.live->result().duration_s - 4.0) < 0.01);  // the pause is not the experiment's
    }

    void slowRigTripsAsOverload_data() {
        QTest::addColumn<int>("latency_ms");
        QTest::newRow("2 ms") << 2;
        QTest::newRow("5 ms") << 5;
        QTest::newRow("15 ms") << 15;
    }
    void slowRigTripsAsOverload() {
        // Replies later than the 1 ms period but within the 20 ms reply timeout: no
        // transaction fails, but the loop cannot keep 1 kHz. It must trip as an overload that
        // names the rig's reply time, not run on at a fraction of the rate with the valve
        // oscillating (35.6 mm error, 9,823 of 15,000 ticks skipped at 5 ms, exit 0).
        QFETCH(int, latency_ms);
        auto rigProc = startRig({"--supply", "load_sensing", "--inject-latency-ms", QString::number(latency_ms)});
        HardwareRun hw(rigProc.url(), harmonic(15.0));
        std::vector<experiment::Sample> v;
        v.reserve(20000);
        QVERIFY(collect(hw, v, [&] { return hw.supervisor.tripped(); }, 8000));
        const rig::TripInfo trip = hw.supervisor.tripInfo();
        const std::string text = trip.describe();
        qInfo("%d ms: %s; %zu samples before", latency_ms, text.c_str(), v.size());
        QCOMPARE(trip.cause, TripCause::Overload);
        QVERIFY(trip.value > 0.25);
        QVERIFY2(trip.replyTime_s >= latency_ms * 1e-3, qPrintable(QString::number(trip.replyTime_s)));
        QCOMPARE(trip.period_s, 1e-3);
        QVERIFY2(text.find("reply time") != std::string::npos && text.find("1.00 ms control period") != std::string::npos,
                 text.c_str());
        QVERIFY(trip.experimentTime_s < 2.5);  // within about a window of the start
        // Each tick costs one slow transaction, not three (no re-read of a slow reply).
        QVERIFY2(hw.modbus->stats().sampleRereads * 10 < hw.modbus->stats().transactions,
                 qPrintable(QString::number(hw.modbus->stats().sampleRereads)));
        hw.live->stop();
        QVERIFY(hw.live->waitEnded(5.0));
    }

    void rigSlowedMidRunIsNamedWithItsRecentReplies() {
        // Issue 20 item 14: a rig that slows to 5 ms per reply after 1.5 s of fast ones was
        // blamed on "the loop itself is late (machine load)" with the run-wide median (0.10 ms).
        // The trip names the recent replies (about the injected latency, the last 100 exchanges).
        auto rigProc = startRig({"--supply", "load_sensing"});
        HardwareRun hw(rigProc.url(), harmonic(15.0));
        Monitor mon(rigProc.port());
        std::vector<experiment::Sample> v;
        v.reserve(40000);
        QVERIFY(collect(hw, v, [&] { return hw.live->status().ticksDone > 1500 || hw.supervisor.tripped(); }, 10000));
        QVERIFY2(!hw.supervisor.tripped(), hw.supervisor.tripInfo().describe().c_str());
        QVERIFY(mon.writeHolding(rig::RegisterMap::defaultMap()[rig::SignalId::FaultLatency].address, 5));
        QVERIFY(collect(hw, v, [&] { return hw.supervisor.tripped(); }, 10000));
        const rig::TripInfo trip = hw.supervisor.tripInfo();
        const std::string text = trip.describe();
        qInfo("%s", text.c_str());
        QCOMPARE(trip.cause, TripCause::Overload);
        QVERIFY2(trip.replyTime_s >= 4.5e-3, qPrintable(QString::number(trip.replyTime_s)));  // 5 ms injected
        QVERIFY(trip.replyMax_s >= trip.replyTime_s);
        QCOMPARE(trip.replyCount, rig::LinkStats::kRecentRoundTrips);
        QVERIFY2(text.find("(median of the last 100 exchanges, longest ") != std::string::npos &&
                     text.find("the loop itself is late") == std::string::npos,
                 text.c_str());
        QVERIFY(mon.writeHolding(rig::RegisterMap::defaultMap()[rig::SignalId::FaultLatency].address, 0));
        hw.live->stop();
        QVERIFY(hw.live->waitEnded(5.0));
    }

    void watchdogCutsInWhenTheRigItselfStalls() {
        // Issue 20 item 13: after a stall of the rig's own process (here 2 s stopped) the rig
        // replayed the whole gap with the last valve command before it looked at its watchdog
        // (the rod ran to its end stop). Its 100 ms watchdog cuts in 100 ms into the gap: the
        // rod moves about 0.1 s worth at the commanded speed, then stops.
        auto rigProc = startRig({"--supply", "load_sensing", "--watchdog-ms", "100", "--initial-position-mm", "200",
                                 "--noise-lsb", "0"});
        rig::ModbusBackendConfig c;
        c.port = rigProc.port();
        c.replyTimeout_s = 0.5;  // no timing checked here: slack for a busy machine
        rig::ModbusBackend b(c);
        b.activate();
        model::Measurement y;
        QElapsedTimer clock;
        clock.start();
        double x0 = 0.0, t0 = 0.0, x1 = 0.0, t1 = 0.0;
        while (clock.elapsed() < 600) {  // the valve open at a constant command, heartbeat going
            QCOMPARE(b.write({kStallValve_V, 4.0, true}), rig::IoStatus::Ok);
            QCOMPARE(b.read(0.0, y), rig::IoStatus::Ok);
            if (x0 == 0.0 && clock.elapsed() >= 300) {
                x0 = y.position_m;
                t0 = static_cast<double>(clock.nsecsElapsed()) * 1e-9;
            }
            x1 = y.position_m;
            t1 = static_cast<double>(clock.nsecsElapsed()) * 1e-9;
            QThread::msleep(1);
        }
        const double speed = (x1 - x0) / (t1 - t0);  // over the last 0.3 s, steady
        const pid_t pid = static_cast<pid_t>(rigProc.process().processId());
        QCOMPARE(::kill(pid, SIGSTOP), 0);
        QThread::msleep(2000);
        QCOMPARE(::kill(pid, SIGCONT), 0);
        QThread::msleep(300);
        const rig::IoStatus st = b.read(0.0, y);
        const double moved = y.position_m - x1;
        qInfo("speed %.1f mm/s before the stall; moved %.2f mm over the 2 s stall (%.2f mm at the speed for 0.1 s); "
              "read %s, status 0x%04x",
              speed * 1e3, moved * 1e3, speed * 0.1 * 1e3, rig::statusText(st), y.deviceStatus);
        QVERIFY(waitFor([&] { return rigProc.output().contains("watchdog: heartbeat unchanged"); }, 2000));
        QVERIFY2(std::fabs(speed) > 0.01, qPrintable(QString::number(speed)));  // the valve moved the rod
        QCOMPARE(st, rig::IoStatus::DeviceFault);
        QVERIFY(y.deviceStatus & rig::kStatusWatchdog);
        // 0.1 s at the speed, 0.4 s of slack (a late last heartbeat, a freeze of this machine);
        // the gap replayed would be 2 s worth (or the end stop, 200 mm away).
        QVERIFY2(std::fabs(moved) < 0.5 * std::fabs(speed), qPrintable(QString::number(moved)));
    }

    void leakyRigTripsOnFollowingError() {
        // Internal leakage 15 times the default: the cylinder cannot follow the harmonic (268 mm
        // max error before the interlock existed, exit 0). Trips within 20 mm for 100 ms.
        auto rigProc = startRig({"--supply", "load_sensing", "--set", "plant.leakage_internal=4.5e-10"});
        HardwareRun hw(rigProc.url(), harmonic(15.0));
        std::vector<experiment::Sample> v;
        v.reserve(20000);
        QVERIFY(collect(hw, v, [&] { return hw.supervisor.tripped(); }, 15000));
        const rig::TripInfo trip = hw.supervisor.tripInfo();
        qInfo("%s", trip.describe().c_str());
        QCOMPARE(trip.cause, TripCause::FollowingError);
        QVERIFY(trip.value > 0.02 && trip.value < 0.05);
        double maxErr = 0.0;
        for (const auto& s : v) {
            if (!(s.flags & (experiment::kSampleNotExperiment | experiment::kSampleTripped))) {
                maxErr = std::max(maxErr, std::fabs(s.x_m - s.xd_m));
            }
        }
        QVERIFY2(maxErr < 0.05, qPrintable(QString::number(maxErr)));
        hw.live->stop();
        QVERIFY(hw.live->waitEnded(5.0));
    }

    void watchdogTripNamesTheStatusWordAndTheRemedy() {
        // The client's loop stalls for 200 ms; the rig's 50 ms watchdog puts it in its safe
        // state and raises its watchdog bit. The client then trips on a device fault whose text
        // names the status register, its raw value, the bit by the map's name and what the
        // operator can do, not "device fault (device fault) ... lane 0". 200 ms of skipped
        // ticks stay below the overload limit (25 % of a 1 s window); the rig's wake-ups may be
        // 50 ms late, so it fires within 100 ms of the stall's start.
        auto rigProc = startRig({"--supply", "load_sensing", "--watchdog-ms", "50"});
        std::unique_ptr<StallingGuard> guard;  // outlives the run
        HardwareRun hw(rigProc.url(), harmonic(15.0), hardwareLoop(), [&](rig::SafetySupervisor& sup) {
            guard = std::make_unique<StallingGuard>(sup, 200);
            return guard.get();
        });
        std::vector<experiment::Sample> v;
        v.reserve(40000);
        QVERIFY(collect(hw, v, [&] { return hw.live->status().ticksDone > 1000; }, 10000));
        QVERIFY2(!hw.supervisor.tripped(), hw.supervisor.tripInfo().describe().c_str());
        guard->stallOnce();
        QVERIFY(collect(hw, v, [&] { return hw.supervisor.tripped(); }, 5000));
        QVERIFY(guard->stalled());
        const rig::TripInfo trip = hw.supervisor.tripInfo();
        const std::string text = trip.describe();
        qInfo("%s", text.c_str());
        QVERIFY(waitFor([&] { return rigProc.output().contains("watchdog: heartbeat unchanged"); }, 2000));
        QCOMPARE(trip.cause, TripCause::DeviceFault);
        QCOMPARE(trip.value, double(rig::kStatusWatchdog));  // the rig drops "enabled" in its safe state
        for (const std::string must :
             {"device fault: status word (holding register 5) = 0x0002: bit 1 watchdog: heartbeat not changing at t = ",
              "What to do: ", "control loop keeps its period", "watchdog time (ehss-virtual-rig --watchdog-ms",
              "then re-arm"}) {
            QVERIFY2(text.find(must) != std::string::npos, qPrintable(QString::fromStdString(text + "\nlacks: " + must)));
        }
        QVERIFY2(text.find("lane") == std::string::npos && text.find("(device fault)") == std::string::npos, text.c_str());
        // The advice holds: the trip's safe output dropped the enable, which clears the rig's
        // watchdog, so the re-arm takes effect at the next clean reading.
        hw.supervisor.requestReset();
        QVERIFY(collect(hw, v, [&] { return hw.supervisor.rearmCount() == 1; }, 5000));
        QVERIFY(!hw.supervisor.tripped());
        QVERIFY(waitFor([&] { return rigProc.output().contains("watchdog: cleared"); }, 2000));
        hw.live->stop();
        QVERIFY(hw.live->waitEnded(5.0));
    }
};

QTEST_GUILESS_MAIN(TestRigSafety)
#include "tst_rig_safety.moc"
