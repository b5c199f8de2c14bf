// The safety supervisor: every interlock trips and latches with its cause, transient comm
// failures are held over, the reset needs a clean reading, and re-arming blends from the
// measured position (no jump) - on a scripted reading sequence and inside the runner with the
// simulated plant.
#include <QtTest>

#include <cmath>
#include <limits>

#include "experiment/ExperimentRunner.h"
#include "rig/SafetySupervisor.h"
#include "rig/SimulatedBackend.h"

using namespace ehss;
using rig::GuardVerdict;
using rig::IoStatus;
using rig::TripCause;

namespace {

model::Measurement rest(double k = 0.0) {
    // A plausible reading; k adds LSB-size noise so the frozen detector stays quiet.
    model::Measurement y;
    y.position_m = 0.1 + 1e-6 * k;
    y.velocity_m_s = 0.0;
    y.p1_Pa = 20e5 + k;
    y.p2_Pa = 10e5;
    y.ps_Pa = 30e5;
    return y;
}

rig::SafetyLimits limits() {
    rig::SafetyLimits l = rig::SafetyLimits::defaults(model::ParameterSet{});
    l.validMin = {-0.004, -1.01, -2.5e5, -2.5e5, -2.5e5};
    l.validMax = {0.404, 1.01, 252.5e5, 252.5e5, 252.5e5};
    l.frozenCycles = 50;
    return l;
}

struct Drive {
    rig::SafetySupervisor sup{limits()};
    double t = 0.0;
    int k = 0;
    GuardVerdict read(IoStatus st, model::Measurement y, double xd = 0.1) {
        rig::ReferenceOffset off;
        t += 1e-3;
        ++k;
        return sup.afterRead(0, t, st, y, {xd, 0.0, 0.0, 0.0}, off);
    }
    GuardVerdict ok() { return read(IoStatus::Ok, rest(k % 7)); }
};

}  // namespace

class TestSupervisor : public QObject {
    Q_OBJECT
private slots:
    void interlocks_data() {
        QTest::addColumn<int>("fault");
        QTest::addColumn<int>("cause");
        QTest::newRow("NaN position") << 0 << int(TripCause::SensorNaN);
        QTest::newRow("pressure out of band") << 1 << int(TripCause::SensorRange);
        QTest::newRow("frozen sensors") << 2 << int(TripCause::SensorFrozen);
        QTest::newRow("below soft limit") << 3 << int(TripCause::PositionLimit);
        QTest::newRow("p2 above max") << 4 << int(TripCause::PressureLimit);
        QTest::newRow("device fault") << 5 << int(TripCause::DeviceFault);
        QTest::newRow("comm loss") << 6 << int(TripCause::CommLoss);
        QTest::newRow("emergency stop") << 7 << int(TripCause::EmergencyStop);
        QTest::newRow("solver failure") << 8 << int(TripCause::BackendFault);
    }
    void interlocks() {
        QFETCH(int, fault);
        QFETCH(int, cause);
        Drive d;
        d.sup.onStart(1, 0.0);
        for (int i = 0; i < 20; ++i) QCOMPARE(d.ok(), GuardVerdict::Proceed);
        GuardVerdict v = GuardVerdict::Proceed;
        model::Measurement y = rest(3);
        switch (fault) {
            case 0: y.position_m = std::numeric_limits<double>::quiet_NaN(); v = d.read(IoStatus::Ok, y); break;
            case 1: y.ps_Pa = 400e5; v = d.read(IoStatus::Ok, y); break;
            case 2:
                for (int i = 0; i < 60 && v != GuardVerdict::Safe; ++i) v = d.read(IoStatus::Ok, rest(0));
                break;
            case 3: y.position_m = 0.001; v = d.read(IoStatus::Ok, y); break;
            case 4: y.p2_Pa = 210e5; v = d.read(IoStatus::Ok, y); break;
            case 5: v = d.read(IoStatus::DeviceFault, y); break;
            case 6:
                for (int i = 0; i < 3; ++i) v = d.read(IoStatus::Timeout, y);
                break;
            case 7: d.sup.requestEmergencyStop(); v = d.ok(); break;
            case 8: v = d.read(IoStatus::SolverFailure, y); break;
        }
        QCOMPARE(v, GuardVerdict::Safe);
        QVERIFY(d.sup.tripped());
        QCOMPARE(int(d.sup.tripInfo().cause), cause);
        QVERIFY(!d.sup.beforeWrite(0, d.t, {1.0, 1.0, true}));  // writes are vetoed while tripped
        // Latched: clean readings alone do not clear it.
        for (int i = 0; i < 10; ++i) QCOMPARE(d.ok(), GuardVerdict::Safe);
        QCOMPARE(int(d.sup.tripInfo().cause), cause);
        d.sup.requestReset();
        QCOMPARE(d.ok(), GuardVerdict::Rearm);
        QVERIFY(!d.sup.tripped());
        QCOMPARE(d.ok(), GuardVerdict::Proceed);
        QCOMPARE(d.sup.tripCount(), std::uint64_t{1});
    }

