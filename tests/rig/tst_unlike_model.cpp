// ehss-virtual-rig unlike the model (issue 20): each option changes the plant the way its help
// text says, seen over Modbus from a client on loopback. Open-loop runs on the fixed supply
// (a valve step from rest), so what differs between two rigs is the option alone. Every wait
// bounded; child processes on free ports.
#include <QElapsedTimer>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <vector>

#include "RigTestSupport.h"
#include "model/Parameters.h"
#include "model/PlantParams.h"
#include "model/PlantProfile.h"
#include "rig/ModbusBackend.h"

using namespace ehss;
using namespace ehss::rigtest;

namespace {

struct Trace {
    std::vector<double> t;  // client clock at the request that sampled the row, from the step
    std::vector<model::Measurement> y;
};

// Rest with the enable on for 50 cycles, then the valve at valve_V for `cycles` cycles of
// about 1 ms. Row k is the reply to the write of cycle k: the state just before command k acts.
Trace valveStep(const ServerProcess& rigProc, double valve_V, int cycles) {
    rig::ModbusBackendConfig c;
    c.port = rigProc.port();
    c.connectTimeout_s = 3.0;
    c.replyTimeout_s = 1.0;   // a loaded machine must not turn this into a timing test
    c.maxSampleAge_s = 10.0;  // every row is the read-ahead reply of its own write
    rig::ModbusBackend b(c);
    b.activate();
    model::Measurement y;
    for (int k = 0; k < 50; ++k) {
        if (b.write({0.0, 0.0, true}) != rig::IoStatus::Ok || b.read(0.0, y) != rig::IoStatus::Ok) {
            throw std::runtime_error(b.lastError());
        }
    }
    Trace tr;
    QElapsedTimer clock;
    clock.start();
    for (int k = 0; k < cycles; ++k) {
        const double t = static_cast<double>(clock.nsecsElapsed()) * 1e-9;
        if (b.write({valve_V, 0.0, true}) != rig::IoStatus::Ok || b.read(t, y) != rig::IoStatus::Ok) {
            throw std::runtime_error(b.lastError());
        }
        tr.t.push_back(t);
        tr.y.push_back(y);
        QThread::usleep(800);
    }
    b.deactivate();
    return tr;
}

// Least-squares line x = a + b t over rows with t in [t0, t1].
struct Line {
    double a = 0.0, b = 0.0;
};
Line fitPosition(const Trace& tr, double t0, double t1) {
    double n = 0, st = 0, sx = 0, stt = 0, stx = 0;
    for (std::size_t i = 0; i < tr.t.size(); ++i) {
        if (tr.t[i] < t0 || tr.t[i] > t1) continue;
        const double t = tr.t[i], x = tr.y[i].position_m;
        n += 1;
        st += t;
        sx += x;
        stt += t * t;
        stx += t * x;
    }
    Line l;
    l.b = (n * stx - st * sx) / (n * stt - st * st);
    l.a = (sx - l.b * st) / n;
    return l;
}

// When the steady motion, extrapolated back, leaves the rest position: the step's dead time
// (pressure build-up, mechanics) plus whatever the option adds. Averages the timing jitter of
// ~150 rows instead of taking one threshold crossing.
double motionOnset_s(const Trace& tr) {
    const Line l = fitPosition(tr, 0.10, 0.25);
    return (tr.y.front().position_m - l.a) / l.b;
}

// Standard deviation of the noise on a slowly drifting signal: of successive differences,
// divided by sqrt(2) (independent samples), so the drift between two samples (um, mbar) drops out.
double noiseStddev(const std::vector<double>& v) {
    double s = 0.0;
    for (std::size_t i = 1; i < v.size(); ++i) s += (v[i] - v[i - 1]) * (v[i] - v[i - 1]);
    return std::sqrt(s / static_cast<double>(v.size() - 1) / 2.0);
}

QStringList fixedSupply(QStringList extra) {
    return QStringList{"--supply", "fixed", "--noise-lsb", "0"} + extra;
}

}  // namespace

