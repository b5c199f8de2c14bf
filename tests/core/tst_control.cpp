// Controllers and VSPC (MODEL.md sections 3-4) against hand-computed values.
#include <QtTest>

#include <cmath>

#include "control/Absmc.h"
#include "control/Pid.h"
#include "control/Smc.h"
#include "control/Vspc.h"

using namespace ehss;
using control::Measurement;
using model::ReferenceSample;
using model::SupplyKind;

class TestControl : public QObject {
    Q_OBJECT
private slots:
    // Values computed by hand (python, MODEL.md Table 1 values): see each row.
    void vspcDesiredPressure_data() {
        QTest::addColumn<double>("alpha");
        QTest::addColumn<double>("xdDot");
        QTest::addColumn<double>("p1");
        QTest::addColumn<double>("p2");
        QTest::addColumn<double>("expected");
        // 10 bar + 1.2269 bar (flow) + 35.6 Pa (pipe) + 0.2 * 10 bar, eq (12)
        QTest::newRow("extend alpha 0.86") << 0.86 << 0.1 << 10e5 << 3e5 << 1322727.95;
        QTest::newRow("extend alpha 0.70") << 0.70 << 0.1 << 10e5 << 3e5 << 1385225.93;
        // 3 bar + flow through A2 + pipe + 0.05 * 3 bar, eq (14)
        QTest::newRow("retract alpha 0.86") << 0.86 << -0.15 << 10e5 << 3e5 << 367919.29;
        // at rest: p1 (1 + sigma1), eq (12) with xd' = 0
        QTest::newRow("rest") << 0.86 << 0.0 << 10e5 << 3e5 << 12e5;
    }
    void vspcDesiredPressure() {
        QFETCH(double, alpha);
        QFETCH(double, xdDot);
        QFETCH(double, p1);
        QFETCH(double, p2);
        QFETCH(double, expected);
        model::ParameterSet s;
        s.set("vspc.alpha", alpha);
        control::Vspc v(s);
        QVERIFY(std::abs(v.desiredPressure(xdDot, p1, p2, -1.0) - expected) < 0.01);
    }

    void vspcFeedGuard() {
        model::ParameterSet s;
        control::Vspc v(s);
        // retracting (xd' < 0) while the valve feeds chamber 1 (u > 0): keep ps >= 1.2 p1
        QCOMPARE(v.desiredPressure(-0.01, 30e5, 2e5, +1.0), 36e5);
        QVERIFY(v.desiredPressure(-0.01, 30e5, 2e5, -1.0) < 3e5);
        s.set("vspc.feed_guard", 0);
        control::Vspc off(s);
        QVERIFY(off.desiredPressure(-0.01, 30e5, 2e5, +1.0) < 3e5);
    }

    void supplyCommands_data() {
        QTest::addColumn<int>("supply");
        QTest::addColumn<double>("desired");
        QTest::addColumn<double>("command");
        QTest::addColumn<double>("prv");
        QTest::newRow("fixed ignores psd") << 0 << 20e5 << 50e5 << 0.0;
        QTest::newRow("vspc above floor") << 1 << 20e5 << 20e5 << 4.0;
        QTest::newRow("vspc floor") << 1 << 5e5 << 14e5 << 2.8;
        QTest::newRow("vspc saturates") << 1 << 80e5 << 50e5 << 10.0;
        QTest::newRow("ls below margin (Remark 1)") << 2 << 10e5 << 14e5 << 0.0;
        QTest::newRow("ls above margin (13)") << 2 << 24e5 << 24e5 << 2.0;
        QTest::newRow("ls saturates") << 2 << 90e5 << 64e5 << 10.0;
    }
    void supplyCommands() {
        QFETCH(int, supply);
        QFETCH(double, desired);
        QFETCH(double, command);
        QFETCH(double, prv);
        control::Vspc v{model::ParameterSet{}};
        const auto c = v.command(static_cast<SupplyKind>(supply), desired);
        QCOMPARE(c.desired_Pa, desired);
        QVERIFY(std::abs(c.command_Pa - command) < 1e-6);
        QVERIFY(std::abs(c.prv_V - prv) < 1e-12);
    }