    void transientFailuresAreHeld() {
        Drive d;
        d.sup.onStart(1, 0.0);
        // Two failed transactions (a 50 ms stall with a 20 ms timeout) are held over...
        for (int round = 0; round < 5; ++round) {
            QCOMPARE(d.read(IoStatus::Timeout, rest()), GuardVerdict::Hold);
            QCOMPARE(d.read(IoStatus::BadReply, rest()), GuardVerdict::Hold);
            QCOMPARE(d.ok(), GuardVerdict::Proceed);
        }
        QVERIFY(!d.sup.tripped());
        QCOMPARE(d.sup.heldTicks(), std::uint64_t{10});
        QCOMPARE(d.sup.maxConsecutiveFailures(), 2);
        // ...the third consecutive one trips, naming the count.
        d.read(IoStatus::Timeout, rest());
        d.read(IoStatus::CommError, rest());
        QCOMPARE(d.read(IoStatus::Timeout, rest()), GuardVerdict::Safe);
        QCOMPARE(d.sup.tripInfo().cause, TripCause::CommLoss);
        QCOMPARE(d.sup.tripInfo().value, 3.0);
    }

    void resetNeedsACleanReading() {
        Drive d;
        d.sup.onStart(1, 0.0);
        model::Measurement y = rest();
        y.ps_Pa = 400e5;
        QCOMPARE(d.read(IoStatus::Ok, y), GuardVerdict::Safe);
        d.sup.requestReset();
        QCOMPARE(d.read(IoStatus::Ok, y), GuardVerdict::Safe);  // still out of band
        QCOMPARE(d.read(IoStatus::Timeout, rest()), GuardVerdict::Safe);
        QCOMPARE(d.ok(), GuardVerdict::Rearm);  // the pending reset takes the first clean one
    }

    void valveRate() {
        Drive d;
        d.sup.onStart(1, 0.0);
        QVERIFY(d.sup.beforeWrite(0, 0.001, {0.0, 0.0, true}));
        QVERIFY(d.sup.beforeWrite(0, 0.002, {5.0, 0.0, true}));    // 5000 V/s < 10000 V/s
        QVERIFY(d.sup.beforeWrite(0, 0.052, {-5.0, 0.0, true}));   // late tick: true elapsed time
        QVERIFY(!d.sup.beforeWrite(0, 0.053, {9.0, 0.0, true}));   // 14000 V/s
        QCOMPARE(d.sup.tripInfo().cause, TripCause::ValveRate);
        QVERIFY(std::fabs(d.sup.tripInfo().value - 14000.0) < 1e-6);
    }