class TestUnlikeModel : public QObject {
    Q_OBJECT
    double onsetNominal_s_ = 0.0;

private slots:
    void initTestCase() {
        // The nominal onset scatters by about 0.5 ms from run to run (the client's time stamps):
        // the median of three rigs is the reference every row is measured against.
        std::vector<double> onsets;
        for (int k = 0; k < 3; ++k) {
            auto rigProc = startRig(fixedSupply({}));
            const Trace tr = valveStep(rigProc, 1.5, 260);
            onsets.push_back(motionOnset_s(tr));
            QVERIFY(fitPosition(tr, 0.10, 0.25).b > 0.02);  // the valve really moves it
        }
        std::sort(onsets.begin(), onsets.end());
        onsetNominal_s_ = onsets[1];
        qInfo("nominal rig: motion onset %.3f ms after the step (of %.3f, %.3f, %.3f ms)", onsetNominal_s_ * 1e3,
              onsets[0] * 1e3, onsets[1] * 1e3, onsets[2] * 1e3);
    }

    void optionDelaysTheResponse_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<double>("expected_s");
        QTest::addColumn<double>("tolerance_s");
        // A first-order spool lag tau delays a ramp by tau (x(t) -> x(t - tau) once the lag has
        // settled); a command delay D by D. Tolerances: the rows' client time stamps jitter by
        // up to a few ms under load, the fit over ~150 rows averages it, but one run's onset
        // still scatters by about 0.5 ms (measured 2.4-3.2 ms for 2.5 ms): 1.2 ms allowed; the
        // lag's 25 % covers the pressure transient the lag reshapes.
        QTest::newRow("spool lag 20 ms") << QStringList{"--spool-lag-ms", "20"} << 20e-3 << 5e-3;
        QTest::newRow("command delay 6 ms") << QStringList{"--command-delay-ms", "6"} << 6e-3 << 1.2e-3;
        QTest::newRow("command delay 2.5 ms (not a whole step)")
            << QStringList{"--command-delay-ms", "2.5"} << 2.5e-3 << 1.2e-3;
    }
    void optionDelaysTheResponse() {
        QFETCH(QStringList, args);
        QFETCH(double, expected_s);
        QFETCH(double, tolerance_s);
        auto rigProc = startRig(fixedSupply(args));
        QVERIFY(rigProc.output().contains("unlike the model"));
        const Trace tr = valveStep(rigProc, 1.5, 260);
        const double shift = motionOnset_s(tr) - onsetNominal_s_;
        qInfo("%s: motion onset %.3f ms later than the nominal rig's (expected %.3f ms)", QTest::currentDataTag(),
              shift * 1e3, expected_s * 1e3);
        QVERIFY2(std::fabs(shift - expected_s) < tolerance_s, qPrintable(QString::number(shift * 1e3)));
    }

    void noiseHasTheStatedStandardDeviation() {
        // Valve centred: the plant only creeps (the internal leakage lets the load sink it), so
        // what varies from one sample to the next is the noise. One deviation per sensor, so a
        // swapped channel fails. 1500 samples: the estimate is within about 2.5 % (1 sigma) of
        // the truth, the register LSB adds 0.01 mm / sqrt(12) and 0.008 bar / sqrt(12) in
        // quadrature (< 0.1 %): 10 % allowed.
        auto rigProc = startRig(fixedSupply({"--noise-x-mm", "0.05", "--noise-p-bar", "0.3", "--noise-p2-bar", "0.6",
                                             "--noise-ps-bar", "0.1", "--seed", "7"}));
        rig::ModbusBackendConfig c;
        c.port = rigProc.port();
        c.replyTimeout_s = 1.0;
        rig::ModbusBackend b(c);
        b.activate();
        std::vector<double> x, p1, p2, ps;
        model::Measurement y;
        for (int k = 0; k < 1500; ++k) {
            QCOMPARE(b.read(0.0, y), rig::IoStatus::Ok);  // a fresh sample each time (no write before it)
            x.push_back(y.position_m);
            p1.push_back(y.p1_Pa);
            p2.push_back(y.p2_Pa);
            ps.push_back(y.ps_Pa);
        }
        b.deactivate();
        const double sx = noiseStddev(x) * 1e3, s1 = noiseStddev(p1) * 1e-5, s2 = noiseStddev(p2) * 1e-5,
                     s3 = noiseStddev(ps) * 1e-5;
        qInfo("std dev: x %.4f mm (0.05), p1 %.4f bar (0.3), p2 %.4f bar (0.6), ps %.4f bar (0.1)", sx, s1, s2, s3);
        QVERIFY2(std::fabs(sx / 0.05 - 1.0) < 0.10, qPrintable(QString::number(sx)));
        QVERIFY2(std::fabs(s1 / 0.3 - 1.0) < 0.10, qPrintable(QString::number(s1)));
        QVERIFY2(std::fabs(s2 / 0.6 - 1.0) < 0.10, qPrintable(QString::number(s2)));
        QVERIFY2(std::fabs(s3 / 0.1 - 1.0) < 0.10, qPrintable(QString::number(s3)));
    }

    void quantisationStepsAreTheStatedSize() {
        // Moving, so the position passes many levels: every reading sits on the 0.2 mm grid
        // (within half the register's 0.01 mm LSB) and neighbouring levels are one step apart;
        // the pressures sit on the 1 bar grid (LSB 250/32760 bar).
        auto rigProc = startRig(fixedSupply({"--quantise-x-mm", "0.2", "--quantise-p-bar", "1"}));
        const Trace tr = valveStep(rigProc, 1.5, 200);
        std::vector<double> levels;
        double worstX = 0.0, worstP = 0.0;
        for (const auto& y : tr.y) {
            const double q = y.position_m / 0.2e-3;
            worstX = std::max(worstX, std::fabs(q - std::round(q)) * 0.2);  // mm
            for (double p : {y.p1_Pa, y.p2_Pa, y.ps_Pa}) {
                worstP = std::max(worstP, std::fabs(p / 1e5 - std::round(p / 1e5)));  // bar
            }
            levels.push_back(std::round(q));
        }
        std::sort(levels.begin(), levels.end());
        levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
        double smallestStep = 1e9;
        for (std::size_t i = 1; i < levels.size(); ++i) smallestStep = std::min(smallestStep, levels[i] - levels[i - 1]);
        qInfo("%zu position levels, smallest step %.0f x 0.2 mm; off-grid at most %.4f mm and %.4f bar", levels.size(),
              smallestStep, worstX, worstP);
        QVERIFY2(levels.size() > 20, qPrintable(QString::number(levels.size())));
        QCOMPARE(smallestStep, 1.0);
        QVERIFY2(worstX <= 0.0051, qPrintable(QString::number(worstX)));
        QVERIFY2(worstP <= 0.0039, qPrintable(QString::number(worstP)));
    }

    void frictionLawIsThePlants_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<double>("coulomb_N");
        QTest::addColumn<double>("static_N");
        QTest::addColumn<double>("stribeck_m_s");
        QTest::addColumn<double>("viscous_N_s_m");
        QTest::newRow("model: F_c tanh(v/v_s), 50 N") << QStringList{} << 50.0 << 50.0 << 0.01 << 0.0;
        QTest::newRow("coulomb-viscous 300 N + 3000 N s/m")
            << QStringList{"--friction", "coulomb-viscous", "--friction-coulomb-n", "300", "--friction-viscous-n-s-per-m",
                           "3000"}
            << 300.0 << 300.0 << 0.01 << 3000.0;
        // At ~70 mm/s the Stribeck term of v_St 10 mm/s has died out: F_C + B_f v.
        QTest::newRow("stribeck 150/400 N, 10 mm/s, 1000 N s/m")
            << QStringList{"--friction", "stribeck", "--friction-coulomb-n", "150", "--friction-static-n", "400",
                           "--friction-stribeck-mm-s", "10", "--friction-viscous-n-s-per-m", "1000"}
            << 150.0 << 400.0 << 0.01 << 1000.0;
    }
    void frictionLawIsThePlants() {
        // In steady motion eq (4) leaves F_f = p1 A1 - p2 A2 - F_L - Bc v (m v' ~ 0): the
        // friction the rig's plant has, from its pressures and speed. Pressure LSB 0.008 bar is
        // 1 N on A1; the residual acceleration of the window ~ 5 N: 15 N + 5 % allowed.
        QFETCH(QStringList, args);
        QFETCH(double, coulomb_N);
        QFETCH(double, static_N);
        QFETCH(double, stribeck_m_s);
        QFETCH(double, viscous_N_s_m);
        auto rigProc = startRig(fixedSupply(args));
        const Trace tr = valveStep(rigProc, 1.5, 260);
        const model::PlantParams p = model::PlantParams::fromSet(model::ParameterSet());
        double sumF = 0.0, sumV = 0.0;
        int n = 0;
        for (std::size_t i = 0; i < tr.t.size(); ++i) {
            if (tr.t[i] < 0.12 || tr.t[i] > 0.2) continue;
            const auto& y = tr.y[i];
            sumF += y.p1_Pa * p.A1 - y.p2_Pa * p.A2 - p.loadForce - p.Bc * y.velocity_m_s;
            sumV += y.velocity_m_s;
            ++n;
        }
        QVERIFY(n > 30);
        const double v = sumV / n, measured = sumF / n;
        model::FrictionLaw law;
        law.replacesModel = true;
        law.coulomb_N = coulomb_N;
        law.static_N = static_N;
        law.stribeckVelocity_m_s = stribeck_m_s;
        law.viscous_N_s_m = viscous_N_s_m;
        const double expected = law.force(v, p.frictionVelocity);
        qInfo("%s: at %.1f mm/s friction %.1f N from the pressures, the law gives %.1f N", QTest::currentDataTag(),
              v * 1e3, measured, expected);
        QVERIFY2(std::fabs(measured - expected) < 15.0 + 0.05 * expected, qPrintable(QString::number(measured)));
    }

    void badOptionsAreRefusedWithExit2_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("message");
        QTest::newRow("spool lag too long") << QStringList{"--spool-lag-ms", "150"}
                                            << "--spool-lag-ms = '150' is out of range; allowed [0, 100] ms";
        QTest::newRow("negative noise") << QStringList{"--noise-x-mm", "-1"} << "--noise-x-mm = '-1' is out of range; allowed [0, 10] mm";
        QTest::newRow("pressure step too big") << QStringList{"--quantise-p-bar", "60"}
                                               << "--quantise-p-bar = '60' is out of range; allowed [0, 50] bar";
        QTest::newRow("delay not a number") << QStringList{"--command-delay-ms", "soon"} << "--command-delay-ms = 'soon'";
        QTest::newRow("unknown friction law") << QStringList{"--friction", "dahl"}
                                              << "--friction = 'dahl': unknown law; allowed: model, coulomb-viscous, stribeck";
        QTest::newRow("static below coulomb")
            << QStringList{"--friction", "stribeck", "--friction-coulomb-n", "300", "--friction-static-n", "200"}
            << "--friction-static-n = 200 N is below --friction-coulomb-n = 300 N";
        QTest::newRow("stall without time") << QStringList{"--stall-reply-ms", "5"}
                                            << "--stall-reply-ms needs --stall-at-ms";
    }
    void badOptionsAreRefusedWithExit2() {
        QFETCH(QStringList, args);
        QFETCH(QString, message);
        QProcess p;
        p.start(rigPath(), QStringList{"--listen", "127.0.0.1:0"} + args);
        QVERIFY(p.waitForFinished(10000));
        const QString err = QString::fromUtf8(p.readAllStandardError());
        QCOMPARE(p.exitCode(), 2);
        QVERIFY2(err.contains(message), qPrintable(err));
    }
};

QTEST_GUILESS_MAIN(TestUnlikeModel)
#include "tst_unlike_model.moc"
