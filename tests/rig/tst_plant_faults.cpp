// Plant faults of ehss-virtual-rig (issue 12), seen from outside over Modbus as a detection
// method would see them: each --plant-fault KIND:VALUE@1 changes the physics (or the
// transmitter) at t = 1 s of the run (from the first enable), the run-time registers start a
// fault at once or refuse it, and bad --plant-fault text exits 2 with its message. Noiseless
// sensors (--noise-lsb 0), loopback only, every wait bounded.
#include <QElapsedTimer>
#include <QtTest>

#include <cmath>
#include <cstring>

#include "RigTestSupport.h"
#include "rig/RegisterMap.h"

using namespace ehss;
using namespace ehss::rigtest;
using rig::SignalId;

namespace {

struct Reading {
    double x_m = 0, v_m_s = 0, p1_Pa = 0, p2_Pa = 0, ps_Pa = 0;
};

constexpr double kA1 = M_PI / 4 * 0.040 * 0.040;                    // piston area (default plant)
constexpr double kA2 = M_PI / 4 * (0.040 * 0.040 - 0.030 * 0.030);  // annulus area

// A client holding fixed commands: valve and PRV voltages, the enable coil on (which starts the
// run: the rig counts plant-fault times from here). The watchdog is set long by the caller, so
// the heartbeat is written once.
class FixedCommandClient {
public:
    FixedCommandClient(int port, double valve_V, double prv_V)
        : map_(rig::RegisterMap::defaultMap()) {
        ctx_ = modbus_new_tcp("127.0.0.1", port);
        modbus_set_response_timeout(ctx_, 1, 0);
        if (modbus_connect(ctx_) == -1)
            throw std::runtime_error(std::string("client: ") + modbus_strerror(errno));
        std::uint16_t cmd[3] = {};
        map_[SignalId::Valve].encode(map_[SignalId::Valve].toRaw(valve_V), cmd + 0);
        map_[SignalId::Prv].encode(map_[SignalId::Prv].toRaw(prv_V), cmd + 1);
        cmd[2] = 1;  // heartbeat
        ok_ = modbus_write_registers(ctx_, map_[SignalId::Valve].address, 3, cmd) == 3 &&
              modbus_write_bit(ctx_, map_[SignalId::Enable].address, 1) == 1;
        clock_.start();
    }
    ~FixedCommandClient() {
        modbus_close(ctx_);
        modbus_free(ctx_);
    }
    bool ok() const { return ok_; }
    double runTime_s() const { return static_cast<double>(clock_.nsecsElapsed()) * 1e-9; }

    Reading read() {
        std::uint16_t r[6] = {};
        Reading y;
        if (modbus_read_registers(ctx_, 0, 6, r) != 6) {
            ok_ = false;
            return y;
        }
        auto eng = [&](SignalId id) {
            const rig::SignalMap& s = map_[id];
            return s.toEngineering(s.decode(r + s.address));
        };
        y = {eng(SignalId::Position), eng(SignalId::Velocity), eng(SignalId::P1), eng(SignalId::P2),
             eng(SignalId::Ps)};
        return y;
    }
    // The reading at run time t_s (waits for it; t_s is at most a few seconds).
    Reading readAt(double t_s) {
        while (runTime_s() < t_s) QThread::usleep(1000);
        return read();
    }
    // Mean of n readings 10 ms apart from run time t_s (averages the slow chamber dynamics).
    Reading meanFrom(double t_s, int n) {
        Reading m;
        for (int k = 0; k < n; ++k) {
            const Reading y = readAt(t_s + 0.01 * k);
            m.x_m += y.x_m / n;
            m.v_m_s += y.v_m_s / n;
            m.p1_Pa += y.p1_Pa / n;
            m.p2_Pa += y.p2_Pa / n;
            m.ps_Pa += y.ps_Pa / n;
        }
        return m;
    }
    modbus_t* ctx() { return ctx_; }

private:
    rig::RegisterMap map_;
    modbus_t* ctx_ = nullptr;
    bool ok_ = false;
    QElapsedTimer clock_;
};

ServerProcess faultRig(const QString& supply, QStringList faults) {
    QStringList args{"--supply", supply, "--noise-lsb", "0", "--watchdog-ms", "60000"};
    for (const QString& f : faults) args << "--plant-fault" << f;
    return startRig(args);
}

QString describe(const Reading& y) {
    return QString::asprintf("x %.2f mm v %.2f mm/s p1 %.3f p2 %.3f ps %.3f bar", y.x_m * 1e3,
                             y.v_m_s * 1e3, y.p1_Pa * 1e-5, y.p2_Pa * 1e-5, y.ps_Pa * 1e-5);
}

}  // namespace