    void rearmBlendStartsAtTheMeasuredPosition() {
        Drive d;
        d.sup.onStart(1, 0.0);
        d.sup.requestEmergencyStop();
        d.ok();
        d.sup.requestReset();
        rig::ReferenceOffset off;
        model::Measurement y = rest();
        y.position_m = 0.12;
        const double xd = 0.20;
        QCOMPARE(d.sup.afterRead(0, 1.0, IoStatus::Ok, y, {xd, 0.0, 0.0, 0.0}, off), GuardVerdict::Rearm);
        QCOMPARE(xd + off.position_m, y.position_m);  // exactly where the actuator is
        QCOMPARE(off.velocity_m_s, 0.0);
        QCOMPARE(off.accel_m_s2, 0.0);
        // Peak blend speed = rearm speed (20 mm/s): 80 mm takes 7.5 s; the offset shrinks
        // monotonically and the velocity never exceeds the peak.
        double last = off.position_m;
        double peak = 0.0;
        for (int i = 1; i <= 8000; ++i) {
            // The actuator follows the blended reference (else the following error trips).
            y.position_m = xd + off.position_m + 1e-7 * (i % 3);
            QCOMPARE(d.sup.afterRead(0, 1.0 + i * 1e-3, IoStatus::Ok, y, {xd, 0.0, 0.0, 0.0}, off), GuardVerdict::Proceed);
            QVERIFY(std::fabs(off.position_m) <= std::fabs(last) + 1e-15);
            last = off.position_m;
            peak = std::max(peak, std::fabs(off.velocity_m_s));
        }
        QCOMPARE(off.position_m, 0.0);
        QVERIFY(peak <= 0.02 * (1.0 + 1e-6));
        QVERIFY(peak > 0.019);
    }

