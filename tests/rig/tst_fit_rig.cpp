// Rig calibration against a known truth over Modbus: ehss-virtual-rig runs a plant whose bulk
// modulus, valve flow gain, Coulomb friction and load differ from the nominal model by 20-25 %;
// harmonic and multistep are recorded through the hardware backend (loopback), and
// `ehss-cli fit`, starting from the nominal model the recordings carry, must recover each
// deviated parameter within 5 % and within its reported 95 % interval, flag a parameter the
// experiment cannot excite, and predict the recording it did not see (cross-validation).
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "RigTestSupport.h"

using namespace ehss::rigtest;

namespace {

const std::map<std::string, double> kTruth = {
    {"plant.bulk_modulus", 1.25e9},   // nominal 1e9: +25 %
    {"valve.flow_gain", 7.0e-7},      // nominal 8.8e-7: -20 %
    {"plant.coulomb_friction", 62.0}, // nominal 50: +24 %
    {"plant.load_force", 1250.0},     // nominal 1000: +25 %
};

struct Proc {
    int code = -1;
    QByteArray out, err;
};

Proc run(const QStringList& args, int timeoutMs) {
    QProcess p;
    p.start(cliPath(), args);
    if (!p.waitForFinished(timeoutMs)) p.kill();
    p.waitForFinished(5000);
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, p.readAllStandardOutput(),
            p.readAllStandardError()};
}

}  // namespace

class TestFitRig : public QObject {
    Q_OBJECT
private slots:
    // Issue 20 item 2 against a plant that is not the model's timing: the rig applies each
    // command 0.4 ms after it arrives (on top of the console's one-tick cycle). With the delay
    // fitted, bulk modulus comes out close to the rig's 1.3e9 Pa with the truth inside its
    // interval, and the delay near 1.4 ms.
    void fitsTheRigsCommandDelay() {
        const double truth = 1.3e9;
        // The recordings are what is checked (a fit), not the loop's timing: slack and real-time
        // priority where granted for a busy machine (RigTestSupport.h), as below.
        auto rigProc = startRigOnTime({"--set", "plant.bulk_modulus=1.3e9", "--command-delay-ms", "0.4"});
        QTemporaryDir dir;
        const QString h = dir.filePath("harmonic.mat");
        const Proc r = run(QStringList{"run", "harmonic", "--backend", QString::fromStdString(rigProc.url()),
                                       "--record", h, "--json"} +
                               cliSlackArgs(),
                           90000);
        QVERIFY2(r.code == 0, r.err.constData());
        const Proc f = run({"fit", h, "--json", "--fit", "plant.bulk_modulus", "--command-delay", "fit"}, 240000);
        QVERIFY2(f.code == 0, f.err.constData());
        const auto j = nlohmann::json::parse(f.out.toStdString());
        const auto& d = j["command_delay"];
        qInfo("command delay %.4g ms [%.4g, %.4g]", d["value_s"].get<double>() * 1e3, d["ci95_s"][0].get<double>() * 1e3,
              d["ci95_s"][1].get<double>() * 1e3);
        QVERIFY2(d["fitted"].get<bool>(), d.dump().c_str());
        QVERIFY2(std::abs(d["value_s"].get<double>() - 1.4e-3) < 0.3e-3, d.dump().c_str());
        const auto& p = j["parameters"][0];
        const double value = p["value"], lo = p["ci95"][0], hi = p["ci95"][1];
        qInfo("bulk modulus %.6g [%.6g, %.6g], truth %.6g", value, lo, hi, truth);
        // Within 1 % on a quiet machine; the rig's plant runs on the wall clock, so tick jitter
        // under load makes the delay vary (measured +0.4, -1.3, +2.2, +0.7 % at load 3 on 2 cores,
        // the truth inside the interval every time; with the delay fixed at one tick: -3.9 %,
        // the interval [1.217e9, 1.282e9] excluding it).
        QVERIFY2(std::abs(value / truth - 1.0) < 0.03, p.dump().c_str());
        QVERIFY2(lo <= truth && truth <= hi, p.dump().c_str());
        // For the record: the same fit with the delay fixed at the automatic one tick.
        const Proc fixed = run({"fit", h, "--json", "--fit", "plant.bulk_modulus"}, 240000);
        QVERIFY2(fixed.code == 0 || fixed.code == 1, fixed.err.constData());
        const auto jf = nlohmann::json::parse(fixed.out.toStdString())["parameters"][0];
        qInfo("delay fixed at 1 ms: bulk modulus %.6g [%.6g, %.6g]", jf["value"].get<double>(), jf["ci95"][0].get<double>(),
              jf["ci95"][1].get<double>());
    }

