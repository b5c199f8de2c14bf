// Rig calibration (core/calibrate) on the simulated backend: a known truth recovered from a
// recording, a parameter the experiment cannot excite flagged, results independent of the
// number of jobs, and every bad input of ehss-cli fit (exit 2 naming the file or key) and a
// fit that does not converge (exit 1 with the best point and the reason).
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>

#include "CliProcess.h"
#include "calibrate/Calibration.h"
#include "calibrate/FitWindows.h"
#include "experiment/Experiment.h"
#include "experiment/ExperimentRunner.h"
#include "io/Recorder.h"
#include "io/Recording.h"

using namespace ehss;

namespace {

const std::map<std::string, double> kTruth = {
    {"plant.bulk_modulus", 0.75e9},    // nominal 1e9: -25 %
    {"valve.flow_gain", 1.1e-6},       // nominal 8.8e-7: +25 %
    {"plant.coulomb_friction", 65.0},  // nominal 50: +30 %
    {"plant.load_force", 800.0},       // nominal 1000: -20 %
};

// A recording of `experiment` on one simulated lane with the truth's parameters.
void record(const std::string& path, const std::string& experiment, model::SupplyKind supply, double duration_s = 0) {
    experiment::RunnerConfig cfg;
    cfg.experiment = experiment::makeBuiltinExperiment(experiment);
    if (duration_s > 0) cfg.experiment.duration_s = duration_s;
    cfg.params = cfg.experiment.applyTo(model::ParameterSet{});
    cfg.experiment.overrides.clear();
    for (const auto& [k, v] : kTruth) cfg.params.set(k, v);
    cfg.supplies = {supply};
    const io::RecordingInfo info = io::recordingInfo(cfg, cfg.params, "reference");
    io::Recorder rec(path, info);
    sim::IntegratorConfig ic;
    QVERIFY(experiment::runSimulation(cfg, ic, {&rec}).ok);
    rec.close();
}

// Collects one lane's samples of a simulated run.
class Collect : public experiment::SampleSink {
public:
    void onSample(const experiment::Sample& s) noexcept override { samples.push_back(s); }
    std::vector<experiment::Sample> samples;
};

// A 3 s harmonic run on the load-sensing lane with the truth's parameters, as its samples.
std::vector<experiment::Sample> truthSamples(io::RecordingInfo& info) {
    experiment::RunnerConfig cfg;
    cfg.experiment = experiment::makeBuiltinExperiment("harmonic");
    cfg.experiment.duration_s = 3.0;
    cfg.params = cfg.experiment.applyTo(model::ParameterSet{});
    cfg.experiment.overrides.clear();
    for (const auto& [k, v] : kTruth) cfg.params.set(k, v);
    cfg.supplies = {model::SupplyKind::LoadSensing};
    info = io::recordingInfo(cfg, cfg.params, "reference");
    Collect c;
    if (!experiment::runSimulation(cfg, sim::IntegratorConfig{}, {&c}).ok) return {};
    return c.samples;
}

void writeLane(const std::string& path, const io::RecordingInfo& info, const std::vector<experiment::Sample>& lane) {
    const std::vector<std::span<const experiment::Sample>> lanes{lane};
    io::writeRecording(path, info, lanes);
}

// Rows from t0 to t1 (experiment time, t0 <= t < t1).
template <typename F>
void forRows(std::vector<experiment::Sample>& lane, double t0, double t1, F f) {
    for (auto& s : lane) {
        if (s.t_s >= t0 - 1e-9 && s.t_s < t1 - 1e-9) f(s);
    }
}

calibrate::FitOptions nominalOptions() {
    calibrate::FitOptions o;
    const model::ParameterSet nominal;
    o.base = nominal;
    for (const auto& [k, v] : kTruth) o.parameters.push_back(calibrate::parseFitParameter(k, nominal));
    return o;
}

}  // namespace

