// Plant physics with known answers (MODEL.md section 1): leakage decay of a blocked valve,
// steady extension speed from the orifice equation, the analytic Jacobian, and the energy
// ledger closing over a driven run.
#include <QtTest>

#include <cmath>
#include <vector>

#include "model/HydraulicSystem.h"
#include "model/Orifice.h"
#include "model/PhysicalLoadSensingPump.h"
#include "rig/SimulatedBackend.h"

using namespace ehss;
using model::HydraulicSystem;
using model::SupplyKind;

namespace {

rig::SimulatedBackendConfig config(SupplyKind supply, model::ParameterSet p, double x0,
                                   sim::IntegratorKind kind = sim::IntegratorKind::Rk4) {
    rig::SimulatedBackendConfig c;
    c.params = std::move(p);
    c.supply = supply;
    c.integrator.kind = kind;
    c.integrator.rk4Substeps = 10;
    c.integrator.relTol = 1e-8;
    c.integrator.absTolFactor = 1e-8;
    c.initialPosition_m = x0;
    return c;
}

double energyResidual(const rig::EnergyTruth& e) {
    return e.supply_J - (e.useful_J + e.metering_J + e.relief_J + e.leakage_J + e.friction_J +
                         e.compression_J + e.pilot_J + e.kinetic_J + e.stopSpring_J);
}

}  // namespace

class TestPlant : public QObject {
    Q_OBJECT
private slots:
    void signedRootIsRegularised() {
        const double pe = 1e3;
        QVERIFY(std::abs(model::signedRoot(1e6, pe) - 1e3) < 1e-3);  // sqrt far from zero
        QCOMPARE(model::signedRoot(-4e6, pe), -model::signedRoot(4e6, pe));
        QCOMPARE(model::signedRoot(0.0, pe), 0.0);
        // slope against a central difference
        for (double dp : {-1e5, -500.0, 0.0, 300.0, 2e6}) {
            const double h = 1e-3 * std::max(1.0, std::abs(dp));
            const double fd = (model::signedRoot(dp + h, pe) - model::signedRoot(dp - h, pe)) / (2 * h);
            QVERIFY(std::abs(fd - model::signedRootSlope(dp, pe)) < 1e-6 * std::abs(fd) + 1e-12);
        }
    }

    // Valve closed, Coulomb friction off: fluid leaks across the piston while the force
    // balance A1 p1 - A2 p2 = F_L holds quasi-statically. Then dp/dt = -k dp with
    // k = beta Ci (A1 - A2)^2 / (V1 A2^2 + V2 A1^2), and the final state is p1 = p2 = F_L/(A1-A2).
    void blockedValveLeakageDecay() {
        model::ParameterSet p;
        p.set("plant.coulomb_friction", 0.0);
        rig::SimulatedBackend b(config(SupplyKind::Fixed, p, 0.05));
        b.activate();
        const auto& pp = b.system().plantParams();
        const double V1 = pp.volume1(0.05), V2 = pp.volume2(0.05);
        const double k = pp.beta * pp.Ci * std::pow(pp.A1 - pp.A2, 2) /
                         (V1 * pp.A2 * pp.A2 + V2 * pp.A1 * pp.A1);
        model::Measurement y;
        QCOMPARE(b.read(0.0, y), rig::IoStatus::Ok);
        const double dp0 = y.p1_Pa - y.p2_Pa;
        b.write({0.0, 0.0, true});
        for (double t : {0.01, 0.03, 0.06}) {
            QCOMPARE(b.read(t, y), rig::IoStatus::Ok);
            const double ratio = (y.p1_Pa - y.p2_Pa) / dp0;
            // 2 %: the piston moves (V1, V2 change by < 1 %) and the fast hydraulic-mechanical
            // mode rings lightly on top of the quasi-static decay.
            QVERIFY2(std::abs(ratio - std::exp(-k * t)) < 0.02,
                     qPrintable(QString("t=%1 ratio=%2 expected=%3").arg(t).arg(ratio).arg(std::exp(-k * t))));
        }
        QCOMPARE(b.read(1.0, y), rig::IoStatus::Ok);
        const double pEq = pp.loadForce / (pp.A1 - pp.A2);
        QVERIFY(std::abs(y.p1_Pa - pEq) < 0.01 * pEq);
        QVERIFY(std::abs(y.p2_Pa - pEq) < 0.01 * pEq);
        QVERIFY(std::abs(y.velocity_m_s) < 1e-6);
    }