    void recoversTheRigsParameters() {
        QStringList rigArgs;
        for (const auto& [k, v] : kTruth) rigArgs << "--set" << QString::fromStdString(k) + "=" + QString::number(v, 'g', 12);
        auto rigProc = startRigOnTime(rigArgs);
        QTemporaryDir dir;
        const QString h = dir.filePath("harmonic.mat"), m = dir.filePath("multistep.mat");
        const QString url = QString::fromStdString(rigProc.url());
        for (const auto& [exp, file] : {std::pair{"harmonic", h}, std::pair{"multistep", m}}) {
            const Proc r = run(QStringList{"run", exp, "--backend", url, "--record", file, "--json"} +
                                   cliSlackArgs(),
                               90000);
            QVERIFY2(r.code == 0, r.err.constData());
        }
        const QString fitted = dir.filePath("fitted.json");
        QStringList args{"fit", h, "--validate", m, "--json", "--out", fitted, "--fit", "plant.end_stop_stiffness"};
        for (const auto& [k, v] : kTruth) args << "--fit" << QString::fromStdString(k);
        const Proc f = run(args, 240000);
        QVERIFY2(f.code == 0, f.err.constData());
        const auto j = nlohmann::json::parse(f.out.toStdString());
        QVERIFY(j["converged"].get<bool>());
        QCOMPARE(j["recordings"][0]["command_delay_s"][0].get<double>(), 1e-3);  // hardware lane: one tick
        for (const auto& p : j["parameters"]) {
            const std::string key = p["key"];
            const double value = p["value"], lo = p["ci95"][0], hi = p["ci95"][1];
            qInfo("%s: fitted %.6g, 95 %% [%.6g, %.6g]%s", key.c_str(), value, lo, hi,
                  p["identifiable"].get<bool>() ? "" : " (not identifiable)");
            if (key == "plant.end_stop_stiffness") {
                // The cylinder never reaches its end stops in these runs.
                QVERIFY2(!p["identifiable"].get<bool>(), p.dump().c_str());
                continue;
            }
            const double truth = kTruth.at(key);
            QVERIFY2(std::abs(value / truth - 1.0) < 0.05, p.dump().c_str());
            QVERIFY2(p["identifiable"].get<bool>() && lo <= truth && truth <= hi, p.dump().c_str());
        }
        // Cross-validation: the multistep run, not used in the fit, is predicted with a pressure
        // residual within 1.5x of the fit's own; the nominal model's is far larger.
        for (const char* s : {"p1", "p2"}) {
            const double fitRms = j["residuals"][0]["rms_after"][s];
            const double valRms = j["validation"][0]["rms_after"][s];
            const double nominalRms = j["validation"][0]["rms_before"][s];
            qInfo("%s RMS: fit %.4g Pa, multistep predicted %.4g Pa, nominal model on multistep %.4g Pa", s, fitRms,
                  valRms, nominalRms);
            QVERIFY2(valRms <= 1.5 * fitRms, s);
            QVERIFY2(nominalRms > 5.0 * valRms, s);
        }
        // The fitted values are a parameter file the CLI and the virtual rig load.
        nlohmann::json file;
        std::ifstream(fitted.toStdString()) >> file;
        QCOMPARE(file.size(), kTruth.size() + 1);
        const Proc again = run({"run", "harmonic", "--params", fitted, "--json"}, 60000);
        QVERIFY2(again.code == 0, again.err.constData());
        auto rig2 = startRig({"--params", fitted});
        QVERIFY(rig2.port() > 0);
    }
};

QTEST_GUILESS_MAIN(TestFitRig)
#include "tst_fit_rig.moc"