class TestCalibrate : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        record(path("harmonic.mat"), "harmonic", model::SupplyKind::Vspc);
        record(path("short.csv"), "harmonic", model::SupplyKind::LoadSensing, 3.0);
    }

    // The fit from the nominal model recovers the truth the recording was made with, each value
    // inside its interval; the end-stop stiffness (never reached) is flagged, not returned as a
    // confident number.
    void recoversAKnownTruth() {
        const auto rec = calibrate::loadFitRecording(path("harmonic.mat"));
        QCOMPARE(rec.lanes.size(), std::size_t{1});
        QCOMPARE(rec.lanes[0].supply, model::SupplyKind::Vspc);
        auto o = nominalOptions();
        o.parameters.push_back(calibrate::parseFitParameter("plant.end_stop_stiffness", o.base));
        std::size_t progressCalls = 0;
        const auto r = calibrate::fit({rec}, o, nullptr, [&](const calibrate::FitProgress&) { ++progressCalls; });
        QVERIFY2(r.converged, r.reason.c_str());
        QVERIFY(progressCalls >= r.evaluations - 1);
        QVERIFY(r.costAfter < 1e-6 * r.costBefore);
        for (const auto& p : r.parameters) {
            qInfo("%s: %.6g [%.6g, %.6g] %s", p.key.c_str(), p.value, p.ci95Lo, p.ci95Hi, p.note.c_str());
            if (p.key == "plant.end_stop_stiffness") {
                QVERIFY(!p.identifiable);
                QVERIFY(p.note.find("not identifiable") != std::string::npos);
                continue;
            }
            const double truth = kTruth.at(p.key);
            QVERIFY2(std::abs(p.value / truth - 1.0) < 0.01, p.key.c_str());
            QVERIFY2(p.identifiable && p.ci95Lo <= truth * (1 + 1e-6) && truth * (1 - 1e-6) <= p.ci95Hi, p.key.c_str());
        }
        // Residuals fall to the integrator's level on every compared signal.
        QCOMPARE(r.residuals.size(), std::size_t{1});
        QVERIFY(r.residuals[0].before[2] > 1e4);        // p1: bar-level before
        QVERIFY(r.residuals[0].after[2] < 100.0);       // below a millibar after
        QVERIFY(r.fitted.get("plant.bulk_modulus") == r.parameters[0].value);
        // The parameter file holds the fitted keys only.
        const auto file = calibrate::fittedParameterFile(r);
        QCOMPARE(file.size(), kTruth.size() + 1);
    }

    // Two recordings (different experiments lengths and supplies) share one parameter vector;
    // each has its own initial states and its own residual line.
    void severalRecordingsShareOneVector() {
        const auto a = calibrate::loadFitRecording(path("harmonic.mat"));
        const auto b = calibrate::loadFitRecording(path("short.csv"));
        const auto r = calibrate::fit({a, b}, nominalOptions());
        QVERIFY2(r.converged, r.reason.c_str());
        QCOMPARE(r.residuals.size(), std::size_t{2});
        QCOMPARE(r.residuals[1].supply, model::SupplyKind::LoadSensing);
        for (const auto& p : r.parameters) QVERIFY2(std::abs(p.value / kTruth.at(p.key) - 1.0) < 0.01, p.key.c_str());
    }

    // Windows simulate in parallel; the sum is taken in window order: identical results.
    void resultsDoNotDependOnJobs() {
        const auto rec = calibrate::loadFitRecording(path("short.csv"));
        auto o = nominalOptions();
        o.jobs = 1;
        const auto a = calibrate::fit({rec}, o);
        o.jobs = 2;
        const auto b = calibrate::fit({rec}, o);
        QCOMPARE(a.evaluations, b.evaluations);
        QCOMPARE(a.costAfter, b.costAfter);
        for (std::size_t i = 0; i < a.parameters.size(); ++i) QCOMPARE(a.parameters[i].value, b.parameters[i].value);
    }

    // The stop flag ends the fit at the next evaluation with the best point so far.
    void stopReturnsTheBestPoint() {
        const auto rec = calibrate::loadFitRecording(path("short.csv"));
        std::atomic<bool> stop{false};
        const auto r = calibrate::fit({rec}, nominalOptions(), &stop, [&](const calibrate::FitProgress& p) {
            if (p.evaluation >= 12) stop = true;
        });
        QVERIFY(r.interrupted && !r.converged);
        QVERIFY(r.evaluations <= 14);
        QVERIFY(r.costAfter <= r.costBefore);
        QVERIFY(!r.parameters[0].identifiable);  // no interval for a stopped fit
    }

    // The model driven through windows reproduces the recording it was made with exactly when
    // given the truth (the re-initialisation adds nothing).
    void truthHasNoResidual() {
        const auto rec = calibrate::loadFitRecording(path("short.csv"));
        calibrate::FitOptions o;
        o.base = rec.info.params;
        const auto tr = calibrate::simulateLane(rec.lanes[0], rec.info.params, o);
        QCOMPARE(tr.t.size(), rec.lanes[0].t.size() - 1);
        double worst = 0;
        for (std::size_t k = 0; k < tr.t.size(); ++k) worst = std::max(worst, std::abs(tr.model[2][k] - tr.measured[2][k]));
        QVERIFY2(worst < 50.0, qPrintable(QString::number(worst)));  // Pa, CSV's %.9g included
    }

    // The summary of a recording row by row: a trip (with a gap inside it, which counts to the
    // trip), a hold whose experiment time stands, a gap outside both.
    void recordingScanFindsTripsHoldsAndGaps() {
        using experiment::kSampleHold;
        using experiment::kSampleTripped;
        io::RecordingScan scan(1e-3);
        double t = 0.0;
        auto rows = [&](int n, std::uint32_t flags, bool advance = true) {
            for (int i = 0; i < n; ++i) {
                scan.addRow(t, flags);
                if (advance) t += 1e-3;
            }
        };
        rows(1000, 0);               // 0 .. 0.999 s
        rows(100, kSampleTripped);   // 1.0 .. 1.099 s
        t += 0.010;                  // 10 ticks without rows inside the trip
        rows(50, kSampleTripped);    // 1.11 .. 1.159 s
        rows(500, 0);                // 1.16 .. 1.659 s
        rows(200, kSampleHold, false);  // held at t = 1.66 s
        rows(300, 0);                // 1.66 .. 1.959 s
        t += 0.020;                  // 20 ticks missing
        rows(100, 0);
        const io::RecordingSummary s = scan.finish(true);
        QCOMPARE(s.rows, std::size_t{2250});
        QCOMPARE(s.tripped.size(), std::size_t{1});
        QCOMPARE(s.tripped[0].t_s, 1.0);
        QCOMPARE(s.tripped[0].rows, std::size_t{150});
        QCOMPARE(s.tripped[0].firstRow, std::size_t{1000});
        QVERIFY(std::abs(s.tripped[0].duration_s - 0.160) < 1e-9);  // 150 rows and the 10 ms inside
        QCOMPARE(s.held.size(), std::size_t{1});
        QVERIFY(std::abs(s.held[0].t_s - 1.66) < 1e-9);
        QVERIFY(std::abs(s.held[0].duration_s - 0.2) < 1e-9);
        QCOMPARE(s.held[0].rows, std::size_t{200});
        // The 10 ms inside the trip and the 20 ms later, nothing at the hold's standing time.
        QCOMPARE(s.gaps.size(), std::size_t{2});
        QCOMPARE(s.gaps[0].rows, std::size_t{10});
        QCOMPARE(s.gaps[1].rows, std::size_t{20});
        QVERIFY(std::abs(s.gaps[1].t_s - 1.959) < 1e-9);
        QVERIFY(std::abs(s.gaps[1].duration_s - 0.020) < 1e-9);
        QVERIFY(std::abs(s.duration_s - (2.250 + 0.030)) < 1e-9);
    }

    // A recording with a trip whose rows are wrong (a pressure transmitter fault: p1, p2 and x
    // off while the supervisor holds the safe output), a gap and a hold: the summary and the
    // warnings name each span, the tripped rows are left out of the fit (at the truth the cost
    // is the integrator's, not the fault's), the fit recovers the truth, and ehss-cli fit
    // warns on stderr and in --json.
    void trippedRowsAreLeftOutAndWarned() {
        io::RecordingInfo info;
        std::vector<experiment::Sample> lane = truthSamples(info);
        QCOMPARE(lane.size(), std::size_t{3000});
        forRows(lane, 1.0, 1.3, [](experiment::Sample& s) {
            s.flags |= experiment::kSampleTripped;
            s.p1_Pa *= 1.5;
            s.p2_Pa += 20e5;
            s.x_m += 5e-3;
        });
        writeLane(path("tripped.csv"), info, lane);
        // The same with a gap of 50 ticks and a hold flag on 100 rows.
        std::vector<experiment::Sample> faults;
        for (auto s : lane) {
            if (s.t_s >= 2.0 - 1e-9 && s.t_s < 2.05 - 1e-9) continue;
            if (s.t_s >= 2.5 - 1e-9 && s.t_s < 2.6 - 1e-9) s.flags |= experiment::kSampleHold;
            faults.push_back(s);
        }
        writeLane(path("faults.csv"), info, faults);

        io::RecordingInfo read;
        const io::RecordingSummary s = io::summarizeRecording(path("faults.csv"), &read);
        QCOMPARE(read.supplies, std::vector<model::SupplyKind>{model::SupplyKind::LoadSensing});
        QCOMPARE(s.rows, std::size_t{2950});
        QVERIFY(std::abs(s.duration_s - 3.0) < 1e-9);
        QCOMPARE(s.tripped.size(), std::size_t{1});
        QVERIFY(std::abs(s.tripped[0].t_s - 1.0) < 1e-9);
        QVERIFY(std::abs(s.tripped[0].duration_s - 0.3) < 1e-9);
        QCOMPARE(s.tripped[0].rows, std::size_t{300});
        QCOMPARE(s.gaps.size(), std::size_t{1});
        QCOMPARE(s.gaps[0].rows, std::size_t{50});
        QCOMPARE(s.held.size(), std::size_t{1});
        QCOMPARE(s.held[0].rows, std::size_t{100});

        const auto rec = calibrate::loadFitRecording(path("tripped.csv"));
        const auto warnings = calibrate::fitWarnings(rec);
        QCOMPARE(warnings.size(), std::size_t{1});
        QVERIFY2(warnings[0].find(path("tripped.csv") + ": tripped at t = 1 s for 0.3 s (300 rows)") == 0,
                 warnings[0].c_str());
        QVERIFY2(warnings[0].find("left out of the fit") != std::string::npos, warnings[0].c_str());
        const auto all = calibrate::fitWarnings(calibrate::loadFitRecording(path("faults.csv")));
        QCOMPARE(all.size(), std::size_t{3});
        QVERIFY2(all[1].find("no rows after t = 1.999 s for 0.05 s (50 ticks missing)") != std::string::npos, all[1].c_str());
        QVERIFY2(all[2].find("paused (hold) at t = 2.5 s for 0.1 s (100 rows): kept") != std::string::npos, all[2].c_str());

        // No window starts on or spans a tripped row: the overlay has none of them.
        calibrate::FitOptions at;
        at.base = rec.info.params;
        const auto tr = calibrate::simulateLane(rec.lanes[0], rec.info.params, at);
        for (double t : tr.t) QVERIFY2(t < 1.0 - 1e-9 || t >= 1.3 - 1e-9, qPrintable(QString::number(t)));
        QVERIFY(tr.t.size() > 2500);
        // At the truth the model reproduces every row it compares: had the faulty rows been
        // compared, p1 alone (50 % off, tens of bar) would cost orders of magnitude more.
        const auto clean = calibrate::loadFitRecording(path("short.csv"));
        const auto truthCost = calibrate::fit({rec}, at);
        const auto cleanCost = calibrate::fit({clean}, [&] {
            calibrate::FitOptions o;
            o.base = clean.info.params;
            return o;
        }());
        QVERIFY2(truthCost.costBefore < 10.0 * cleanCost.costBefore + 1e-9,
                 qPrintable(QString("%1 vs %2").arg(truthCost.costBefore).arg(cleanCost.costBefore)));
        QCOMPARE(truthCost.warnings, warnings);
        // 300 rows fewer compared (and the window cut at the trip).
        QVERIFY(truthCost.residualCount < cleanCost.residualCount - 299 * at.compared.size());
        // From the nominal model the fit recovers the truth.
        const auto r = calibrate::fit({rec}, nominalOptions());
        QVERIFY2(r.converged, r.reason.c_str());
        for (const auto& p : r.parameters) QVERIFY2(std::abs(p.value / kTruth.at(p.key) - 1.0) < 0.01, p.key.c_str());

        // ehss-cli fit: the warning on stderr and in the JSON, the span per recording.
        const auto cli = test::runCli({"fit", qpath("faults.csv"), "--fit", "plant.bulk_modulus", "--max-evals", "5", "--json"});
        QVERIFY2(cli.err.contains("ehss-cli: fit: warning: " + qpath("faults.csv").toUtf8() + ": tripped at t = 1 s"),
                 cli.err.constData());
        const auto j = nlohmann::json::parse(cli.out.toStdString());
        QCOMPARE(j["warnings"].size(), std::size_t{3});
        QCOMPARE(j["recordings"][0]["tripped"][0]["rows"].get<int>(), 300);
        QCOMPARE(j["recordings"][0]["gaps"][0]["rows"].get<int>(), 50);

        // A run stopped by its trip is shorter than its header claims: fitted up to the trip, and
        // said so; the same length without the trip at its end is refused (cut or edited).
        io::RecordingInfo longer = info;
        longer.experimentDuration_s = 5.0;
        writeLane(path("claims-5s.csv"), longer, lane);
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, calibrate::loadFitRecording(path("claims-5s.csv")));
        std::vector<experiment::Sample> endsTripped = lane;
        forRows(endsTripped, 2.9, 3.0, [](experiment::Sample& s) { s.flags |= experiment::kSampleTripped; });
        writeLane(path("ends-tripped.csv"), longer, endsTripped);
        const auto stopped = calibrate::fitWarnings(calibrate::loadFitRecording(path("ends-tripped.csv")));
        QCOMPARE(stopped.size(), std::size_t{2});
        QVERIFY2(stopped[0].find("tripped at t = 1 s for 0.3 s (300 rows); at t = 2.9 s for 0.1 s (100 rows)") !=
                     std::string::npos,
                 stopped[0].c_str());
        QVERIFY2(stopped[1] == path("ends-tripped.csv") + ": the run ended in its trip after 3 s of its 5 s experiment: "
                                                          "the rows before the trip are fitted",
                 stopped[1].c_str());

        // Too few rows outside the trips for two windows: refused, naming the file.
        forRows(lane, 0.0, 2.8, [](experiment::Sample& s) { s.flags |= experiment::kSampleTripped; });
        writeLane(path("all-tripped.csv"), info, lane);
        try {
            (void)calibrate::loadFitRecording(path("all-tripped.csv"));
            QFAIL("a recording tripped nearly throughout was read for a fit");
        } catch (const std::invalid_argument& e) {
            QVERIFY2(std::string(e.what()).find("all-tripped.csv: lane 'load_sensing' has 200 of its 3000 rows outside a trip") !=
                         std::string::npos,
                     e.what());
        }
    }

    // Issue 20 item 3: where the interval's forward probe leaves the model's validity (here
    // absmc.theta2_min one step above theta2_init: the parameters are refused, every window
    // fails), its residuals are not a derivative. The backward probe gives the column instead:
    // theta2_min, which the replay does not depend on, is reported not identifiable (with the
    // failed probe's 1e4 residuals its column was huge and its interval looked sharp).
    void failedProbesAreNotDerivatives() {
        const auto rec = calibrate::loadFitRecording(path("short.csv"));
        calibrate::FitOptions o;
        o.base = model::ParameterSet{};
        for (const auto& [k, v] : kTruth) o.base.set(k, v);
        o.base.set("absmc.theta2_min", 29.99);  // theta2_init is 30
        o.parameters.push_back(calibrate::parseFitParameter("absmc.theta2_min=0:40", o.base));
        calibrate::FitResult r;
        try {
            r = calibrate::fit({rec}, o);
        } catch (const std::exception& e) {
            QFAIL(e.what());
        }
        QCOMPARE(r.parameters.size(), std::size_t{1});
        const auto& p = r.parameters[0];
        qInfo("%s: %.6g [%.6g, %.6g] stderr %g %s", p.key.c_str(), p.value, p.ci95Lo, p.ci95Hi, p.stderr_, p.note.c_str());
        QCOMPARE(p.value, 29.99);  // a flat cost: the start
        QVERIFY2(!p.identifiable && p.note.find("not identifiable") != std::string::npos, p.note.c_str());
        QCOMPARE(r.excludedWindows, std::size_t{0});  // the backward probe was valid everywhere
        QVERIFY(calibrate::fitResultJson(r, o, {rec}).contains("excluded_windows"));
    }

    // Issue 20 item 2: the command delay as a coordinate of the fit. The recording's commands
    // are moved one row earlier (each acted one sample time, 1 ms, after the row it is written
    // in); with the delay fixed at the simulated lane's 0 the fitted bulk modulus is 3.8 % low
    // (7.22e8 against 7.5e8); fitted, the delay comes out at 1 ms with the truth inside
    // its interval, and bulk modulus within 1 % with the truth inside its interval.
    void commandDelayIsFitted() {
        calibrate::FitRecording rec = calibrate::loadFitRecording(path("short.csv"));
        auto& lane = rec.lanes[0];
        const double ts = rec.info.sampleTime_s;
        QVERIFY(ts > 0.0);
        const std::size_t n = lane.t.size();
        for (std::size_t i = 0; i + 1 < n; ++i) {
            lane.valve_V[i] = lane.valve_V[i + 1];
            lane.prv_V[i] = lane.prv_V[i + 1];
        }
        calibrate::FitOptions o;  // bulk modulus and flow gain from nominal; friction and load force known
        for (const char* key : {"plant.bulk_modulus", "valve.flow_gain"}) {
            o.parameters.push_back(calibrate::parseFitParameter(key, model::ParameterSet{}));
        }
        o.base.set("plant.coulomb_friction", kTruth.at("plant.coulomb_friction"));
        o.base.set("plant.load_force", kTruth.at("plant.load_force"));
        const double truth = kTruth.at("plant.bulk_modulus");
        const auto fixed = calibrate::fit({rec}, o);
        const auto& bf = fixed.parameters[0];
        qInfo("delay fixed at 0: bulk modulus %.6g [%.6g, %.6g]", bf.value, bf.ci95Lo, bf.ci95Hi);
        QVERIFY(!fixed.commandDelayFitted);
        QVERIFY2(std::abs(bf.value / truth - 1.0) > 0.02, "a wrong delay fitted the truth");
        o.fitCommandDelay = true;
        const auto r = calibrate::fit({rec}, o);
        qInfo("fitted: cost %g -> %g, %zu evaluations, %s", r.costBefore, r.costAfter, r.evaluations, r.reason.c_str());
        QVERIFY2(r.converged, r.reason.c_str());
        QVERIFY(r.commandDelayFitted);
        const auto& d = r.commandDelay;
        qInfo("command delay %.4g ms [%.4g, %.4g] (bounds %.3g-%.3g ms)", d.value * 1e3, d.ci95Lo * 1e3, d.ci95Hi * 1e3,
              d.lo * 1e3, d.hi * 1e3);
        QCOMPARE(d.key, std::string(calibrate::kCommandDelayKey));
        QVERIFY(std::abs(d.value - ts) < 0.15 * ts);  // 0.92 ms
        QVERIFY(d.identifiable && d.ci95Lo <= ts && ts <= d.ci95Hi);
        const auto& b = r.parameters[0];
        qInfo("bulk modulus %.6g [%.6g, %.6g]", b.value, b.ci95Lo, b.ci95Hi);
        QCOMPARE(b.key, std::string("plant.bulk_modulus"));
        QVERIFY(std::abs(b.value / truth - 1.0) < 0.01);
        QVERIFY(b.ci95Lo <= truth && truth <= b.ci95Hi);
        const auto j = calibrate::fitResultJson(r, o, {rec});
        QCOMPARE(j["command_delay"]["fitted"].get<bool>(), true);
        QCOMPARE(j["command_delay"]["value_s"].get<double>(), d.value);
        QVERIFY(!calibrate::fittedParameterFile(r).contains(calibrate::kCommandDelayKey));  // not a model parameter
    }

    void badInput_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<int>("code");
        QTest::addColumn<QString>("message");
        const QString h = qpath("harmonic.mat");
        QTest::newRow("unknown key") << QStringList{"fit", h, "--fit", "plant.bulk"} << 2
                                     << "unknown parameter 'plant.bulk'";
        QTest::newRow("bounds outside the range") << QStringList{"fit", h, "--fit", "plant.bulk_modulus=1:1e12"} << 2
                                                  << "--fit plant.bulk_modulus: lower bound 1 Pa is outside the parameter's range [1e+07, 3e+09] Pa";
        QTest::newRow("lo >= hi") << QStringList{"fit", h, "--fit", "plant.bulk_modulus=2e9:1e9"} << 2
                                  << "lower bound 2e+09 Pa must be below the upper bound 1e+09 Pa";
        QTest::newRow("a switch") << QStringList{"fit", h, "--fit", "valve.check_valve"} << 2 << "cannot be fitted";
        QTest::newRow("missing lane") << QStringList{"fit", h, "--lane", "fixed", "--fit", "plant.mass"} << 2
                                      << ": has no 'fixed' lane (its lanes: vspc)";
        QTest::newRow("no such recording") << QStringList{"fit", qpath("none.mat"), "--fit", "plant.mass"} << 2
                                           << "none.mat: no such recording";
        QTest::newRow("unknown signal") << QStringList{"fit", h, "--signals", "x,q", "--fit", "plant.mass"} << 2
                                        << "unknown signal 'q'";
        QTest::newRow("length not as claimed") << QStringList{"fit", qpath("claims-20s.csv"), "--fit", "plant.mass"} << 2
                                               << "claims-20s.csv: its experiment rows last 3 s, but its header claims an experiment of 20 s";
        QTest::newRow("signals the fit needs") << QStringList{"fit", qpath("no-p1.csv"), "--fit", "plant.mass"} << 2
                                               << "no-p1.csv";
        QTest::newRow("does not converge") << QStringList{"fit", h, "--start", "nominal", "--fit", "plant.bulk_modulus", "--fit", "valve.flow_gain", "--max-evals", "4", "--json"}
                                           << 1 << "reached the evaluation limit before converging";
    }
    void badInput() {
        QFETCH(QStringList, args);
        QFETCH(int, code);
        QFETCH(QString, message);
        // A recording whose header claims 20 s of experiment, and one without the p1 column.
        std::ifstream in(path("short.csv"));
        std::stringstream all;
        all << in.rdbuf();
        std::string text = all.str();
        const std::string claim = "\"experiment_duration_s\": 3.0";
        const auto at = text.find(claim);
        QVERIFY(at != std::string::npos);
        std::ofstream(path("claims-20s.csv")) << std::string(text).replace(at, claim.size(), "\"experiment_duration_s\": 20");
        std::string noP1 = text;
        const auto col = noP1.find("load_sensing.p1_Pa,");
        QVERIFY(col != std::string::npos);
        std::ofstream(path("no-p1.csv")) << noP1.erase(col, 19);

        const auto r = test::runCli(args);
        QVERIFY2(r.exitCode == code, r.err.constData());
        QVERIFY2(QString(r.err).contains(message), r.err.constData());
        if (code == 1) {  // the JSON of the best point is still printed
            const auto j = nlohmann::json::parse(r.out.toStdString());
            QCOMPARE(j["converged"].get<bool>(), false);
            QVERIFY(j["cost_after"].get<double>() <= j["cost_before"].get<double>());
        }
    }

private:
    std::string path(const char* name) const { return dir_.filePath(name).toStdString(); }
    QString qpath(const char* name) const { return dir_.filePath(name); }
    QTemporaryDir dir_;
};

QTEST_GUILESS_MAIN(TestCalibrate)
#include "tst_calibrate.moc"