class TestPlantFaults : public QObject {
    Q_OBJECT
private slots:
    void transmitterOffsetMovesOneReading() {
        auto proc = faultRig("load_sensing", {"offset:p1:2e5@1"});
        FixedCommandClient c(proc.port(), 0.0, 4.0);
        QVERIFY(c.ok());
        const Reading before = c.meanFrom(0.6, 5);
        const Reading after = c.meanFrom(1.2, 5);
        QVERIFY(c.ok());
        qInfo("before %s\nafter  %s", qPrintable(describe(before)), qPrintable(describe(after)));
        // The valve is closed and the plant at rest: the chambers drift by far less than the
        // 0.05 bar allowed (one LSB is 7.6 mbar); the offset itself is exact.
        QVERIFY(std::fabs(after.p1_Pa - before.p1_Pa - 2e5) < 5e3);
        QVERIFY(std::fabs(after.p2_Pa - before.p2_Pa) < 5e3);
        QVERIFY(std::fabs(after.ps_Pa - before.ps_Pa) < 5e3);
        QVERIFY(proc.output().contains("plant fault offset p1 +200000 Pa at t = 1.000 s"));
    }

    void transmitterGainScalesOneReading() {
        auto proc = faultRig("load_sensing", {"gain:ps:0.9@1"});
        FixedCommandClient c(proc.port(), 0.0, 4.0);
        QVERIFY(c.ok());
        const Reading before = c.meanFrom(0.6, 5);
        const Reading after = c.meanFrom(1.2, 5);
        QVERIFY(c.ok());
        qInfo("before %s\nafter  %s", qPrintable(describe(before)), qPrintable(describe(after)));
        QVERIFY(std::fabs(before.ps_Pa - 34e5) < 0.3e5);  // p_m + k_rv u_rv = 14 + 5 * 4 bar
        // Ratio within 0.3 %: quantisation of 7.6 mbar on 34 bar.
        QVERIFY(std::fabs(after.ps_Pa / before.ps_Pa - 0.9) < 3e-3);
        QVERIFY(std::fabs(after.p1_Pa - before.p1_Pa) < 5e3);
    }

    void supplyDeficitLowersTheSupplyPressure() {
        auto proc = faultRig("load_sensing", {"supply_deficit:1e6@1"});
        FixedCommandClient c(proc.port(), 0.0, 4.0);
        QVERIFY(c.ok());
        const Reading before = c.meanFrom(0.6, 5);
        // The lumped pump follows its command with tau_pump = 20 ms: settled after 0.5 s.
        const Reading after = c.meanFrom(1.5, 5);
        QVERIFY(c.ok());
        qInfo("before %s\nafter  %s", qPrintable(describe(before)), qPrintable(describe(after)));
        QVERIFY(std::fabs(before.ps_Pa - after.ps_Pa - 1e6) < 0.2e5);
    }

    void supplyDeficitOfTheVspcSupply() {
        // vspc has no margin to lose: the new supply.pressure_deficit parameter lowers its relief
        // setting k_rv u_rv (tau_prv = 10 ms).
        auto proc = faultRig("vspc", {"supply_deficit:5e5@1"});
        FixedCommandClient c(proc.port(), 0.0, 6.0);
        QVERIFY(c.ok());
        const Reading before = c.meanFrom(0.6, 5);
        const Reading after = c.meanFrom(1.5, 5);
        QVERIFY(c.ok());
        qInfo("before %s\nafter  %s", qPrintable(describe(before)), qPrintable(describe(after)));
        QVERIFY(std::fabs(before.ps_Pa - 30e5) < 0.3e5);
        QVERIFY(std::fabs(before.ps_Pa - after.ps_Pa - 5e5) < 0.2e5);
    }

    void loadStepShiftsTheForceBalance() {
        auto proc = faultRig("load_sensing", {"load:2000@1"});
        FixedCommandClient c(proc.port(), 0.0, 4.0);
        QVERIFY(c.ok());
        const Reading before = c.meanFrom(0.6, 5);
        // Closed valve: the oil columns spring, damped by viscous friction (2 m / b = 37 ms).
        const Reading after = c.meanFrom(1.6, 5);
        QVERIFY(c.ok());
        qInfo("before %s\nafter  %s", qPrintable(describe(before)), qPrintable(describe(after)));
        const double a = kA2 / kA1;
        const double shift = (after.p1_Pa - a * after.p2_Pa) - (before.p1_Pa - a * before.p2_Pa);
        // 2000 N / A1 = 15.9 bar; 5 % covers the Coulomb friction (50 N) that holds the piston
        // wherever it stops, and the leakage creep.
        qInfo("p1 - a p2 shifted by %.3f bar (expected %.3f bar)", shift * 1e-5,
              2000.0 / kA1 * 1e-5);
        QVERIFY(std::fabs(shift - 2000.0 / kA1) < 0.05 * 2000.0 / kA1);
    }

