// The shadow twin and its residual monitor (core/rig) beside a simulated rig: the twin of a
// perfect model has (almost) no residual and raises no alarm; plant faults started at t = 5 s
// (internal leakage, a transmitter offset, a supply deficit) raise their alarm within 2 s, on
// the affected signal, with causes that tell them apart.
#include <QtTest>

#include <cmath>
#include <functional>
#include <numbers>

#include <QTemporaryDir>

#include "experiment/Experiment.h"
#include "experiment/ExperimentRunner.h"
#include "experiment/SignalCatalogue.h"
#include "io/Recorder.h"
#include "io/Recording.h"
#include "rig/ResidualMonitor.h"
#include "rig/ShadowTwin.h"
#include "rig/SimulatedBackend.h"

using namespace ehss;

namespace {

struct Outcome {
    rig::ResidualStats stats;
    std::vector<rig::TwinAlarm> alarms;
};

// 10 s of a proportional position loop on a simulated rig (the rig), the twin beside it.
// fault(t, rigParams, measurement) may change the rig's parameters (returns true when it did)
// and the measurement the twin sees; twinSees(t, measurement) false: the twin gets no reading
// at this tick (a communication loss), and may change what it gets.
Outcome runWithTwin(model::SupplyKind supply,
                    const std::function<bool(double, model::ParameterSet&, model::Measurement&)>& fault = {},
                    const std::function<bool(double, model::Measurement&)>& twinSees = {}) {
    model::ParameterSet params;
    rig::SimulatedBackendConfig bc;
    bc.params = params;
    bc.supply = supply;
    rig::SimulatedBackend plant(bc);
    plant.activate();
    rig::TwinConfig tc;
    tc.params = params;
    tc.supply = supply;
    tc.hardware = false;
    rig::ShadowTwin twin(tc);
    rig::ResidualMonitor monitor;
    model::ParameterSet rigParams = params;
    const double dt = params.get("control.sample_time");
    for (int k = 0; k < 10000; ++k) {
        const double t = k * dt;
        model::Measurement y;
        if (plant.read(t, y) != rig::IoStatus::Ok) break;
        if (fault && fault(t, rigParams, y)) plant.setParameters(rigParams);
        model::Measurement seen = y;
        if (!twinSees || twinSees(t, seen)) monitor.update(t, twin.observe(seen), dt);
        const double xd = 0.1 + 0.05 * std::sin(2.0 * std::numbers::pi * 0.5 * t);
        const double u = std::clamp(400.0 * (xd - y.position_m), -10.0, 10.0);
        const model::ActuatorCommands cmd{u, supply == model::SupplyKind::Fixed ? 0.0 : 5.0, true};
        plant.write(cmd);
        twin.command(cmd);
    }
    Outcome o;
    o.stats = monitor.stats();
    for (std::size_t i = 0; i < monitor.alarmCount(); ++i) o.alarms.push_back(monitor.alarm(i));
    return o;
}

void report(const char* what, const Outcome& o) {
    qInfo("%s: residual RMS x %.3g m, v %.3g m/s, p1 %.3g Pa, p2 %.3g Pa, ps %.3g Pa; %zu alarms", what,
          o.stats.rms(0), o.stats.rms(1), o.stats.rms(2), o.stats.rms(3), o.stats.rms(4), o.alarms.size());
    for (const auto& a : o.alarms) {
        qInfo("  %s at %.3f s: %.3g against %.3g (%s)", rig::twinSignalName(a.signal), a.t_s, a.statistic, a.threshold,
              a.cause);
    }
}

}  // namespace

