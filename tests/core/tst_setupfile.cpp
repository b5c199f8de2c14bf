// Setup JSON: round trip of every field, and malformed files refused with file, line or key.
#include <QTemporaryDir>
#include <QtTest>

#include <fstream>

#include "session/Session.h"
#include "session/SetupFile.h"

using namespace ehss;

class TestSetupFile : public QObject {
    Q_OBJECT
private slots:
    void roundTrip() {
        session::Setup s;
        s.experiment = {{"id", "ramp"}, {"reference", {{"type", "ramp"}, {"start_m", 0.1}, {"end_m", 0.3}}}};
        s.controller = "pid";
        s.supplies = {model::SupplyKind::Vspc, model::SupplyKind::LoadSensing};
        s.backend = "modbus://127.0.0.1:1502";
        s.rig.registerMapFile = EHSS_SOURCE_DIR "/resources/register-maps/virtual-rig.json";
        s.rig.replyTimeout_s = 0.05;
        s.rig.unitId = 7;
        s.speed = 2.0;
        s.recordOnFailure = session::RecordingFailure::Continue;
        s.params.set("vspc.alpha", 0.7);
        s.params.set("pid.kp", 4000);
        session::ParameterEvent e;
        e.wallTime = "2026-01-01T10:00:00.000";
        e.t_s = 1.5;
        e.key = "vspc.alpha";
        e.oldValue = 0.86;
        e.newValue = 0.7;
        e.version = 1;
        e.appliedAt_s = 1.501;
        e.appliedTick = 1501;
        s.events.push_back(e);
        // The twin's commissioning on this rig travels with the setup and reaches its runs.
        s.twinBaseline = {{"format", "ehss-lab twin baseline 1"}, {"window_s", 0.25}, {"factor", 3.0},
                          {"thresholds", {{"x", 3e-4}, {"v", 0.02}, {"p1", 1.9e5}, {"p2", 1.5e5}, {"ps", 6.5e4}}}};
        QTemporaryDir dir;
        const std::string path = dir.filePath("s.json").toStdString();
        session::saveSetup(s, path);
        const session::Setup r = session::loadSetup(path);
        QCOMPARE(session::setupToJson(r).dump(), session::setupToJson(s).dump());
        QVERIFY(r.params == s.params);
        QCOMPARE(r.events.size(), std::size_t{1});
        QCOMPARE(r.events[0].appliedTick, std::uint64_t{1501});
        QVERIFY(r.rig == s.rig);
        QCOMPARE(r.twinBaseline, s.twinBaseline);
        const session::RunRequest req = session::requestFromSetup(r, "s.json", dir.path().toStdString());
        QCOMPARE(req.runner.twin.monitor.threshold[3], 1.5e5);
        QVERIFY(!req.runner.twin.baseline.empty());  // commissioned
        QVERIFY(r.recordOnFailure == session::RecordingFailure::Continue);
        QCOMPARE(session::setupToJson(r)["recording"]["on_failure"].get<std::string>(), std::string("continue"));
        // The run it describes carries the choice; a file without the key stops (the default).
        QVERIFY(session::requestFromSetup(r, path, dir.path().toStdString()).onRecordFailure ==
                session::RecordingFailure::Continue);
        QVERIFY(session::setupFromJson(nlohmann::json::object(), "empty", ".").recordOnFailure ==
                session::RecordingFailure::Stop);
    }

    // fuzz_setup found it: a reply timeout of 26 ms saved as 26.000000000000004 ms after a
    // load, so every save of an unchanged setup changed the file. Saved in whole microseconds.
    void saveOfALoadedSetupIsIdempotent() {
        QTemporaryDir dir;
        const std::string path = dir.filePath("s.json").toStdString();
        std::ofstream(path) << R"({"rig": {"reply_timeout_ms": 26}, "speed": 1})";
        const session::Setup a = session::loadSetup(path);
        const nlohmann::json saved = session::setupToJson(a);
        QCOMPARE(saved["rig"]["reply_timeout_ms"].get<double>(), 26.0);
        const session::Setup b = session::setupFromJson(saved, "again", dir.path().toStdString());
        QCOMPARE(session::setupToJson(b).dump(), saved.dump());
    }