    // Constant opening from a fixed supply, no leakage: at steady speed
    //   c u sqrt(ps - p1) = A1 v,  c u sqrt(p2) = A2 v,  A1 p1 - A2 p2 = F_L + Bc v + F_c tanh(v/v_s)
    void steadyExtensionSpeed_data() {
        QTest::addColumn<double>("u");
        QTest::newRow("u=1V") << 1.0;
        QTest::newRow("u=2V") << 2.0;
        QTest::newRow("u=4V") << 4.0;
    }
    void steadyExtensionSpeed() {
        QFETCH(double, u);
        model::ParameterSet p;
        p.set("plant.leakage_internal", 0.0);
        rig::SimulatedBackend b(config(SupplyKind::Fixed, p, 0.02));
        b.activate();
        const auto& pp = b.system().plantParams();
        const double ps = p.get("supply.p_fix");
        auto residual = [&](double v) {
            const double p1 = ps - std::pow(pp.A1 * v / (pp.c * u), 2);
            const double p2 = std::pow(pp.A2 * v / (pp.c * u), 2);
            return pp.A1 * p1 - pp.A2 * p2 - pp.loadForce - pp.Bc * v -
                   pp.coulombForce * std::tanh(v / pp.frictionVelocity);
        };
        double lo = 0.0, hi = 2.0;
        for (int i = 0; i < 200; ++i) {
            const double mid = 0.5 * (lo + hi);
            (residual(mid) > 0 ? lo : hi) = mid;
        }
        const double vExpected = 0.5 * (lo + hi);
        model::Measurement y;
        b.write({u, 0.0, true});
        const double tEnd = std::min(0.5, 0.25 / vExpected);  // stay inside the stroke
        QCOMPARE(b.read(tEnd, y), rig::IoStatus::Ok);
        // 0.2 %: the transient (time constant ~ 10 ms) has died out; the rest is the
        // regularisation of the root near zero (p_eps = 1 kPa) on the return edge.
        QVERIFY2(std::abs(y.velocity_m_s - vExpected) < 2e-3 * vExpected,
                 qPrintable(QString("v=%1 expected=%2").arg(y.velocity_m_s).arg(vExpected)));
    }

    void jacobianMatchesFiniteDifferences_data() {
        QTest::addColumn<int>("supply");
        QTest::addColumn<double>("u");
        QTest::addColumn<double>("x");
        QTest::addColumn<int>("physical");  // physical load-sensing pump (4 supply states)
        QTest::addColumn<double>("spool");  // spool state in V; NaN = no spool state
        const double none = std::nan("");
        QTest::newRow("fixed extend") << 0 << 3.0 << 0.2 << 0 << none;
        QTest::newRow("vspc retract") << 1 << -2.5 << 0.1 << 0 << none;
        QTest::newRow("ls extend") << 2 << 6.0 << 0.3 << 0 << none;
        QTest::newRow("ls retract at stop") << 2 << -1.0 << -1e-5 << 0 << none;
        QTest::newRow("physical ls extend") << 2 << 6.0 << 0.3 << 1 << none;
        QTest::newRow("physical ls retract") << 2 << -2.5 << 0.1 << 1 << none;
        QTest::newRow("fixed extend spool lag") << 0 << 3.0 << 0.2 << 0 << 2.0;
        QTest::newRow("vspc spool reversing") << 1 << -2.5 << 0.1 << 0 << 1.5;
        QTest::newRow("physical ls spool retract") << 2 << -4.0 << 0.25 << 1 << -3.0;
    }
    void jacobianMatchesFiniteDifferences() {
        QFETCH(int, supply);
        QFETCH(double, u);
        QFETCH(double, x);
        QFETCH(int, physical);
        QFETCH(double, spool);
        model::ParameterSet p;
        p.set("supply.model", physical);
        model::PlantOptions opts;
        if (!std::isnan(spool)) opts.spoolTimeConstant_s = 4e-3;
        HydraulicSystem sys(model::PlantParams::fromSet(p),
                            model::makeSupply(static_cast<SupplyKind>(supply), model::SupplyParams::fromSet(p)),
                            opts);
        sys.setInputs(u, 4.0);
        const int n = sys.stateSize();
        std::vector<double> s = {x, 0.03, 20e5, 8e5, 30e5};
        // p_LS, compensator spool (Pa) and swash angle away from its stops.
        if (physical) s.insert(s.end(), {15e5, 0.3e5, 0.4});
        if (!std::isnan(spool)) s.push_back(spool);
        QCOMPARE(static_cast<int>(s.size()), n);
        std::vector<double> J(n * n), f0(n), f1(n), q(sys.quadratureSize());
        QCOMPARE(sys.calcJacobian(0, s, J), 0);
        std::vector<double> scale(n);
        sys.stateScales(scale);
        for (int c = 0; c < n; ++c) {
            auto sp = s, sm = s;
            const double h = 1e-4 * scale[c];
            sp[c] += h;
            sm[c] -= h;
            sys.calcDerivatives(0, sp, f1, q);
            sys.calcDerivatives(0, sm, f0, q);
            for (int r = 0; r < n; ++r) {
                const double fd = (f1[r] - f0[r]) / (2 * h);
                const double an = J[c * n + r];
                QVERIFY2(std::abs(fd - an) <= 1e-4 * std::abs(fd) + 1e-6 * (1 + std::abs(an)),
                         qPrintable(QString("d f%1 / d x%2: analytic %3, fd %4").arg(r).arg(c).arg(an).arg(fd)));
            }
        }
    }