    // Inside the one tick path: a trip mid-run forces the safe output, the actuator stops and
    // the experiment clock with it (the run has ended: the trip's own tick is recorded, flagged,
    // with the safe output; nothing after it); after the reset the controller starts from the
    // measured position, the clock goes on from the trip, and the valve command does not jump.
    void runnerTripAndRearmDoesNotJump() {
        experiment::RunnerConfig cfg;
        cfg.experiment = experiment::makeBuiltinExperiment("harmonic");
        cfg.experiment.duration_s = 15.0;
        cfg.supplies = {model::SupplyKind::LoadSensing};
        const model::ParameterSet params = cfg.experiment.applyTo(cfg.params);
        rig::SimulatedBackendConfig bc;
        bc.params = params;
        bc.integrator = sim::defaultIntegratorConfig(sim::IntegratorKind::Rk4);
        bc.initialPosition_m = cfg.experiment.reference->evaluate(0.0).position_m;
        std::vector<std::unique_ptr<rig::Backend>> backends;
        backends.push_back(std::make_unique<rig::SimulatedBackend>(bc));
        experiment::ExperimentRunner runner(cfg, std::move(backends));
        struct Log : experiment::SampleSink {
            std::vector<experiment::Sample> s;
            void onSample(const experiment::Sample& x) noexcept override { s.push_back(x); }
        } log;
        log.s.reserve(16000);
        runner.addSink(&log);
        rig::SafetySupervisor sup(rig::SafetyLimits::defaults(params));
        runner.setTickGuard(&sup);
        runner.start();
        std::uint64_t k = 0;
        for (; k < 1500; ++k) runner.tick(runner.tickTime(k));  // moving at t = 1.5 s
        sup.requestEmergencyStop();
        for (; k < 2500; ++k) runner.tick(runner.tickTime(k));  // 1 s in the safe state
        QVERIFY(sup.tripped());
        QCOMPARE(sup.tripInfo().cause, TripCause::EmergencyStop);
        QCOMPARE(runner.phase(), experiment::RunPhase::Tripped);
        // The trip's tick is recorded with the safe output that was written (valve centred,
        // PRV zero) and flagged; the 999 tripped ticks after it are not the experiment's.
        QCOMPARE(log.s.size(), std::size_t{1501});
        const double tTrip = log.s.back().t_s;
        QCOMPARE(runner.experimentTime_s(), tTrip);  // the clock stood still
        for (std::size_t i = 0; i < log.s.size(); ++i) {
            const bool tripped = (log.s[i].flags & experiment::kSampleTripped) != 0;
            QCOMPARE(tripped, i == 1500);
        }
        QCOMPARE(log.s.back().u_V, 0.0);
        QCOMPARE(log.s.back().urv_V, 0.0);
        const double xStopped = log.s.back().x_m;
        sup.requestReset();
        for (; k < 14500; ++k) runner.tick(runner.tickTime(k));
        QVERIFY2(!sup.tripped(), sup.tripInfo().describe().c_str());
        QCOMPARE(sup.rearmCount(), std::uint64_t{1});
        QCOMPARE(log.s.size(), std::size_t{1501 + 12000});
        log.s.erase(log.s.begin() + 1500);  // the trip's own sample
        const experiment::Sample& first = log.s[1500];
        // The reference the controller sees starts at the measured position, on the clock the
        // trip stopped...
        QVERIFY(std::fabs(first.xd_m - first.x_m) < 1e-12);
        QVERIFY2(std::fabs(first.t_s - tTrip) < 1e-9, qPrintable(QString("%1 vs %2").arg(first.t_s).arg(tTrip)));
        QVERIFY(std::fabs(first.x_m - xStopped) < 0.005);  // a centred valve held it (leakage only)
        // ...and the actuator never jumps: over the first 100 ms it accelerates smoothly from
        // rest (the blend has zero velocity and acceleration at its start) - well below the
        // harmonic's 188 mm/s peak - and it never moves more than 50 um per tick.
        double maxSpeed = 0.0, maxStep = 0.0;
        for (std::size_t i = 1501; i < 1500 + 100; ++i) {  // (1499 -> 1500 spans the trip)
            maxSpeed = std::max(maxSpeed, std::fabs(log.s[i].v_m_s));
            maxStep = std::max(maxStep, std::fabs(log.s[i].x_m - log.s[i - 1].x_m));
        }
        QVERIFY2(maxSpeed < 0.02, qPrintable(QString::number(maxSpeed)));
        QVERIFY2(maxStep < 5e-5, qPrintable(QString::number(maxStep)));
        for (std::size_t i = 1501; i < log.s.size(); ++i) {
            maxStep = std::max(maxStep, std::fabs(log.s[i].x_m - log.s[i - 1].x_m));
            QVERIFY(log.s[i].xd_m > 0.049 && log.s[i].xd_m < 0.351);  // within the reference's range
        }
        // 300 mm/s: the blend (0.5 s) from the measured position onto a reference that moves on
        // from the trip peaks at q'(r - x0) + q v_r, about 260 mm/s here (measured 0.258 mm per
        // tick at t = 1.78 s); a jump would be a whole offset in one tick.
        QVERIFY2(maxStep < 3e-4, qPrintable(QString::number(maxStep)));
        // After the blend the run tracks the experiment again (blend of |o0| / 20 mm/s * 1.875).
        const experiment::Sample& last = log.s.back();
        QVERIFY(std::fabs(last.xd_m - cfg.experiment.reference->evaluate(last.t_s).position_m) < 1e-12);
        QVERIFY2(std::fabs(last.x_m - last.xd_m) < 0.003, qPrintable(QString::number(last.x_m - last.xd_m)));
    }

