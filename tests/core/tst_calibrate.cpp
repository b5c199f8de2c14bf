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
#include <sstream>

#include "CliProcess.h"
#include "calibrate/Calibration.h"
#include "experiment/Experiment.h"
#include "experiment/ExperimentRunner.h"
#include "io/Recorder.h"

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
