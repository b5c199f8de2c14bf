// A recording that fails on a rig run (issue 20 item 11), end to end: ehss-cli run --backend
// modbus://... --record FILE against ehss-virtual-rig on loopback, the recording's file capped
// by a file size limit (RLIMIT_FSIZE in the child: no root, a real seam; ehss-cli ignores
// SIGXFSZ, so write() fails with EFBIG, "File too large", errno 27, as a full disk fails with
// ENOSPC). With the default (stop) the run ends at once through a safety trip whose cause
// names the file and errno, the JSON's ok is false with exit code 1, and the file keeps what
// was written: a CSV its header and whole rows (no trailer: incomplete), a MAT file its verified
// chunks (chunked form: incomplete). With --on-record-failure continue the run goes on to its
// end with a warning event, and still fails (ok false, exit 1). The live Session / GUI path:
// tst_ui_rig recordingFailure*.
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include "RigTestSupport.h"

using namespace ehss::rigtest;

namespace {

struct Proc {
    int code = -1;
    QByteArray out, err;
};

// ehss-cli with args, its files capped at limitBytes (0: no limit).
Proc runCapped(const QStringList& args, rlim_t limitBytes) {
    QProcess p;
    if (limitBytes > 0) {
        p.setChildProcessModifier([limitBytes] {
            const rlimit lim{limitBytes, limitBytes};
            ::setrlimit(RLIMIT_FSIZE, &lim);
        });
    }
    p.start(cliPath(), args);
    if (!p.waitForFinished(90000)) p.kill();
    p.waitForFinished(5000);
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, p.readAllStandardOutput(),
            p.readAllStandardError()};
}

nlohmann::json eventOf(const nlohmann::json& j, const std::string& kind) {
    for (const auto& e : j.at("events")) {
        if (e.at("kind") == kind) return e;
    }
    return nullptr;
}

}  // namespace