class TestTwin : public QObject {
    Q_OBJECT
private slots:
    void perfectModelHasNoResidual_data() {
        QTest::addColumn<int>("supply");
        QTest::newRow("fixed") << static_cast<int>(model::SupplyKind::Fixed);
        QTest::newRow("vspc") << static_cast<int>(model::SupplyKind::Vspc);
        QTest::newRow("load_sensing") << static_cast<int>(model::SupplyKind::LoadSensing);
    }
    void perfectModelHasNoResidual() {
        QFETCH(int, supply);
        const auto o = runWithTwin(static_cast<model::SupplyKind>(supply));
        report("clean", o);
        QVERIFY(o.alarms.empty());
        for (std::size_t i = 2; i < rig::kTwinSignals; ++i) QVERIFY2(o.stats.maxAbs[i] < 1.0, qPrintable(QString::number(i)));
        // The position integrates the measured velocity by the trapezoidal rule: its error
        // (jerk dt^3 / 12 a tick, held by the 1 s position correction; largest in the loop's
        // start-up transient, 1.44 um on the load-sensing lane) is below 1 % of the default band.
        QVERIFY2(o.stats.maxAbs[0] < 0.01 * rig::MonitorConfig{}.threshold[0], qPrintable(QString::number(o.stats.maxAbs[0])));
    }

    // Each cause with a fault that produces it, and what it must not be called. The first
    // alarm on any signal is the one an operator reads: its cause is decided on the evidence of
    // every residual over the evidence window, so a leak first seen in the motion is still a
    // leak, and pressures pushed apart (a load) are not taken for a leak.
    void faultsAreDetectedAndToldApart_data() {
        QTest::addColumn<QString>("fault");
        QTest::addColumn<QString>("cause");
        QTest::addColumn<QString>("mustNot");
        QTest::newRow("leakage x20") << "leakage" << "internal leakage up" << "transmitter";
        QTest::newRow("p1 offset 3 bar") << "offset_p1" << "p1 transmitter drift" << "leakage";
        QTest::newRow("p2 offset -3 bar") << "offset_p2" << "p2 transmitter drift" << "leakage";
        QTest::newRow("x offset 1 mm") << "offset_x" << "position transmitter drift" << "leakage";
        QTest::newRow("supply deficit 10 bar") << "deficit" << "pump or PRV fault" << "leakage";
        QTest::newRow("load +3 kN") << "load" << "a load force the twin does not have" << "leakage";
        QTest::newRow("worn spool, flow gain 0.5") << "flow_gain" << "valve flow gain" << "transmitter";
    }
    void faultsAreDetectedAndToldApart() {
        QFETCH(QString, fault);
        QFETCH(QString, cause);
        QFETCH(QString, mustNot);
        bool applied = false;
        const auto o = runWithTwin(model::SupplyKind::LoadSensing, [&](double t, model::ParameterSet& p, model::Measurement& y) {
            if (t < 5.0) return false;
            if (fault == "offset_p1") y.p1_Pa += 3e5;
            if (fault == "offset_p2") y.p2_Pa -= 3e5;
            if (fault == "offset_x") y.position_m += 1e-3;
            if (fault.startsWith("offset") || applied) return false;
            applied = true;
            if (fault == "leakage") p.set("plant.leakage_internal", 20.0 * p.get("plant.leakage_internal"));
            else if (fault == "load") p.set("plant.load_force", p.get("plant.load_force") + 3000.0);
            else if (fault == "flow_gain") p.set("profile.flow_gain_factor", 0.5);
            else p.set("supply.p_margin", p.get("supply.p_margin") - 1e6);
            return true;
        });
        report(qPrintable(fault), o);
        QVERIFY2(!o.alarms.empty(), "no alarm");
        const rig::TwinAlarm& a = o.alarms.front();
        QVERIFY2(a.t_s >= 5.0 && a.t_s < 7.0, qPrintable(QString::number(a.t_s)));
        QVERIFY2(QString(a.cause).contains(cause), a.cause);
        for (const auto& other : o.alarms) {
            QVERIFY(other.t_s >= 5.0);  // nothing before the fault
            QVERIFY2(!QString(other.cause).contains(mustNot), other.cause);
        }
    }