    void leakageEqualisesTheChambers() {
        // Valve closed, cylinder loaded: at rest the internal leakage Ci (p1 - p2) has already
        // equalised the chambers (p1 = p2 = F_L / (A1 - A2)). A load step pushes them apart and
        // the leakage lets them converge again while the piston creeps. The same step once with
        // the plant's leakage (at 0.5 s) and once back (at 1.5 s) with leakage x50 (from 1 s):
        // the chambers converge far faster the second time.
        auto proc = faultRig("load_sensing", {"load:2000@0.5", "leakage:50@1", "load:0@1.5"});
        FixedCommandClient c(proc.port(), 0.0, 4.0);
        QVERIFY(c.ok());
        // Time from step until |p1 - p2| falls below 1 bar (first seen above it), at most 0.45 s.
        auto convergence = [&](double step_s) {
            c.readAt(step_s - 0.02);
            double apart_s = -1.0;
            while (c.runTime_s() < step_s + 0.45) {
                const double t = c.runTime_s();
                const Reading y = c.read();
                const double d = std::fabs(y.p1_Pa - y.p2_Pa);
                if (apart_s < 0.0 && d > 2e5) apart_s = t;
                if (apart_s >= 0.0 && d < 1e5) return t - apart_s;
            }
            return apart_s < 0.0 ? -1.0 : 1.0;  // never apart (-1) or not converged (1 s)
        };
        const double plain_s = convergence(0.5);
        const double leaky_s = convergence(1.5);
        QVERIFY(c.ok());
        qInfo("|p1 - p2| back below 1 bar after %.1f ms (plant leakage), %.1f ms (leakage x50)",
              plain_s * 1e3, leaky_s * 1e3);
        QVERIFY(plain_s > 0.0 && leaky_s > 0.0);
        // About 84 ms against 6 ms here (x14: the piston's creep, not the leakage alone, sets
        // the pace). A third leaves 20 ms for this client being descheduled on a loaded VM.
        QVERIFY(leaky_s < plain_s / 3.0);
    }

    void flowGainHalvesTheSpeed() {
        // Fixed supply (50 bar), valve held at +1 V: a steady extension; a worn spool (x0.5)
        // halves the flow of both metering edges at the same pressures, so the speed halves.
        auto proc = faultRig("fixed", {"flow_gain:0.5@1"});
        FixedCommandClient c(proc.port(), 1.0, 0.0);
        QVERIFY(c.ok());
        // Position and read time at about t_s: the time halfway through the transaction.
        auto at = [&](double t_s, double& x_m) {
            c.readAt(t_s);
            const double t0 = c.runTime_s();
            x_m = c.read().x_m;
            return 0.5 * (t0 + c.runTime_s());
        };
        double xb0 = 0, xb1 = 0, xa0 = 0, xa1 = 0;
        const double tb0 = at(0.5, xb0), tb1 = at(0.9, xb1);
        const Reading vb = c.meanFrom(0.92, 5);
        const double ta0 = at(1.3, xa0), ta1 = at(1.7, xa1);
        const Reading va = c.meanFrom(1.72, 5);
        QVERIFY(c.ok());
        const double vBefore = (xb1 - xb0) / (tb1 - tb0), vAfter = (xa1 - xa0) / (ta1 - ta0);
        qInfo("speed %.2f mm/s before, %.2f mm/s after (velocity register %.2f, %.2f mm/s)",
              vBefore * 1e3, vAfter * 1e3, vb.v_m_s * 1e3, va.v_m_s * 1e3);
        QVERIFY(vBefore > 0.01);
        // 7 %: viscous and Coulomb friction (not halved) shift the pressures a little (0.46
        // here), and a read stalled by a few ms moves its position by up to 2 % of the travel.
        QVERIFY(std::fabs(vAfter / vBefore - 0.5) < 0.07);
        QVERIFY(std::fabs(va.v_m_s / vb.v_m_s - 0.5) < 0.05);  // the rig's own velocity: no timing
    }