    void malformedRefused_data() {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("mustMention");
        QTest::newRow("syntax-line-3") << "{\n \"controller\": \"pid\",\n \"speed\": ,\n}" << "s.json: not valid JSON: line 3";
        QTest::newRow("unknown-key") << R"({"controler": "pid"})" << "controler";
        QTest::newRow("bad-controller") << R"({"controller": "lqr"})" << "lqr";
        QTest::newRow("bad-parameter") << R"({"parameters": {"vspc.alpha": 7}})" << "vspc.alpha";
        QTest::newRow("unknown-parameter") << R"({"parameters": {"vspc.alfa": 0.5}})" << "vspc.alfa";
        QTest::newRow("bad-experiment") << R"({"experiment": {"reference": {"type": "sine"}}})" << "experiment";
        QTest::newRow("bad-speed") << R"({"speed": 50})" << "speed";
        QTest::newRow("bad-supply") << R"({"supplies": ["hydrogen"]})" << "hydrogen";
        QTest::newRow("not-object") << "[1, 2]" << "object";
        QTest::newRow("twin-baseline-threshold") << R"({"twin_baseline": {"format": "ehss-lab twin baseline 1",
            "thresholds": {"x": 3e-4, "v": 0.02, "p1": -1, "p2": 1.5e5, "ps": 6.5e4}}})"
                                                 << "key 'twin_baseline': 'thresholds.p1' must be a positive number, got -1";
        QTest::newRow("twin-baseline-format") << R"({"twin_baseline": {"thresholds": {}}})" << "not a twin baseline";
        QTest::newRow("rig-timeout") << R"({"rig": {"reply_timeout_ms": 5000}})" << "reply timeout = 5000 ms is out of range; allowed [1, 1000] ms";
        QTest::newRow("rig-unit") << R"({"rig": {"unit_id": 300}})" << "unit id = 300 is out of range";
        QTest::newRow("rig-unit-type") << R"({"rig": {"unit_id": "one"}})" << "rig.unit_id";
        QTest::newRow("rig-map-missing") << R"({"rig": {"register_map": "nowhere.json"}})" << "nowhere.json";
        QTest::newRow("rig-unknown") << R"({"rig": {"baud": 9600}})" << "rig.baud";
        QTest::newRow("bad-backend") << R"({"backend": "serial"})" << "key 'backend': backend 'serial': not a URL";
        QTest::newRow("number-overflow") << R"({"speed": 1e999})" << "line 1, column 11: number '1e999' does not fit a double";
        QTest::newRow("50000-deep") << QString("{\"a\":").repeated(50000) + "1" + QString("}").repeated(50000)
                                    << "nesting deeper than 64 levels";
        QTest::newRow("format-not-a-string") << R"({"format": 7})" << "key 'format' = 7";
        // fuzz_setup: an event's misspelt key was ignored; an 8 kB unknown key is quoted capped.
        QTest::newRow("event-unknown-key") << R"({"events": [{"key": "vspc.alpha", "new": 0.7, "appliid_tick": 2501}]})"
                                           << "events[0].appliid_tick' is unknown; allowed: wall_time";
        QTest::newRow("recording-on-failure") << R"({"recording": {"on_failure": "ignore"}})"
                                              << "key 'recording.on_failure' = \"ignore\" is not a choice; allowed: \"stop\"";
        QTest::newRow("recording-unknown") << R"({"recording": {"format": "csv"}})"
                                           << "recording.format' is unknown; allowed: on_failure";
        QTest::newRow("8kB-key") << "{\"" + QString(8192, 'k') + "\": 1}" << QString(80, 'k') + "...";
    }
    void malformedRefused() {
        QFETCH(QString, text);
        QFETCH(QString, mustMention);
        QTemporaryDir dir;
        const std::string path = dir.filePath("s.json").toStdString();
        std::ofstream(path) << text.toStdString();
        try {
            session::loadSetup(path);
            QFAIL("a malformed setup was accepted");
        } catch (const session::SetupError& e) {
            const QString msg = QString::fromUtf8(e.what());
            QVERIFY2(msg.contains("s.json"), qPrintable(msg));
            QVERIFY2(msg.contains(mustMention), qPrintable(msg));
        }
    }
};

QTEST_APPLESS_MAIN(TestSetupFile)
#include "tst_setupfile.moc"
