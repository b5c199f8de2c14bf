// The shadow twin on a rig (issue 12), end to end: ehss-cli run --backend modbus://... --twin
// against ehss-virtual-rig on loopback, as an operator runs it.
//  - No false alarm: clean runs of harmonic (15 s) and multistep (23.3 s) on the reference rig
//    with the default thresholds, and on the non-ideal rig with the twin given the rig's model
//    (what a calibration recovers) and thresholds from a clean calibration run of its own
//    (`ehss-cli twin-baseline` of a recorded harmonic run, as an operator commissions it):
//    77 s of clean hardware runs, raise no alarm.
//  - Detection: each plant fault of the virtual rig started at t = 5 s raises its alarm within
//    2 s on the affected signal, nothing before; leakage, transmitter offsets and a supply
//    deficit are told apart by their causes. The delays are reported (qInfo).
// Every run is bounded (the CLI's own run length plus a margin); loopback only.
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <fstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "RigTestSupport.h"

using namespace ehss::rigtest;

namespace {

// run EXPERIMENT --backend <rig> --twin --json [extra]; the rig gets rigArgs. Returns the JSON.
// These runs check the twin's alarms and causes, not the loop's timing: a busy machine (two
// busy processes beside the test, 100 ms freezes) gets the slack the product's options give
// and real-time priority where granted (RigTestSupport.h: startRigOnTime, cliSlackArgs).
nlohmann::json twinRun(const QString& experiment, const QStringList& rigArgs, const QStringList& extra = {}) {
    auto rig = startRigOnTime(rigArgs);
    QProcess cli;
    cli.start(cliPath(), QStringList{"run", experiment, "--backend", QString::fromStdString(rig.url()), "--twin",
                                     "--json"} +
                             cliSlackArgs() + extra);
    if (!cli.waitForFinished(90000)) {
        cli.kill();
        throw std::runtime_error("ehss-cli run did not end within 90 s");
    }
    const std::string out = cli.readAllStandardOutput().toStdString();
    if (out.empty()) throw std::runtime_error("no JSON: " + cli.readAllStandardError().toStdString());
    return nlohmann::json::parse(out);
}

void report(const QString& what, const nlohmann::json& twin) {
    const auto& r = twin.at("residuals");
    qInfo("%s: residual RMS x %.3g mm, v %.3g mm/s, p1 %.3g bar, p2 %.3g bar, ps %.3g bar; %zu alarm(s)",
          qPrintable(what), 1e3 * r["x"]["rms"].get<double>(), 1e3 * r["v"]["rms"].get<double>(),
          1e-5 * r["p1"]["rms"].get<double>(), 1e-5 * r["p2"]["rms"].get<double>(),
          1e-5 * r["ps"]["rms"].get<double>(), twin.at("alarms").size());
    for (const auto& a : twin.at("alarms")) {
        qInfo("  %s at %.3f s: %.3g against %.3g (%s)", a["signal"].get<std::string>().c_str(), a["t_s"].get<double>(),
              a["statistic"].get<double>(), a["threshold"].get<double>(), a["cause"].get<std::string>().c_str());
    }
}

}  // namespace

class TestTwinRig : public QObject {
    Q_OBJECT
    QTemporaryDir dir_;
    QString shortHarmonic_, nonidealBaseline_;

