// Every entry of HydraulicSystem's analytic Jacobian (MODEL.md section 1, eqs 1-4, with the
// supply states of section 2 and the spool lag of section 7) against central finite
// differences of calcDerivatives: every supply, with and without the spool state, both flow
// directions, the spool's sign equal to and opposite to the held command, the saturated spool,
// and states with a pressure drop near zero. CVODE uses this Jacobian, so a wrong entry shows
// up as slow or failing Newton iterations rather than as a wrong answer.
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

#include "model/HydraulicSystem.h"
#include "model/Parameters.h"
#include "model/PhysicalLoadSensingPump.h"

using namespace ehss;
using model::HydraulicSystem;
using model::SupplyKind;

namespace {

// Step of the central difference, per state: kStep * stateScales(), i.e. 1 Pa for a pressure,
// 1e-8 m, 1e-8 m/s, 1e-5 V for the spool and 1e-7 for the swash angle.
constexpr double kStep = 1e-5;
// Tolerance on |J_an - J_fd| / max(|J_an|, |J_fd|, floor). The central difference's truncation
// error is about (h/L)^2 relative, L the shortest length over which the model bends: the
// laminar region of the regularised root, p_eps = 1 kPa, gives (1 Pa / 1 kPa)^2 = 1e-6 at the
// most (2.5e-7 seen in the rows at dp ~ 0, 4e-9 elsewhere); the friction tanh (v_s = 5 mm/s
// against h = 1e-8 m/s) far less. Round-off in f(x+h) - f(x-h) is about 1e-16 |f| / h: for
// the chamber-pressure rows |p'| ~ 1e9 Pa/s over 2 Pa gives 5e-8 on entries of order 1e2
// (5e-10 relative), for v' ~ 1e2 m/s^2 over 2e-8 m/s about 1e-8 relative. 1e-5 is ten times
// the truncation bound, while the defect this test guards (a Q_P branch taken for a valve
// opening other than the one the flows use) is an error of order one.
constexpr double kRelTol = 1e-5;
// Entries that move f_r by less than kFloor of the largest one-scale effect in row r are
// compared absolutely at that level (their round-off, 1e-16 |f_r| / kStep per state scale,
// is 1e-11 |f_r|, far below it).
constexpr double kFloor = 1e-9;

constexpr double kNoSpool = -1e300;  // sentinel: the system has no spool state

struct Case {
    const char* name;
    double u_V;       // held valve command
    double spool_V;   // spool state, or kNoSpool
    double p1_Pa;
    double p2_Pa;
    bool checkValve;
};

// p_s = 30 bar in every state, tank 0. States sit away from the model's kinks: the end stops
// (x = 0.2 m), the check valve's clip at Q = 0, the spool's clamp at +-u_max and the swash
// plate's stops. Near-zero pressure drops appear only where the regularised root is the whole
// story: r(dp) = dp / (dp^2 + p_eps^2)^(1/4) is smooth (analytic) through dp = 0, so its
// laminar region is a fair place for finite differences, but where the check valve clips the
// flow at dp = 0 (the supply edge with the valve on) the flow has a kink there and no
// derivative, so the supply edge comes near zero only on the side where the flow is forward
// (check valve on) or with the check valve off.
constexpr Case kCases[] = {
    {"extend", 3.0, kNoSpool, 20e5, 8e5, true},
    {"retract", -2.5, kNoSpool, 20e5, 8e5, true},
    {"extend spool same sign", 3.0, 2.0, 20e5, 8e5, true},
    {"extend spool opposite sign", 3.0, -2.0, 20e5, 8e5, true},
    {"retract spool same sign", -2.5, -1.5, 20e5, 8e5, true},
    {"retract spool opposite sign", -2.5, 1.5, 20e5, 8e5, true},
    {"extend spool saturated", 8.0, 12.0, 20e5, 8e5, true},
    {"retract spool saturated", -8.0, -12.0, 20e5, 8e5, true},
    {"extend spool saturated opposite sign", 8.0, -12.0, 20e5, 8e5, true},
    {"retract spool saturated opposite sign", -8.0, 12.0, 20e5, 8e5, true},
    {"extend return edge dp=0", 3.0, kNoSpool, 20e5, 0.0, true},
    {"extend return edge dp=300Pa spool", 3.0, 2.0, 20e5, 300.0, true},
    {"retract return edge dp=0", -2.5, kNoSpool, 0.0, 8e5, true},
    {"retract return edge dp=-300Pa spool", -2.5, -1.5, -300.0, 8e5, true},
    {"extend supply edge dp=300Pa", 3.0, kNoSpool, 30e5 - 300.0, 8e5, true},
    {"retract supply edge dp=300Pa", -2.5, kNoSpool, 20e5, 30e5 - 300.0, true},
    {"extend supply edge dp=-300Pa no check valve", 3.0, kNoSpool, 30e5 + 300.0, 8e5, false},
    {"retract supply edge dp=0 no check valve spool", -2.5, -1.5, 20e5, 30e5, false},
};

struct Supply {
    const char* name;
    SupplyKind kind;
    int model;  // supply.model: 1 = physical load-sensing pump
};

constexpr Supply kSupplies[] = {
    {"fixed", SupplyKind::Fixed, 0},
    {"vspc", SupplyKind::Vspc, 0},
    {"load_sensing lumped", SupplyKind::LoadSensing, 0},
    {"load_sensing physical", SupplyKind::LoadSensing, 1},
};

}  // namespace

class TestJacobian : public QObject {
    Q_OBJECT
private slots:
    void matchesCentralDifferences_data() {
        QTest::addColumn<int>("supply");
        QTest::addColumn<int>("row");
        for (int s = 0; s < static_cast<int>(std::size(kSupplies)); ++s) {
            for (int c = 0; c < static_cast<int>(std::size(kCases)); ++c) {
                QTest::newRow(qPrintable(QString("%1: %2").arg(kSupplies[s].name, kCases[c].name))) << s << c;
            }
        }
    }