    // The monitor judges on loop time: an alarm's cause is read classify_s of loop time after
    // its crossing even while the run is held (rows not judged, the experiment clock stopped),
    // and those rows change no statistic. Known answer: a p1 residual of 3 bar (threshold 2 bar)
    // from 1 s crosses after 0.147 s (the moving RMS of a step, 3 bar sqrt(1 - e^(-t / 0.25 s))
    // > 2 bar from t = 0.25 s ln(9/5)); a hold from 1.3 s: the alarm still rises at the crossing + 0.4 s of loop time,
    // with the crossing's experiment time, and the moving RMS is what it was at the hold.
    void causeIsReadOnLoopTimeThroughAHold() {
        rig::ResidualMonitor monitor;
        rig::TwinSample s;
        s.valid = true;
        const double dt = 1e-3;
        double crossedLoop = -1.0, crossedExperiment = -1.0, rmsAtHold = 0.0;
        for (int k = 1; k <= 3000; ++k) {
            const double loop = k * dt;
            const bool held = loop >= 1.3;
            const double experiment = held ? 1.3 : loop;
            s.residual = {0.0, 0.0, loop >= 1.0 ? 3e5 : 0.0, 0.0, 0.0};
            if (loop >= 1.3 - 1e-9 && loop < 1.3 + 0.5e-3) rmsAtHold = monitor.movingRms()[2];
            monitor.update(rig::TwinTick{loop, experiment, dt, !held}, s);
            if (crossedLoop < 0.0 && monitor.movingRms()[2] > 2e5) {
                crossedLoop = loop;
                crossedExperiment = experiment;
            }
            if (held) QCOMPARE(monitor.movingRms()[2], rmsAtHold);
            if (loop < crossedLoop + 0.4 - 1e-9 || crossedLoop < 0.0) QCOMPARE(monitor.alarmCount(), std::size_t{0});
        }
        QVERIFY2(crossedLoop > 1.14 && crossedLoop < 1.16, qPrintable(QString::number(crossedLoop)));
        QCOMPARE(monitor.alarmCount(), std::size_t{1});
        const rig::TwinAlarm& a = monitor.alarm(0);
        QCOMPARE(a.t_s, crossedExperiment);
        QVERIFY2(QString(a.cause).contains("p1 transmitter drift"), a.cause);
    }

    // Irregular ticks give no residual, and a gap of readings (a communication loss) re-anchors
    // the twin (the monitor settles again) instead of integrating across it.
    void irregularTicksAndGaps() {
        rig::TwinConfig tc;
        tc.supply = model::SupplyKind::LoadSensing;
        rig::ShadowTwin twin(tc);
        model::Measurement y{0.0, 0.1, 0.0, 20e5, 10e5, 34e5};
        twin.reset(y);
        auto at = [&](double t) {
            y.t_s = t;
            return twin.observe(y);
        };
        // Anchoring: set to the readings until 10 ticks in a row were regular (the first
        // interval after the anchor counts as irregular).
        for (int k = 1; k <= 11; ++k) {
            const auto s = at(0.001 * k);
            QVERIFY2(!s.valid && s.reanchored, qPrintable(QString::number(k)));
        }
        QVERIFY(at(0.012).valid);
        const auto late = at(0.0145);  // 2.5 ms: irregular
        QVERIFY(!late.valid && !late.reanchored);
        QVERIFY(!at(0.0155).valid);  // after an irregular one
        QVERIFY(at(0.0165).valid);
        const auto gap = at(0.5);  // no reading for 0.48 s
        QVERIFY(!gap.valid && gap.reanchored);
        for (int k = 1; k <= 11; ++k) QVERIFY(at(0.5 + 0.001 * k).reanchored);
        QVERIFY(at(0.512).valid);
        // An irregular tick inside the window starts its count again.
        twin.reset(y);
        for (int k = 1; k <= 5; ++k) QVERIFY(at(0.512 + 0.001 * k).reanchored);
        QVERIFY(at(0.5195).reanchored);  // 2.5 ms
        for (int k = 1; k <= 11; ++k) QVERIFY(at(0.5195 + 0.001 * k).reanchored);
        QVERIFY(at(0.5315).valid);
    }