    void followingErrorTripsAfterItsTime() {
        // 20 mm for 100 ms by default: 100 ticks above the limit are held, the next trips; a
        // shorter excursion and any excursion during the approach do not.
        Drive d;
        d.sup.onStart(1, 0.0);
        const double lim = d.sup.limits().followingErrorMax_m;
        QCOMPARE(lim, 0.02);
        QCOMPARE(d.sup.limits().followingErrorTime_s, 0.1);
        for (int i = 0; i < 50; ++i) QCOMPARE(d.read(IoStatus::Ok, rest(i % 7), 0.1 + 1.5 * lim), GuardVerdict::Proceed);
        for (int i = 0; i < 10; ++i) QCOMPARE(d.ok(), GuardVerdict::Proceed);  // back inside: the timer restarts
        d.sup.onTick(-1.0, true);  // approaching x_d(0): not the experiment's following error
        for (int i = 0; i < 300; ++i) QCOMPARE(d.read(IoStatus::Ok, rest(i % 7), 0.3), GuardVerdict::Proceed);
        d.sup.onTick(2.5, false);
        GuardVerdict v = GuardVerdict::Proceed;
        int ticks = 0;
        while (v == GuardVerdict::Proceed && ticks < 1000) {
            v = d.read(IoStatus::Ok, rest(ticks % 7), 0.1 - 1.5 * lim);
            ++ticks;
        }
        QCOMPARE(v, GuardVerdict::Safe);
        QVERIFY2(ticks >= 100 && ticks <= 102, qPrintable(QString::number(ticks)));
        const rig::TripInfo t = d.sup.tripInfo();
        QCOMPARE(t.cause, TripCause::FollowingError);
        QCOMPARE(t.experimentTime_s, 2.5);  // the experiment clock the runner handed over
        QVERIFY(std::fabs(t.value - 1.5 * lim) < 1e-5);  // plus the readings' LSB noise
        const std::string text = t.describe();
        QVERIFY2(text.find("following error: |x - x_d| = 30.0 mm above 20.0 mm for longer than 100 ms at t = 2.500 s") !=
                     std::string::npos,
                 text.c_str());
    }

    void startRefusedOutsideTheSoftLimits_data() {
        QTest::addColumn<double>("position");
        QTest::addColumn<QString>("reason");
        QTest::newRow("unknown") << std::numeric_limits<double>::quiet_NaN() << "position is unknown";
        QTest::newRow("below") << 0.001 << "outside the soft limits [5.0, 395.0] mm";
        QTest::newRow("above") << 0.399 << "the position 399.0 mm is outside";
        QTest::newRow("inside") << 0.3 << "";
    }
    void startRefusedOutsideTheSoftLimits() {
        QFETCH(double, position);
        QFETCH(QString, reason);
        rig::SafetySupervisor sup(limits());
        model::Measurement y = rest();
        y.position_m = position;
        const std::string why = sup.checkStart(0, y);
        if (reason.isEmpty()) QVERIFY2(why.empty(), why.c_str());
        else QVERIFY2(QString::fromStdString(why).contains(reason), why.c_str());
    }

    void loopOverloadTripsWithTheReplyTime() {
        rig::SafetySupervisor sup(limits());
        sup.onStart(1, 0.0);
        sup.onTick(3.25, false);
        // Counts over less than 0.2 s are not judged; a window at the limit (25 %) does not trip.
        sup.onLoopLoad(0.1, 90, 100, 0.1, {0.005, 0.006, 100}, 0.001);
        sup.onLoopLoad(1.0, 225, 900, 0.9, {0.005, 0.006, 100}, 0.001);
        QVERIFY(!sup.tripped());
        sup.onLoopLoad(1.1, 560, 900, 0.9, {0.0052, 0.0055, 100}, 0.001);
        QVERIFY(sup.tripped());
        const rig::TripInfo t = sup.tripInfo();
        QCOMPARE(t.cause, TripCause::Overload);
        const std::string text = t.describe();
        QVERIFY2(text.find("loop overload: 62 % of the ticks skipped (limit 25 %); the rig's reply time 5.20 ms (median "
                           "of the last 100 exchanges, longest 5.50 ms) against the 1.00 ms control period at t = "
                           "3.250 s") != std::string::npos,
                 text.c_str());
        rig::ReferenceOffset off;
        QCOMPARE(sup.afterRead(0, 1.2, IoStatus::Ok, rest(), {0.1, 0, 0, 0}, off), GuardVerdict::Safe);
    }