class TestRecordFailure : public QObject {
    Q_OBJECT
    QTemporaryDir dir_;
    QString experiment_;

private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        // The harmonic, 8 s: the recording is capped to fail about 2 s in.
        experiment_ = shortHarmonicFile(dir_.path(), 8);
    }

    void rigRunOnRecordingFailure_data() {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QString>("policy");
        // A one-lane rig recording grows by about 0.19 MB/s in either format (measured: 1.2 MB
        // of CSV filled at t = 6.4 s, 900 kB of MAT at 4.7 s); the caps leave the header and
        // about 2 s of rows.
        QTest::addColumn<int>("limit");
        QTest::newRow("csv, stop") << "rig.csv" << "stop" << 500 * 1024;
        QTest::newRow("mat, stop") << "rig.mat" << "stop" << 450 * 1024;
        QTest::newRow("csv, continue") << "rig-continue.csv" << "continue" << 500 * 1024;
    }
    void rigRunOnRecordingFailure() {
        QFETCH(QString, file);
        QFETCH(QString, policy);
        QFETCH(int, limit);
        // A cause is checked, not timing: the slack of a busy machine (RigTestSupport.h).
        auto rig = startRigOnTime();
        const QString path = dir_.filePath(file);
        QStringList args = QStringList{"run", experiment_, "--backend", QString::fromStdString(rig.url()),
                                       "--record", path, "--json"} +
                           cliSlackArgs();
        if (policy != "stop") args << "--on-record-failure" << policy;  // stop: the default
        const Proc r = runCapped(args, static_cast<rlim_t>(limit));
        // The run fails, and the JSON says so: exit 1 and ok false, the error naming the file
        // and errno.
        QCOMPARE(r.code, 1);
        const auto j = nlohmann::json::parse(r.out.toStdString());
        QCOMPARE(j.at("ok").get<bool>(), false);
        const std::string error = j.at("error").get<std::string>();
        QVERIFY2(error.find("recording failed: " + path.toStdString()) != std::string::npos, error.c_str());
        QVERIFY2(error.find("File too large (errno 27)") != std::string::npos, error.c_str());
        const auto& rec = j.at("hardware").at("recording");
        QCOMPARE(rec.at("on_failure").get<std::string>(), policy.toStdString());
        QVERIFY2(rec.at("error").get<std::string>().find("errno 27") != std::string::npos, rec.dump().c_str());
        const auto& safety = j.at("hardware").at("safety");
        const double duration = j.at("duration_s").get<double>();
        if (policy == "stop") {
            // Ended at once through the safety trip (valve to safe), its cause the failure; the
            // trip's event printed as it happened (stderr), not only at the end.
            QVERIFY2(error.rfind("safety trip: recording failed: ", 0) == 0, error.c_str());
            QCOMPARE(safety.at("tripped").get<bool>(), true);
            QCOMPARE(safety.at("cause").get<std::string>(), std::string("recording failed"));
            QVERIFY2(safety.at("detail").get<std::string>().find(path.toStdString()) != std::string::npos,
                     safety.dump().c_str());
            const auto trip = eventOf(j, "trip");
            QVERIFY2(trip.is_object(), j.at("events").dump().c_str());
            QVERIFY2(trip.at("text").get<std::string>().find("errno 27") != std::string::npos, trip.dump().c_str());
            const double tripAt = trip.at("t_s").get<double>();
            qInfo("%s: tripped at t = %.3f s of 8 s: %s", qPrintable(file), tripAt, error.c_str());
            QVERIFY2(tripAt > 0.5 && tripAt < 5.0, trip.dump().c_str());
            QVERIFY2(duration < 5.5, std::to_string(duration).c_str());  // not the 8 s planned
            QCOMPARE(j.at("complete").get<bool>(), false);
            QVERIFY2(r.err.contains("trip: safety trip: recording failed: " + path.toUtf8()), r.err.constData());
        } else {
            // Goes on to the end, unrecorded, after a warning event naming the file and errno.
            QCOMPARE(safety.at("tripped").get<bool>(), false);
            const auto warning = eventOf(j, "warning");
            QVERIFY2(warning.is_object(), j.at("events").dump().c_str());
            const std::string text = warning.at("text").get<std::string>();
            QVERIFY2(text.find(path.toStdString()) != std::string::npos && text.find("errno 27") != std::string::npos &&
                         text.find("the run goes on unrecorded") != std::string::npos,
                     text.c_str());
            QVERIFY2(warning.at("t_s").get<double>() < 5.0, warning.dump().c_str());
            QCOMPARE(j.at("state").get<std::string>(), std::string("finished_complete"));
            QVERIFY2(r.err.contains("warning: recording failed: " + path.toUtf8()), r.err.constData());
        }
        // Nothing recorded is lost: the file up to the failure replays, marked incomplete.
        const Proc rep = runCapped({"replay", path, "--json"}, 0);
        QVERIFY2(rep.code == 0, rep.err.constData());
        const auto rj = nlohmann::json::parse(rep.out.toStdString());
        QCOMPARE(rj.at("complete").get<bool>(), false);
        const int rows = rj.at("rows").get<int>();
        qInfo("%s: %d rows replayed, %llu rows reported flushed", qPrintable(file), rows,
              static_cast<unsigned long long>(rec.at("rows").get<std::uint64_t>()));
        QVERIFY2(rows >= 500 && rows >= rec.at("rows").get<int>(), std::to_string(rows).c_str());
        QVERIFY(!QFile::exists(path + ".tmp"));
    }

    // Bad input names the option, the value and the choices (exit 2, before any rig I/O).
    void badPolicyIsRefused() {
        const Proc r = runCapped({"run", "harmonic", "--on-record-failure", "ignore"}, 0);
        QCOMPARE(r.code, 2);
        QVERIFY2(r.err.contains("--on-record-failure = 'ignore'") && r.err.contains("stop") && r.err.contains("continue"),
                 r.err.constData());
    }
};

QTEST_GUILESS_MAIN(TestRecordFailure)
#include "tst_record_failure.moc"