    // The non-ideal rig's commissioning: a clean harmonic run recorded, its twin baseline.
    QString nonidealBaseline() {
        if (!nonidealBaseline_.isEmpty()) return nonidealBaseline_;
        const QString rec = dir_.filePath("nonideal-clean.csv"), out = dir_.filePath("nonideal-baseline.json");
        const auto j = twinRun("harmonic", {"--profile", "nonideal"}, {"--profile", "nonideal", "--record", rec});
        if (!j.value("ok", false)) throw std::runtime_error("commissioning run failed: " + j.dump().substr(0, 400));
        QProcess p;
        p.start(cliPath(), {"twin-baseline", rec, "--out", out, "--json"});
        if (!p.waitForFinished(60000) || p.exitCode() != 0) {
            throw std::runtime_error("twin-baseline failed: " + p.readAllStandardError().toStdString());
        }
        const auto b = nlohmann::json::parse(p.readAllStandardOutput().toStdString());
        qInfo("non-ideal rig baseline thresholds: %s", b.at("thresholds").dump().c_str());
        nonidealBaseline_ = out;
        return out;
    }

private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        // The paper's harmonic, 8 s: a fault at 5 s and 3 s to see it.
        shortHarmonic_ = shortHarmonicFile(dir_.path(), 8);
    }

    void cleanRunsRaiseNoAlarm_data() {
        QTest::addColumn<QString>("experiment");
        QTest::addColumn<QString>("profile");
        QTest::newRow("harmonic, reference rig") << "harmonic" << "reference";
        QTest::newRow("multistep, reference rig") << "multistep" << "reference";
        QTest::newRow("harmonic, non-ideal rig") << "harmonic" << "nonideal";
        QTest::newRow("multistep, non-ideal rig") << "multistep" << "nonideal";
    }
    void cleanRunsRaiseNoAlarm() {
        QFETCH(QString, experiment);
        QFETCH(QString, profile);
        // The run's --profile sets the twin's model too (the twin runs the run's parameters).
        QStringList extra{"--profile", profile};
        if (profile == "nonideal") extra += QStringList{"--twin-baseline", nonidealBaseline()};
        const auto j = twinRun(experiment, {"--profile", profile}, extra);
        QVERIFY2(j.value("ok", false), j.dump().substr(0, 600).c_str());
        const auto& twin = j.at("twin");
        report(experiment + ", " + profile, twin);
        QVERIFY(twin.at("ticks").get<double>() > 10000);
        QVERIFY2(twin.at("alarms").empty(), twin.at("alarms").dump().c_str());
    }

    void faultsAreDetected_data() {
        QTest::addColumn<QString>("fault");
        QTest::addColumn<QStringList>("affected");  // the affected signals: the alarm names one
        QTest::addColumn<QString>("cause");        // what the alarm's cause must say
        // Seen first in the motion or the chambers; the cause is read from all of them.
        QTest::newRow("internal leakage x5") << "leakage:5@5" << QStringList{"p1", "p2", "x", "v"} << "internal leakage up";
        QTest::newRow("p1 transmitter +3 bar") << "offset:p1:3e5@5" << QStringList{"p1"} << "p1 transmitter drift";
        QTest::newRow("ps transmitter -3 bar") << "offset:ps:-3e5@5" << QStringList{"ps"} << "ps transmitter drift";
        QTest::newRow("x transmitter +1 mm") << "offset:x:1e-3@5" << QStringList{"x"} << "position transmitter drift";
        QTest::newRow("ps transmitter gain 0.8") << "gain:ps:0.8@5" << QStringList{"ps"} << "ps";
        QTest::newRow("supply 3 bar low") << "supply_deficit:3e5@5" << QStringList{"ps"} << "pump or PRV fault";
        QTest::newRow("worn spool, flow gain 0.5") << "flow_gain:0.5@5" << QStringList{"x", "v"} << "valve flow gain";
        QTest::newRow("load step 2 kN") << "load:2000@5" << QStringList{"p1", "p2", "x", "v"} << "";
    }
    void faultsAreDetected() {
        QFETCH(QString, fault);
        QFETCH(QStringList, affected);
        QFETCH(QString, cause);
        const auto j = twinRun(shortHarmonic_, {"--plant-fault", fault});
        const auto& twin = j.at("twin");
        report(fault, twin);
        // A fault may also trip the rig's safety (a following error) after it is seen: the
        // twin's alarms of the run up to there are what counts.
        const nlohmann::json* first = nullptr;
        for (const auto& a : twin.at("alarms")) {
            QVERIFY2(a["t_s"].get<double>() >= 5.0, a.dump().c_str());  // nothing before the fault
            QVERIFY2(a["statistic"].get<double>() >= a["threshold"].get<double>(), a.dump().c_str());
            if (!first && affected.contains(QString::fromStdString(a["signal"].get<std::string>()))) first = &a;
        }
        QVERIFY2(first, ("no alarm on " + affected.join(", ").toStdString()).c_str());
        const double delay = (*first)["t_s"].get<double>() - 5.0;
        qInfo("DETECTED %s: %s after %.3f s, cause: %s", qPrintable(fault), (*first)["signal"].get<std::string>().c_str(),
              delay, (*first)["cause"].get<std::string>().c_str());
        QVERIFY2(delay < 2.0, qPrintable(QString::number(delay)));
        QVERIFY2(QString::fromStdString((*first)["cause"].get<std::string>()).contains(cause),
                 (*first)["cause"].get<std::string>().c_str());
    }

    // A rig unlike the model (issue 20, item 4): a 3 ms spool lag the model does not have,
    // Stribeck friction instead of the model's tanh, sensor noise (0.005 mm on x, 0.2 bar on
    // the pressures), each run with its own noise seed. Commissioned on it (one clean recorded
    // harmonic, ehss-cli twin-baseline), the twin raises no alarm on 10 clean runs, and still
    // detects internal leakage x4 and a p2 transmitter offset of +2.5 bar within 2 s with the
    // right cause. Uncommissioned, it says so in the run's JSON.
    void commissionedTwinOnARigUnlikeTheModel() {
        // Slack for a loaded machine (this test checks the twin, not the interlocks): the valve
        // rate limit of the map x4 (noisy pressures in the ABSMC's law under late ticks), half
        // the ticks may be skipped.
        const QString map = dir_.filePath("slack-map.json");
        {
            nlohmann::json m = nlohmann::json::parse(std::ifstream(EHSS_SOURCE_DIR "/resources/register-maps/virtual-rig.json"));
            QVERIFY(m.contains("safety") && m["safety"].contains("valve_rate_max_V_per_s"));
            m["safety"]["valve_rate_max_V_per_s"] = 40000;
            std::ofstream(map.toStdString()) << m.dump(2);
        }
        const QStringList unlike{"--spool-lag-ms", "3", "--friction", "stribeck", "--noise-x-mm", "0.005",
                                 "--noise-p-bar", "0.2", "--register-map", map};
        const QStringList slack{"--register-map", map, "--set", "safety.overload_fraction=0.5"};
        const QString rec = dir_.filePath("unlike-clean.csv"), baseline = dir_.filePath("unlike-baseline.json");
        const auto c = twinRun("harmonic", unlike + QStringList{"--seed", "100"}, slack + QStringList{"--record", rec});
        QVERIFY2(c.value("ok", false), c.dump().substr(0, 600).c_str());
        const auto& ct = c.at("supplies").at("load_sensing").at("twin");
        QCOMPARE(ct.at("commissioned").get<bool>(), false);
        QVERIFY2(ct.at("note").get<std::string>().find("uncommissioned") == 0, ct.dump().c_str());
        report("uncommissioned, unlike the model", ct);
        QProcess p;
        p.start(cliPath(), {"twin-baseline", rec, "--out", baseline, "--json"});
        QVERIFY(p.waitForFinished(60000));
        QVERIFY2(p.exitCode() == 0, p.readAllStandardError().constData());
        qInfo("commissioned thresholds: %s",
              nlohmann::json::parse(p.readAllStandardOutput().toStdString()).at("thresholds").dump().c_str());
        int alarms = 0;
        for (int seed = 1; seed <= 10; ++seed) {
            const auto j = twinRun(shortHarmonic_, unlike + QStringList{"--seed", QString::number(seed)},
                                   slack + QStringList{"--twin-baseline", baseline});
            const auto& twin = j.at("supplies").at("load_sensing").at("twin");
            QCOMPARE(twin.at("commissioned").get<bool>(), true);
            QVERIFY2(twin.at("ticks").get<double>() > 5000, j.at("hardware").at("safety").dump().c_str());
            report(QString("clean run, seed %1").arg(seed), twin);
            alarms += static_cast<int>(twin.at("alarms").size());
        }
        qInfo("COMMISSIONED: %d alarm(s) on 10 clean runs of a rig unlike the model", alarms);
        QCOMPARE(alarms, 0);
        for (const auto& [fault, affected, cause] :
             {std::tuple{QString("leakage:4@5"), QStringList{"x", "v", "p1", "p2"}, QString("internal leakage up")},
              std::tuple{QString("offset:p2:2.5e5@5"), QStringList{"p2"}, QString("p2 transmitter drift")}}) {
            const auto j = twinRun(shortHarmonic_, unlike + QStringList{"--plant-fault", fault},
                                   slack + QStringList{"--twin-baseline", baseline});
            const auto& twin = j.at("supplies").at("load_sensing").at("twin");
            report(fault, twin);
            QVERIFY2(!twin.at("alarms").empty(), qPrintable(fault));
            const auto& a = twin.at("alarms").front();
            const double delay = a["t_s"].get<double>() - 5.0;
            qInfo("DETECTED on a rig unlike the model %s: %s after %.3f s, cause: %s", qPrintable(fault),
                  a["signal"].get<std::string>().c_str(), delay, a["cause"].get<std::string>().c_str());
            QVERIFY2(delay >= 0.0 && delay < 2.0, qPrintable(QString::number(delay)));
            QVERIFY(affected.contains(QString::fromStdString(a["signal"].get<std::string>())));
            QVERIFY2(QString::fromStdString(a["cause"].get<std::string>()).contains(cause),
                     a["cause"].get<std::string>().c_str());
        }
    }
};

QTEST_GUILESS_MAIN(TestTwinRig)
#include "tst_twin_rig.moc"