    void lateLoopIsJudgedOverTheWholeWindow() {
        // The rig answers in 0.1 ms: skipped ticks are the loop's own lateness (stalls, load).
        // Half a second of it, however bad, is a hiccup; a whole window over the limit trips,
        // and the message says that the loop, not the rig, is late.
        rig::SafetySupervisor sup(limits());
        sup.onStart(1, 0.0);
        sup.onLoopLoad(0.5, 400, 500, 0.5, {1e-4, 3e-4, 100}, 0.001);
        sup.onLoopLoad(0.9, 800, 900, 0.9, {1e-4, 3e-4, 100}, 0.001);
        QVERIFY(!sup.tripped());
        sup.onLoopLoad(1.0, 300, 1000, 1.0, {1e-4, 3e-4, 100}, 0.001);
        QVERIFY(sup.tripped());
        const std::string text = sup.tripInfo().describe();
        QVERIFY2(text.find("30 % of the ticks skipped") != std::string::npos &&
                     text.find("so the loop itself is late") != std::string::npos,
                 text.c_str());
    }

    // A device fault names the status word, its raw value and each set bit by the map's name,
    // then what the operator can do; no lane number. Without the map's meaning: the raw word
    // and a remedy of its own.
    void deviceFaultNamesTheStatusBits() {
        rig::SafetyLimits l = limits();
        l.statusWord = rig::SafetyLimits::fromMap(rig::RegisterMap::defaultMap(), model::ParameterSet{}).statusWord;
        QVERIFY(l.statusWord);
        rig::SafetySupervisor sup(l);
        sup.onStart(1, 0.0);
        sup.onTick(5.828, false);
        model::Measurement y = rest(1);
        y.deviceStatus = rig::kStatusWatchdog | rig::kStatusDeviceFault;  // two bits set
        rig::ReferenceOffset off;
        QCOMPARE(sup.afterRead(0, 6.0, IoStatus::DeviceFault, y, {0.1, 0.0, 0.0, 0.0}, off), GuardVerdict::Safe);
        const rig::TripInfo t = sup.tripInfo();
        QCOMPARE(t.cause, TripCause::DeviceFault);
        QCOMPARE(t.value, 6.0);
        const std::string text = t.describe();
        qInfo("%s", text.c_str());
        const std::string head = "device fault: status word (holding register 5) = 0x0006: bit 1 watchdog: heartbeat "
                                 "not changing, bit 2 device fault: the rig's plant simulation failed at t = 5.828 s. "
                                 "What to do: ";
        QVERIFY2(text.rfind(head, 0) == 0, text.c_str());
        const std::size_t watchdog = text.find(t.deviceStatus->bits[1].remedy);
        const std::size_t plant = text.find(t.deviceStatus->bits[2].remedy);
        QVERIFY2(watchdog != std::string::npos && plant != std::string::npos && watchdog < plant, text.c_str());
        QVERIFY2(text.find("heartbeat") != std::string::npos && text.find("re-arm") != std::string::npos, text.c_str());
        QVERIFY2(text.find("lane") == std::string::npos, text.c_str());

        rig::TripInfo bare = t;
        bare.deviceStatus.reset();
        const std::string raw = bare.describe();
        QVERIFY2(raw.find("status word (0x0006) reports a fault at t = 5.828 s") != std::string::npos &&
                     raw.find("What to do: Clear the fault on the device") != std::string::npos,
                 raw.c_str());
    }