    // A stalled rig (or loop) ends a gap with a reading older than its time stamp. Known
    // answer: the twin of a perfect model, no reading from 2.000 s to 2.030 s (30 ticks: a gap),
    // then at 2.030 s the rig's values of 2.008 s (22 ms stale, at about 0.16 m/s: 3.5 mm of
    // position), then fresh ones: the anchoring window forgets the stale anchor, no alarm, and
    // the position residual after it stays within the clean run's.
    void staleReadingAfterAGapIsNoOffset() {
        model::Measurement stale{};
        double vAtGap = 0.0;
        const auto o = runWithTwin(model::SupplyKind::LoadSensing, {}, [&](double t, model::Measurement& y) {
            if (std::abs(t - 2.008) < 1e-7) stale = y;
            if (t >= 2.0 - 1e-7 && t < 2.030 - 1e-7) return false;
            if (std::abs(t - 2.030) < 1e-7) {
                vAtGap = y.velocity_m_s;
                const double stamp = y.t_s;
                y = stale;
                y.t_s = stamp;
            }
            return true;
        });
        report("stale reading after a gap", o);
        const double band = rig::MonitorConfig{}.threshold[0];
        QVERIFY2(std::abs(vAtGap) * 0.022 > 10 * band, "the stale anchor would be a position offset well above the band");
        QVERIFY(o.alarms.empty());
        QVERIFY2(o.stats.maxAbs[0] < 0.2 * band, qPrintable(QString::number(o.stats.maxAbs[0])));
    }

    // A run with a twin carries the residuals in its samples (flag kSampleTwin on every tick but
    // the first 12 of a lane: the anchoring window; tick 0 reads at the time of start()'s
    // anchoring read, an irregular interval, tick 1 follows it, then 10 regular ones) and records
    // them: the recording's header says "twin": true, each lane has the r_* columns, and they
    // read back as written (the twin of a simulated lane: about 0).
    void twinRunRecordsItsResiduals() {
        QTemporaryDir dir;
        const std::string path = dir.filePath("twin.csv").toStdString();
        experiment::RunnerConfig cfg;
        cfg.experiment = experiment::makeBuiltinExperiment("harmonic");
        cfg.experiment.duration_s = 2.0;
        cfg.params = cfg.experiment.applyTo(model::ParameterSet{});
        cfg.experiment.overrides.clear();
        cfg.supplies = {model::SupplyKind::Vspc, model::SupplyKind::LoadSensing};
        cfg.twin.enabled = true;
        struct Collect : experiment::SampleSink {
            std::size_t twinTicks = 0, ticks = 0;
            double maxP1 = 0.0;
            void onSample(const experiment::Sample& s) noexcept override {
                ++ticks;
                if (s.flags & experiment::kSampleTwin) ++twinTicks;
                maxP1 = std::max(maxP1, std::abs(s.rp1_Pa));
            }
        } collect;
        {
            io::Recorder rec(path, io::recordingInfo(cfg, cfg.params, "reference"));
            const auto res = experiment::runSimulation(cfg, sim::IntegratorConfig{}, {&rec, &collect});
            QVERIFY2(res.ok, res.error.c_str());
            QVERIFY(res.lanes[1].twin);
            rec.close();
        }
        QCOMPARE(collect.ticks, std::size_t{2 * 2000});
        QCOMPARE(collect.twinTicks, collect.ticks - 2 * 12);
        QVERIFY2(collect.maxP1 < 1.0, qPrintable(QString::number(collect.maxP1)));
        std::size_t rows = 0, flagged = 0;
        double maxPs = 0.0;
        const auto r = io::readRecordingSamples(path, [&](std::span<const experiment::Sample> lanes) {
            ++rows;
            for (const auto& s : lanes) {
                if (s.flags & experiment::kSampleTwin) ++flagged;
                maxPs = std::max(maxPs, std::abs(s.rps_Pa));
            }
        });
        QVERIFY(r.info.twin);
        QVERIFY(r.header.at("twin").get<bool>());
        QCOMPARE(r.columns.size(), io::recordingRowWidth(2, true));
        QVERIFY(std::find(r.columns.begin(), r.columns.end(), "load_sensing.r_ps_Pa") != r.columns.end());
        QCOMPARE(rows, std::size_t{2000});
        QCOMPARE(flagged, std::size_t{2 * 1988});
        QVERIFY(maxPs < 1.0);
    }
};

QTEST_GUILESS_MAIN(TestTwin)
#include "tst_twin.moc"