    // Drive the plant with a varying valve and PRV command on each supply: the ledger
    // supply = useful + metering + relief + leakage + friction + compression + pilot + KE +
    // stop spring must close to the integration error.
    void energyBalanceCloses_data() {
        QTest::addColumn<int>("supply");
        QTest::addColumn<int>("integrator");
        QTest::addColumn<int>("physical");  // physical load-sensing pump
        QTest::addColumn<int>("nonideal");  // spool lag, profile factors, sine load
        for (int s = 0; s < 3; ++s) {
            for (int i = 0; i < 2; ++i) {
                QTest::newRow(qPrintable(QString("%1 %2").arg(model::supplyName(static_cast<SupplyKind>(s)))
                                             .arg(i ? "cvode" : "rk4")))
                    << s << i << 0 << 0;
            }
        }
        QTest::newRow("physical load_sensing rk4") << 2 << 0 << 1 << 0;
        QTest::newRow("physical load_sensing cvode") << 2 << 1 << 1 << 0;
        QTest::newRow("physical load_sensing nonideal rk4") << 2 << 0 << 1 << 1;
        QTest::newRow("vspc nonideal cvode") << 1 << 1 << 0 << 1;
    }
    void energyBalanceCloses() {
        QFETCH(int, supply);
        QFETCH(int, integrator);
        QFETCH(int, physical);
        QFETCH(int, nonideal);
        model::ParameterSet p;
        p.set("supply.model", physical);
        if (nonideal) {
            model::applyProfile(p, model::PlantProfile::Nonideal);
            p.set("load.profile", 2);
            p.set("load.amplitude", 300.0);
            p.set("load.frequency", 1.5);
        }
        rig::SimulatedBackend b(config(static_cast<SupplyKind>(supply), p, 0.2,
                                       integrator ? sim::IntegratorKind::Cvode : sim::IntegratorKind::Rk4));
        b.activate();
        model::Measurement y;
        for (int k = 0; k < 3000; ++k) {
            const double t = k * 1e-3;
            QVERIFY2(b.read(t, y) == rig::IoStatus::Ok, b.lastError());
            // open-loop drive that reverses and runs into the end stop at 0 near the end
            const double u = t < 2.0 ? 3.0 * std::sin(2 * M_PI * 0.7 * t) : -2.0;
            b.write({u, 3.0 + 2.0 * std::sin(2 * M_PI * 1.3 * t), true});
        }
        QCOMPARE(b.read(3.0, y), rig::IoStatus::Ok);
        const auto& e = *b.truth();
        QVERIFY(e.supply_J > 100.0);
        QVERIFY(e.metering_J > 0.0 && e.leakage_J > 0.0 && e.friction_J > 0.0);
        // Integration error only: relative 1e-5 of the supply energy.
        QVERIFY2(std::abs(energyResidual(e)) < 1e-5 * e.supply_J,
                 qPrintable(QString("residual %1 J of %2 J").arg(energyResidual(e)).arg(e.supply_J)));
        if (supply == 2) QCOMPARE(e.relief_J, 0.0);  // a load-sensing pump has no overflow
        if (physical) QVERIFY(e.pilot_J > 0.0);      // throttle and PRV take their share
    }