    void commLossNamesTheBackendsWords() {
        // Issue 20 item 14: "communication loss ... (last: communication error)" said nothing of
        // the socket. The trip names the first failure of the run (what broke) and the last.
        Drive d;
        d.sup.onStart(1, 0.0);
        d.sup.onTick(2.5, false);
        QCOMPARE(d.ok(), GuardVerdict::Proceed);
        d.sup.onBackendError(0, "modbus://127.0.0.1:1502: connection lost: Connection reset by peer");
        QCOMPARE(d.read(IoStatus::CommError, rest()), GuardVerdict::Hold);
        d.sup.onBackendError(0, "modbus://127.0.0.1:1502: not connected (next attempt within 100 ms)");
        QCOMPARE(d.read(IoStatus::CommError, rest()), GuardVerdict::Hold);
        d.sup.onBackendError(0, "modbus://127.0.0.1:1502: connect failed: Connection refused");
        QCOMPARE(d.read(IoStatus::CommError, rest()), GuardVerdict::Safe);
        const std::string text = d.sup.tripInfo().describe();
        qInfo("%s", text.c_str());
        QCOMPARE(text, std::string("communication loss: 3 consecutive failed transactions (first: "
                                   "modbus://127.0.0.1:1502: connection lost: Connection reset by peer; last: "
                                   "communication error: modbus://127.0.0.1:1502: connect failed: Connection refused) "
                                   "at t = 2.500 s"));
        // One failure's words once where first and last are the same failure.
        Drive one;
        one.sup.onStart(1, 0.0);
        for (int k = 0; k < 3; ++k) {
            one.sup.onBackendError(0, "modbus://127.0.0.1:1502: no reply to function 23 within 20.0 ms");
            one.read(IoStatus::Timeout, rest());
        }
        QVERIFY2(one.sup.tripInfo().describe().find("(last: timeout: modbus://127.0.0.1:1502: no reply to function 23 "
                                                    "within 20.0 ms) at t = ") != std::string::npos,
                 one.sup.tripInfo().describe().c_str());
    }

    void otherMasterTripsAtOnce() {
        // Issue 20 item 12: another client controls the rig: a trip at the first sign (not held
        // over as a transient failure), naming the backend's evidence.
        Drive d;
        d.sup.onStart(1, 0.0);
        d.sup.onTick(1.25, false);
        QCOMPARE(d.ok(), GuardVerdict::Proceed);
        d.sup.onBackendError(0, "modbus://127.0.0.1:1502: another client controls the rig: function 23 refused with "
                                "exception 6 (server device busy)");
        QCOMPARE(d.read(IoStatus::OtherMaster, rest()), GuardVerdict::Safe);
        const rig::TripInfo t = d.sup.tripInfo();
        QCOMPARE(t.cause, TripCause::OtherMaster);
        QCOMPARE(t.describe(), std::string("rig in use by another master at t = 1.250 s: modbus://127.0.0.1:1502: "
                                           "another client controls the rig: function 23 refused with exception 6 "
                                           "(server device busy)"));
    }

    void laterDeviceFaultNamesItsBits() {
        // A device fault found while tripped (the rig's watchdog after a comm-loss trip) is
        // named bit by bit like a trip's, not as a bare status word.
        rig::SafetyLimits l = limits();
        l.statusWord = rig::SafetyLimits::fromMap(rig::RegisterMap::defaultMap(), model::ParameterSet{}).statusWord;
        rig::SafetySupervisor sup(l);
        sup.onStart(1, 0.0);
        rig::ReferenceOffset off;
        for (int k = 0; k < 3; ++k) sup.afterRead(0, 1e-3 * k, IoStatus::Timeout, rest(), {0.1, 0, 0, 0}, off);
        QCOMPARE(sup.tripInfo().cause, TripCause::CommLoss);
        model::Measurement y = rest(1);
        y.deviceStatus = rig::kStatusWatchdog;
        sup.afterRead(0, 0.01, IoStatus::DeviceFault, y, {0.1, 0, 0, 0}, off);
        QCOMPARE(sup.laterFaultCount(), std::size_t{1});
        const std::string text = sup.laterFault(0).describe();
        QVERIFY2(text.find("bit 1 watchdog: heartbeat not changing") != std::string::npos, text.c_str());
    }

    void nonFiniteCommandIsNamedAsSuch() {
        Drive d;
        d.sup.onStart(1, 0.0);
        QCOMPARE(d.ok(), GuardVerdict::Proceed);
        QVERIFY(!d.sup.beforeWrite(0, d.t, {std::nan(""), 1.0, true}));
        QCOMPARE(d.sup.tripInfo().cause, TripCause::CommandNotFinite);
        QVERIFY2(d.sup.tripInfo().describe().find("command not a number: valve command nan") != std::string::npos,
                 d.sup.tripInfo().describe().c_str());
    }
};

QTEST_APPLESS_MAIN(TestSupervisor)
#include "tst_supervisor.moc"