    void projection() {
        QCOMPARE(control::projectRate(300.0, 5.0, -300.0, 300.0), 0.0);
        QCOMPARE(control::projectRate(300.0, -5.0, -300.0, 300.0), -5.0);
        QCOMPARE(control::projectRate(-300.0, -5.0, -300.0, 300.0), 0.0);
        QCOMPARE(control::projectRate(0.0, 5.0, -300.0, 300.0), 5.0);
    }

    // At rest on the reference, in the measured rest equilibrium, ABSMC starts bumplessly:
    // theta1(0) = F_L/m and the valve command is the leakage-compensating trickle only.
    void absmcBumplessStart() {
        model::ParameterSet s;
        const auto pp = model::PlantParams::fromSet(s);
        control::Absmc c(s);
        Measurement y;
        y.position_m = 0.05;
        y.ps_Pa = 14e5;
        y.p2_Pa = (14e5 - pp.loadForce / pp.A1) / (1 + pp.a);
        y.p1_Pa = 14e5 - y.p2_Pa;
        ReferenceSample r;
        r.position_m = 0.05;
        c.reset(y, r);
        QVERIFY(std::abs(c.theta1() - pp.loadForce / pp.mass) < 1e-9);
        QCOMPARE(c.theta2(), 30.0);
        const auto out = c.step(y, r, 1e-3);
        // only the leakage Ci (p1 - p2) needs making up: u of a few hundred mV at most
        QVERIFY2(std::abs(out.valve_V) < 1.0, qPrintable(QString::number(out.valve_V)));
    }

    void absmcAdaptationSign() {
        // e2 > 0 (moving faster than wanted): theta1 must decrease (eq 30)
        model::ParameterSet s;
        control::Absmc c(s);
        Measurement y;
        y.position_m = 0.2;
        y.velocity_m_s = 0.01;
        y.p1_Pa = 10e5;
        y.p2_Pa = 4e5;
        y.ps_Pa = 20e5;
        ReferenceSample r;
        r.position_m = 0.2;
        c.reset(y, r);
        const double before = c.theta1();
        c.step(y, r, 1e-3);
        QVERIFY(c.theta1() < before);
    }

    void pidAntiWindup() {
        model::ParameterSet s;
        control::Pid c(s);
        Measurement y;
        y.position_m = 0.0;
        ReferenceSample r;
        r.position_m = 0.1;  // 100 mm error: saturates at +10 V
        c.reset(y, r);
        control::ControllerOutput out;
        for (int i = 0; i < 1000; ++i) out = c.step(y, r, 1e-3);
        QCOMPARE(out.valve_V, 10.0);
        QVERIFY(out.saturated);
        QCOMPARE(out.surface, 0.0);  // the integral stayed frozen
        // once the error reverses, the controller leaves saturation immediately
        y.position_m = 0.1005;
        out = c.step(y, r, 1e-3);
        QVERIFY(out.valve_V < 0.0);
    }

    void smcAntiWindupFreezesIntegral() {
        model::ParameterSet s;
        control::Smc c(s);
        Measurement y;
        y.position_m = 0.3;  // 100 mm too far out: saturates negative
        y.p1_Pa = 10e5;
        y.p2_Pa = 4e5;
        y.ps_Pa = 14e5;
        ReferenceSample r;
        r.position_m = 0.2;
        c.reset(y, r);
        control::ControllerOutput out;
        for (int i = 0; i < 100; ++i) out = c.step(y, r, 1e-3);
        QCOMPARE(out.valve_V, -10.0);
        QCOMPARE(out.surface, 0.1);  // s = e + lambda * 0
    }

    void parseNames() {
        QCOMPARE(control::parseControllerKind("smc"), control::ControllerKind::Smc);
        QVERIFY_THROWS_EXCEPTION(model::ParameterError, control::parseControllerKind("lqr"));
    }
};

QTEST_GUILESS_MAIN(TestControl)
#include "tst_control.moc"