    // supply.pressure_deficit (a pump or relief-valve fault, set at run time as the virtual
    // rig does): valve closed, u_rv = 4 V, each supply settles 5 bar below its healthy
    // pressure (fixed p_fix = 50 bar, vspc k_rv u_rv = 20 bar, load_sensing p_m + k_rv u_rv =
    // 34 bar, lumped and physical); healthy again once the deficit is set back to 0.
    void pressureDeficitLowersEverySupply_data() {
        QTest::addColumn<int>("supply");
        QTest::addColumn<double>("physical");
        QTest::addColumn<double>("healthy_bar");
        QTest::newRow("fixed") << 0 << 0.0 << 50.0;
        QTest::newRow("vspc") << 1 << 0.0 << 20.0;
        QTest::newRow("load_sensing") << 2 << 0.0 << 34.0;
        QTest::newRow("load_sensing physical") << 2 << 1.0 << 34.0;
    }
    void pressureDeficitLowersEverySupply() {
        QFETCH(int, supply);
        QFETCH(double, physical);
        QFETCH(double, healthy_bar);
        model::ParameterSet p;
        p.set("supply.model", physical);
        rig::SimulatedBackend b(config(static_cast<SupplyKind>(supply), p, 0.05));
        b.activate();
        model::Measurement y;
        b.write({0.0, 4.0, true});
        QCOMPARE(b.read(0.5, y), rig::IoStatus::Ok);
        // 1 %: the physical pump regulates its margin through a spool with a finite gain.
        QVERIFY2(std::abs(y.ps_Pa - healthy_bar * 1e5) < 0.01 * healthy_bar * 1e5, qPrintable(QString::number(y.ps_Pa)));
        p.set("supply.pressure_deficit", 5e5);
        b.setParameters(p);
        QCOMPARE(b.read(1.0, y), rig::IoStatus::Ok);
        QVERIFY2(std::abs(y.ps_Pa - (healthy_bar - 5.0) * 1e5) < 0.01 * healthy_bar * 1e5,
                 qPrintable(QString::number(y.ps_Pa)));
        p.set("supply.pressure_deficit", 0.0);
        b.setParameters(p);
        QCOMPARE(b.read(1.5, y), rig::IoStatus::Ok);
        QVERIFY2(std::abs(y.ps_Pa - healthy_bar * 1e5) < 0.01 * healthy_bar * 1e5, qPrintable(QString::number(y.ps_Pa)));
    }

    void endStopHoldsThePiston() {
        model::ParameterSet p;
        p.set("plant.leakage_internal", 0.0);  // no flow at all once the piston is stopped
        rig::SimulatedBackend b(config(SupplyKind::Fixed, p, 0.38));
        b.activate();
        model::Measurement y;
        b.write({5.0, 0.0, true});
        QCOMPARE(b.read(1.0, y), rig::IoStatus::Ok);
        const double L = p.get("plant.stroke");
        QVERIFY(y.position_m > L - 1e-3 && y.position_m < L + 1e-3);  // stiff contact
        QVERIFY(std::abs(y.velocity_m_s) < 1e-3);
        QVERIFY(std::abs(y.p1_Pa - p.get("supply.p_fix")) < 0.5e5);  // flow stopped: p1 -> ps
    }

    void rejectsInitialPositionOutsideStroke() {
        model::ParameterSet p;
        QVERIFY_THROWS_EXCEPTION(model::ParameterError,
                                 rig::SimulatedBackend(config(SupplyKind::Fixed, p, 0.5)));
    }
};

QTEST_GUILESS_MAIN(TestPlant)
#include "tst_plant.moc"