    void matchesCentralDifferences() {
        QFETCH(int, supply);
        QFETCH(int, row);
        const Supply& sup = kSupplies[supply];
        const Case& tc = kCases[row];
        const bool spool = tc.spool_V != kNoSpool;

        model::ParameterSet p;
        p.set("supply.model", sup.model);
        p.set("valve.check_valve", tc.checkValve ? 1.0 : 0.0);
        model::PlantOptions opts;
        if (spool) opts.spoolTimeConstant_s = 4e-3;
        HydraulicSystem sys(model::PlantParams::fromSet(p),
                            model::makeSupply(sup.kind, model::SupplyParams::fromSet(p)), opts);
        sys.setInputs(tc.u_V, 4.0);
        QCOMPARE(sys.hasSpoolState(), spool);

        const int n = sys.stateSize();
        std::vector<double> x = {0.2, 0.03, tc.p1_Pa, tc.p2_Pa, 30e5};
        // p_LS, compensator spool error (Pa) and swash angle inside its stops.
        if (sup.model == 1) x.insert(x.end(), {15e5, 0.3e5, 0.4});
        if (spool) x.push_back(tc.spool_V);
        QCOMPARE(static_cast<int>(x.size()), n);

        std::vector<double> J(n * n), fd(n * n), fp(n), fm(n), q(sys.quadratureSize()), scale(n);
        QCOMPARE(sys.calcJacobian(0.0, x, J), 0);
        sys.stateScales(scale);
        for (int c = 0; c < n; ++c) {
            const double h = kStep * scale[c];
            auto xp = x, xm = x;
            xp[c] += h;
            xm[c] -= h;
            QCOMPARE(sys.calcDerivatives(0.0, xp, fp, q), 0);
            QCOMPARE(sys.calcDerivatives(0.0, xm, fm, q), 0);
            for (int r = 0; r < n; ++r) fd[c * n + r] = (fp[r] - fm[r]) / (2.0 * h);
        }

        double worst = 0.0;
        QString where;
        for (int r = 0; r < n; ++r) {
            double rowEffect = 0.0;  // largest change of f_r from a one-scale move of a state
            for (int c = 0; c < n; ++c) {
                rowEffect = std::max(rowEffect, std::max(std::abs(J[c * n + r]), std::abs(fd[c * n + r])) * scale[c]);
            }
            for (int c = 0; c < n; ++c) {
                const double an = J[c * n + r], nu = fd[c * n + r];
                const double ref = std::max({std::abs(an), std::abs(nu), kFloor * rowEffect / scale[c],
                                             std::numeric_limits<double>::min()});
                const double err = std::abs(an - nu) / ref;
                if (err > worst) {
                    worst = err;
                    where = QString("d f%1 / d x%2: analytic %3, fd %4").arg(r).arg(c).arg(an, 0, 'g', 10).arg(nu, 0, 'g', 10);
                }
            }
        }
        qInfo("max relative error %.3g (%s)", worst, qPrintable(where));
        QVERIFY2(worst <= kRelTol, qPrintable(QString("relative error %1 at %2").arg(worst).arg(where)));
    }

    void stribeckFrictionSlopeMatchesCentralDifferences_data() {
        QTest::addColumn<double>("v_m_s");
        // Around the Stribeck velocity (10 mm/s), in its dip, through zero and beyond.
        for (double v : {-0.05, -0.01, -0.003, 0.0005, 0.004, 0.01, 0.02, 0.08}) {
            QTest::newRow(qPrintable(QString("v = %1 mm/s").arg(v * 1e3))) << v;
        }
    }
    void stribeckFrictionSlopeMatchesCentralDifferences() {
        // The friction law of the virtual rig's --friction stribeck (PlantOptions::friction):
        // d v' / d v of calcJacobian against central differences of calcDerivatives.
        QFETCH(double, v_m_s);
        model::ParameterSet p;
        model::PlantOptions opts;
        opts.friction = {true, 150.0, 400.0, 0.01, 1000.0};
        HydraulicSystem sys(model::PlantParams::fromSet(p),
                            model::makeSupply(model::SupplyKind::Fixed, model::SupplyParams::fromSet(p)), opts);
        sys.setInputs(3.0, 4.0);
        const int n = sys.stateSize();
        std::vector<double> x = {0.2, v_m_s, 20e5, 8e5, 30e5}, J(n * n), fp(n), fm(n), q(sys.quadratureSize());
        QCOMPARE(static_cast<int>(x.size()), n);
        QCOMPARE(sys.calcJacobian(0.0, x, J), 0);
        const double h = 1e-7;
        auto xp = x, xm = x;
        xp[model::kV] += h;
        xm[model::kV] -= h;
        QCOMPARE(sys.calcDerivatives(0.0, xp, fp, q), 0);
        QCOMPARE(sys.calcDerivatives(0.0, xm, fm, q), 0);
        const double fd = (fp[model::kV] - fm[model::kV]) / (2.0 * h);
        const double an = J[model::kV * n + model::kV];
        qInfo("d v'/d v: analytic %.8g, central difference %.8g 1/s", an, fd);
        // h = 1e-7 m/s against the law's scales (v_s = 5 mm/s): truncation ~ (h / v_s)^2 = 4e-10.
        QVERIFY2(std::abs(an - fd) <= 1e-6 * std::abs(fd), qPrintable(QString::number(an - fd)));
    }
};

QTEST_GUILESS_MAIN(TestJacobian)
#include "tst_jacobian.moc"