    void registerStartsAFaultAtOnce() {
        const rig::RegisterMap map = rig::RegisterMap::defaultMap();
        const int kind = map[SignalId::PlantFaultKind].address;
        auto proc = faultRig("load_sensing", {});
        FixedCommandClient c(proc.port(), 0.0, 4.0);
        QVERIFY(c.ok());
        const Reading before = c.meanFrom(0.3, 5);
        // Offset of p2 by -1.5 bar: signal 2, value -1.5e5 (float32), then the kind (2 offset).
        std::uint16_t value[2] = {};
        map[SignalId::PlantFaultValue].encode(-1.5e5, value);
        QCOMPARE(modbus_write_register(c.ctx(), map[SignalId::PlantFaultSignal].address, 2), 1);
        QCOMPARE(modbus_write_registers(c.ctx(), map[SignalId::PlantFaultValue].address, 2, value),
                 2);
        QCOMPARE(modbus_write_register(c.ctx(), kind, 2), 1);
        Monitor mon(proc.port());
        QCOMPARE(mon.readHolding(kind), 0);  // started
        const Reading after = c.meanFrom(c.runTime_s() + 0.05, 5);
        QVERIFY(c.ok());
        qInfo("before %s\nafter  %s", qPrintable(describe(before)), qPrintable(describe(after)));
        QVERIFY(std::fabs(after.p2_Pa - before.p2_Pa + 1.5e5) < 5e3);
        QVERIFY(std::fabs(after.p1_Pa - before.p1_Pa) < 5e3);
        QVERIFY(waitFor([&] { return proc.output().contains("plant fault offset p2 -150000 Pa"); },
                        2000));

        // A leakage factor beyond 1000 is refused: the register reads 65535, the plant is
        // unchanged.
        map[SignalId::PlantFaultValue].encode(5000.0, value);
        QCOMPARE(modbus_write_registers(c.ctx(), map[SignalId::PlantFaultValue].address, 2, value),
                 2);
        QCOMPARE(modbus_write_register(c.ctx(), kind, 1), 1);
        QCOMPARE(mon.readHolding(kind), 65535);
        QString err;
        QVERIFY(waitFor(
            [&] {
                proc.process().waitForReadyRead(10);  // no event loop: lets QProcess read its pipes
                err += QString::fromUtf8(proc.process().readAllStandardError());
                return err.contains(
                    "plant fault refused: plant_fault_value = 5000 is out of range for the leakage "
                    "factor; allowed [0, 1000]");
            },
            2000));
        // Beyond x10 this RK4 rig would go unstable: refused with the way out.
        map[SignalId::PlantFaultValue].encode(50.0, value);
        QCOMPARE(modbus_write_registers(c.ctx(), map[SignalId::PlantFaultValue].address, 2, value),
                 2);
        QCOMPARE(modbus_write_register(c.ctx(), kind, 1), 1);
        QCOMPARE(mon.readHolding(kind), 65535);
        QVERIFY(waitFor(
            [&] {
                proc.process().waitForReadyRead(10);
                err += QString::fromUtf8(proc.process().readAllStandardError());
                return err.contains("(it then integrates with CVODE)");
            },
            2000));
        QVERIFY(!proc.output().contains("plant fault leakage"));
    }

    void badPlantFaultIsUsageError_data() {
        QTest::addColumn<QString>("fault");
        QTest::addColumn<QString>("message");
        QTest::newRow("no time") << "leakage:20"
                                 << "expected KIND:VALUE@T_S";
        QTest::newRow("unknown kind")
            << "wear:2@1"
            << "unknown plant fault 'wear'; allowed: leakage:N, offset:SIGNAL:V, gain:SIGNAL:F, "
               "flow_gain:F, supply_deficit:DP, load:DF";
        QTest::newRow("unknown signal") << "offset:q:1@1"
                                        << "unknown signal 'q' of offset; allowed: x, p1, p2, ps";
        QTest::newRow("leakage too big")
            << "leakage:2000@5"
            << "--plant-fault leakage factor = '2000' is out of range; allowed [0, 1000]";
        QTest::newRow("flow gain too small")
            << "flow_gain:0.001@5"
            << "--plant-fault flow_gain factor = '0.001' is out of range; allowed [0.01, 10]";
        QTest::newRow("gain too small")
            << "gain:ps:0.01@1"
            << "--plant-fault gain of ps = '0.01' is out of range; allowed [0.1, 10]";
        QTest::newRow("offset beyond the sensor")
            << "offset:p1:3e7@1"
            << "--plant-fault offset of p1 = '3e7' is out of range; allowed [-2.5e+07, 2.5e+07] Pa";
        QTest::newRow("deficit not a number")
            << "supply_deficit:10bar@1"
            << "--plant-fault supply_deficit = '10bar' is not a number";
        QTest::newRow("load too big")
            << "load:2e6@1"
            << "--plant-fault load step = '2e6' is out of range; allowed [-1e+06, 1e+06] N";
        QTest::newRow("negative time") << "load:100@-1"
                                       << "--plant-fault start time = '-1' is out of range";
        QTest::newRow("no value") << "leakage@1"
                                  << "leakage needs a value";
    }
    void badPlantFaultIsUsageError() {
        QFETCH(QString, fault);
        QFETCH(QString, message);
        QProcess p;
        p.start(rigPath(), {"--listen", "127.0.0.1:0", "--plant-fault", fault});
        QVERIFY(p.waitForFinished(10000));
        QCOMPARE(p.exitCode(), 2);
        const QString err = QString::fromUtf8(p.readAllStandardError());
        QVERIFY2(err.contains(message), qPrintable(err));
    }
};

QTEST_GUILESS_MAIN(TestPlantFaults)
#include "tst_plant_faults.moc"
