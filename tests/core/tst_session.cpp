// The run session (core/session): the one backend URL parser, the one-supply rule of a rig,
// a simulated session end to end (every sample of every lane drained once), recordings made
// by a session replay whole, and a setup file runs the run it describes.
#include <QTemporaryDir>
#include <QtTest>

#include <fstream>
#include <limits>

#include "io/Replay.h"
#include "session/RunHistory.h"
#include "session/RunInputs.h"
#include "session/Session.h"
#include "session/SetupFile.h"

using namespace ehss;
using model::SupplyKind;

Q_DECLARE_METATYPE(std::vector<ehss::model::SupplyKind>)

namespace {

session::RunRequest harmonic(double duration_s) {
    session::RunRequest r;
    r.runner.experiment = experiment::makeBuiltinExperiment("harmonic");
    r.runner.experiment.duration_s = duration_s;
    r.speed = experiment::kAsFastAsPossible;
    return r;
}

}  // namespace

class TestSession : public QObject {
    Q_OBJECT
private slots:
    void urlAccepted_data() {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("scheme");
        QTest::addColumn<QString>("host");
        QTest::addColumn<int>("port");
        QTest::newRow("sim") << "sim" << "sim" << "" << 0;
        QTest::newRow("sim-url") << "sim://" << "sim" << "" << 0;
        QTest::newRow("modbus-ip") << "modbus://127.0.0.1:1502" << "modbus" << "127.0.0.1" << 1502;
        QTest::newRow("modbus-name-port-1") << "modbus://rig.local:1" << "modbus" << "rig.local" << 1;
        QTest::newRow("modbus-port-65535") << "modbus://10.0.0.5:65535" << "modbus" << "10.0.0.5" << 65535;
    }
    void urlAccepted() {
        QFETCH(QString, text);
        QFETCH(QString, scheme);
        QFETCH(QString, host);
        QFETCH(int, port);
        const auto u = session::BackendUrl::parse(text.toStdString());
        QCOMPARE(QString::fromStdString(u.scheme), scheme);
        QCOMPARE(QString::fromStdString(u.host), host);
        QCOMPARE(u.port, port);
        QCOMPARE(u.simulated(), scheme == "sim");
        QCOMPARE(QString::fromStdString(u.text), text);
    }

    void urlRefused_data() {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("reason");
        QTest::newRow("empty") << "" << "not a URL";
        QTest::newRow("word") << "simulation" << "not a URL";
        QTest::newRow("scheme") << "tcp://nowhere:502" << "unknown scheme 'tcp'";
        QTest::newRow("no-port") << "modbus://rig" << "missing HOST:PORT";
        QTest::newRow("no-host") << "modbus://:502" << "missing HOST:PORT";
        QTest::newRow("port-0") << "modbus://rig:0" << "port '0' is out of range";
        QTest::newRow("port-65536") << "modbus://rig:65536" << "port '65536' is out of range";
        QTest::newRow("port-text") << "modbus://rig:50x" << "port '50x' is out of range";
        QTest::newRow("host-slash") << "modbus://a/b:502" << "host 'a/b' is not valid";
    }
    void urlRefused() {
        QFETCH(QString, text);
        QFETCH(QString, reason);
        try {
            session::BackendUrl::parse(text.toStdString());
            QFAIL("a bad backend URL was accepted");
        } catch (const std::invalid_argument& e) {
            const QString m = QString::fromUtf8(e.what());
            QVERIFY2(m.startsWith("backend '" + text + "': "), qPrintable(m));
            QVERIFY2(m.contains(reason), qPrintable(m));
            QVERIFY2(m.endsWith("; allowed: sim, modbus://HOST:PORT (PORT 1..65535)"), qPrintable(m));
        }
    }

    void registeredSchemeParses() {
        // Issue 20 item 8: the registry can be extended; the URL parser follows it.
        auto refused = [](const std::string& text) {
            try {
                session::BackendUrl::parse(text);
                return std::string();
            } catch (const std::invalid_argument& e) {
                return std::string(e.what());
            }
        };
        QVERIFY(refused("replay://runs/a.mat").find("unknown scheme 'replay'") != std::string::npos);
        session::registerBackendScheme("replay", [](const session::BackendRequest&) {
            return std::vector<std::unique_ptr<rig::Backend>>{};
        });
        const auto u = session::BackendUrl::parse("replay://runs/a.mat");
        QCOMPARE(QString::fromStdString(u.scheme), QString("replay"));
        QCOMPARE(QString::fromStdString(u.address), QString("runs/a.mat"));
        QVERIFY(!u.simulated());
        QVERIFY(!session::BackendUrl::namesSimulation("replay://runs/a.mat"));
        // Every message lists the registered schemes.
        const std::string m = refused("tcp://rig:502");
        QVERIFY2(m.find("; allowed: sim, modbus://HOST:PORT (PORT 1..65535), replay://...") != std::string::npos, m.c_str());
        session::registerBackendScheme("replay", {});
        QVERIFY(refused("replay://runs/a.mat").find("unknown scheme 'replay'") != std::string::npos);
        QVERIFY(refused("sim://elsewhere").find("the simulation takes no address") != std::string::npos);
    }

    void simulationIsAskedOfTheParsedUrl_data() {
        QTest::addColumn<QString>("backend");
        QTest::addColumn<bool>("simulation");
        QTest::newRow("sim") << "sim" << true;
        QTest::newRow("sim://") << "sim://" << true;  // compared with "sim", this was a rig
        QTest::newRow("modbus") << "modbus://127.0.0.1:1502" << false;
        QTest::newRow("not a URL") << "simulated" << false;
        QTest::newRow("empty") << "" << false;
    }
    void simulationIsAskedOfTheParsedUrl() {
        QFETCH(QString, backend);
        QFETCH(bool, simulation);
        QCOMPARE(session::BackendUrl::namesSimulation(backend.toStdString()), simulation);
        session::RunRecord r;
        r.backend = backend.toStdString();
        QCOMPARE(r.hardware(), !simulation);
        if (backend.isEmpty() || backend == "simulated") return;  // a setup file refuses these
        // A setup file without "twin" gets the twin for a rig only.
        const auto setup = session::setupFromJson(nlohmann::json{{"backend", backend.toStdString()}}, "s.json", ".");
        QCOMPARE(setup.twin, !simulation);
    }

    void oneSupplyRule_data() {
        using V = std::vector<SupplyKind>;
        QTest::addColumn<V>("requested");
        QTest::addColumn<bool>("chosen");
        QTest::addColumn<int>("expected");  // -1: refused
        const V all{SupplyKind::Fixed, SupplyKind::Vspc, SupplyKind::LoadSensing};
        QTest::newRow("one") << V{SupplyKind::Vspc} << true << int(SupplyKind::Vspc);
        QTest::newRow("all-default-load-sensing") << all << false << int(SupplyKind::LoadSensing);
        QTest::newRow("two-without-ls-first") << V{SupplyKind::Vspc, SupplyKind::Fixed} << false << int(SupplyKind::Vspc);
        QTest::newRow("ls-second") << V{SupplyKind::Fixed, SupplyKind::LoadSensing} << false << int(SupplyKind::LoadSensing);
        QTest::newRow("all-chosen-refused") << all << true << -1;
        QTest::newRow("none-refused") << V{} << false << -1;
    }
    void oneSupplyRule() {
        QFETCH(std::vector<SupplyKind>, requested);
        QFETCH(bool, chosen);
        QFETCH(int, expected);
        try {
            const auto got = session::hardwareSupplies(requested, chosen);
            QVERIFY2(expected >= 0, "several supplies chosen for a rig were accepted");
            QCOMPARE(got.size(), std::size_t{1});
            QCOMPARE(int(got.front()), expected);
        } catch (const std::invalid_argument& e) {
            QVERIFY2(expected < 0, e.what());
            QVERIFY2(QString(e.what()).contains("a hardware run drives one supply"), e.what());
        }
        // The session applies the rule when it is built (no rig I/O before start()).
        session::RunRequest r = harmonic(0.1);
        r.backendUrl = "modbus://127.0.0.1:1";
        r.runner.supplies = requested;
        r.suppliesChosen = chosen;
        if (expected < 0) {
            QVERIFY_THROWS_EXCEPTION(std::invalid_argument, session::Session{r});
        } else {
            session::Session s(r);
            QCOMPARE(s.request().runner.supplies.size(), std::size_t{1});
            QCOMPARE(int(s.request().runner.supplies.front()), expected);
            QCOMPARE(s.request().speed, 1.0);  // a rig runs at 1x
            QVERIFY(s.hardware());
        }
    }

    void registerMapReadOncePerStart() {
        // Issue 20 item 10: the map file was read up to four times per start (the session's
        // check, the factory's check and load, the safety limits). Read once when the session
        // is built: a file gone before start() changes nothing; start() fails at the connect
        // (port 1 on loopback refuses it), not at a map file that is no longer there.
        QTemporaryDir dir;
        const QString mapFile = dir.filePath("rig.json");
        {
            nlohmann::json j = rig::RegisterMap::defaultMap().toJson();
            j["device"] = "read once";
            std::ofstream(mapFile.toStdString()) << j.dump();
        }
        session::RunRequest r = harmonic(0.1);
        r.backendUrl = "modbus://127.0.0.1:1";
        r.rig.registerMapFile = mapFile.toStdString();
        session::Session s(r);
        QVERIFY(QFile::remove(mapFile));
        try {
            s.start();
            QFAIL("started against a closed port");
        } catch (const std::exception& e) {
            const QString m(e.what());
            QVERIFY2(m.contains("connect failed") && !m.contains("rig.json"), e.what());
        }
        // The factory takes the map it is given, and the safety limits the same.
        session::BackendRequest br;
        br.url = session::BackendUrl::parse("modbus://127.0.0.1:1");
        br.rig.registerMapFile = mapFile.toStdString();  // gone
        br.registerMap = std::make_shared<const rig::RegisterMap>(rig::RegisterMap::defaultMap());
        QCOMPARE(session::makeBackends(br).size(), std::size_t{1});
        (void)session::safetyLimitsFor(br);
        br.registerMap.reset();
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, session::makeBackends(br));
    }

    void badRequestsRefused_data() {
        QTest::addColumn<QString>("backend");
        QTest::addColumn<double>("speed");
        QTest::addColumn<double>("replyTimeout_s");
        QTest::addColumn<QString>("mustMention");
        QTest::newRow("speed") << "sim" << 50.0 << 0.02 << "50";
        QTest::newRow("url") << "sim:" << 1.0 << 0.02 << "backend 'sim:'";
        QTest::newRow("reply-timeout") << "modbus://127.0.0.1:1" << 1.0 << 5.0 << "reply timeout = 5000 ms";
    }
    void badRequestsRefused() {
        QFETCH(QString, backend);
        QFETCH(double, speed);
        QFETCH(double, replyTimeout_s);
        QFETCH(QString, mustMention);
        session::RunRequest r = harmonic(0.1);
        r.backendUrl = backend.toStdString();
        r.speed = speed;
        r.rig.replyTimeout_s = replyTimeout_s;
        try {
            session::Session s(r);
            QFAIL("a bad request was accepted");
        } catch (const std::invalid_argument& e) {
            QVERIFY2(QString(e.what()).contains(mustMention), e.what());
        }
    }

    // Every sample of every lane reaches the consumer exactly once, in lane-interleaved tick
    // order, and the result is the runner's.
    void simulatedSessionEndToEnd() {
        session::RunRequest r = harmonic(0.2);
        session::Session s(r);
        QVERIFY(!s.hardware());
        s.start();
        std::uint64_t drained = 0;
        std::vector<std::uint64_t> perLane(3, 0);
        const auto consumer = [&](const experiment::Sample* samples, std::size_t n) {
            drained += n;
            for (std::size_t i = 0; i < n; ++i) ++perLane.at(static_cast<std::size_t>(samples[i].lane));
        };
        while (!s.live().waitEnded(0.01)) s.drain(consumer);
        s.finish(consumer);
        const experiment::LiveStatus st = s.live().status();
        QVERIFY(s.result().ok);
        QCOMPARE(st.ticksDone, st.ticksExpected);
        QVERIFY(st.ticksDone >= 200);  // 0.2 s at 1 kHz
        QCOMPARE(drained, 3 * st.ticksDone);
        for (auto c : perLane) QCOMPARE(c, st.ticksDone);
        const auto j = s.resultJson();
        QCOMPARE(j["ok"].get<bool>(), true);
        QCOMPARE(j["integrator"].get<std::string>(), std::string("rk4"));
        for (const char* k : {"fixed", "vspc", "load_sensing"}) QVERIFY2(j["supplies"].contains(k), k);
        QVERIFY(!j.contains("hardware"));
        QCOMPARE(s.finish(consumer), std::size_t{0});  // finishing twice drains nothing more
    }

    // runToEnd hands every sample of a batch run to the caller's sinks too (the Python
    // package's collector), and an interrupt stops it as the operator's.
    void runToEndFeedsExtraSinksAndStops() {
        struct Counter : experiment::SampleSink {
            std::vector<std::uint64_t> perLane = std::vector<std::uint64_t>(3, 0);
            void onSample(const experiment::Sample& s) noexcept override { ++perLane[static_cast<std::size_t>(s.lane)]; }
        } counter;
        session::Session s(harmonic(0.2));
        s.runToEnd(nullptr, {&counter});
        QVERIFY(s.result().ok);
        for (auto c : counter.perLane) QCOMPARE(c, std::uint64_t{200});  // 0.2 s at 1 kHz
        QCOMPARE(s.resultJson()["integrator"].get<std::string>(), std::string("rk4"));

        const std::atomic<bool> interrupt{true};
        Counter none;
        session::Session stopped(harmonic(0.2));
        stopped.runToEnd(&interrupt, {&none});
        QVERIFY(!stopped.result().ok);
        QCOMPARE(stopped.result().error, std::string("interrupted by the operator"));
        QCOMPARE(stopped.resultJson()["error"].get<std::string>(), std::string("interrupted by the operator"));
        for (auto c : none.perLane) QCOMPARE(c, std::uint64_t{0});
    }

    // Issue 20, item 7: a batch run (ehss-cli run, ehss.run) has the live run's supervisor, so
    // it trips where ehss-lab's live run trips, reported the same way. Known answer: a
    // following-error limit of 0.1 mm over 1 ms, below the ABSMC's 1 mm tracking error on the
    // harmonic: the live run (the GUI's path) and the batch run trip at the same tick with the
    // same cause; ok false, "safety trip: following error ...", incomplete, state tripped (a
    // trip is latched).
    void batchRunTripsWhereTheLiveRunTrips() {
        session::RunRequest r = harmonic(2.0);
        r.runner.params.set("safety.following_error_max", 1e-4);
        r.runner.params.set("safety.following_error_time", 1e-3);
        session::Session live(r);
        live.begin("live");
        live.start();
        live.activated(true);
        const auto none = [](const experiment::Sample*, std::size_t) {};
        for (int k = 0; k < 20000 && !live.ended(); ++k) {
            (void)live.live().waitEnded(0.01);
            live.poll(none);
            if (live.state() == session::RunState::Tripped) live.stop();
        }
        QVERIFY(live.ended());
        QVERIFY(live.supervisor().tripped());
        const rig::TripInfo liveTrip = live.supervisor().tripInfo();

        session::Session batch(r);
        batch.runToEnd();
        QVERIFY(!batch.result().ok);
        QVERIFY(!batch.result().complete);
        QVERIFY(batch.result().tripped);
        QVERIFY2(batch.result().error.rfind("safety trip: following error", 0) == 0, batch.result().error.c_str());
        QVERIFY(batch.supervisor().tripped());
        const rig::TripInfo batchTrip = batch.supervisor().tripInfo();
        QCOMPARE(batchTrip.cause, liveTrip.cause);
        QCOMPARE(batchTrip.experimentTime_s, liveTrip.experimentTime_s);
        qInfo("tripped at t = %.3f s, live and batch: %s", batchTrip.experimentTime_s, batchTrip.describe().c_str());
        QVERIFY(batch.resultJson()["ok"] == false);
    }

    // Supplies by name, as every front end takes them.
    void suppliesParsed() {
        using V = std::vector<SupplyKind>;
        QCOMPARE(session::parseSupplies({"all"}), (V{SupplyKind::Fixed, SupplyKind::Vspc, SupplyKind::LoadSensing}));
        QCOMPARE(session::parseSupplies({"load_sensing", "fixed"}), (V{SupplyKind::LoadSensing, SupplyKind::Fixed}));
        for (const auto& bad : std::vector<std::vector<std::string>>{{}, {"vspc", "all"}, {"vspc", "vspc"}, {"pump"}}) {
            QVERIFY_THROWS_EXCEPTION(std::invalid_argument, session::parseSupplies(bad));
        }
        try {
            session::parseSupplies({"vspc", "all"});
        } catch (const std::invalid_argument& e) {
            QCOMPARE(std::string(e.what()), std::string("supply 'vspc' given twice; each of fixed, vspc, load_sensing is one lane"));
        }
    }

    // The experiment's values, then the profile, the file and each KEY=VALUE; bad input leaves
    // the configuration as it was.
    void runInputsResolved() {
        experiment::RunnerConfig cfg;
        session::resolveRunInputs(cfg, "alpha-study", "nonideal", "", {"vspc.alpha=0.3"});
        QCOMPARE(cfg.experiment.id, std::string("alpha-study"));
        QVERIFY(cfg.experiment.overrides.empty());
        QCOMPARE(cfg.params.get("vspc.alpha"), 0.3);
        QCOMPARE(cfg.params.get("profile.coulomb_friction_factor"), 3.0);  // the non-ideal profile
        const experiment::RunnerConfig before = cfg;
        QVERIFY_THROWS_EXCEPTION(std::exception, session::resolveRunInputs(cfg, "harmonic", "", "", {"vspc.alpha=7"}));
        QVERIFY_THROWS_EXCEPTION(std::exception, session::resolveRunInputs(cfg, "no-such-experiment", "", "", {}));
        QCOMPARE(cfg.experiment.id, before.experiment.id);
        QCOMPARE(cfg.params.get("vspc.alpha"), 0.3);
    }

    // A recording made through the session (batch and live) replays complete, one row per tick.
    void recordingReplays_data() {
        QTest::addColumn<QString>("file");
        QTest::addColumn<bool>("live");
        QTest::newRow("batch-csv") << "run.csv" << false;
        QTest::newRow("batch-mat") << "run.mat" << false;
        QTest::newRow("live-csv") << "live.csv" << true;
        QTest::newRow("live-mat") << "live.mat" << true;
    }
    void recordingReplays() {
        QFETCH(QString, file);
        QFETCH(bool, live);
        QTemporaryDir dir;
        session::RunRequest r = harmonic(0.25);
        r.recordPath = dir.filePath(file).toStdString();
        session::Session s(r);
        std::uint64_t ticks = 0;
        if (live) {
            s.start();
            while (!s.live().waitEnded(0.01)) s.drain();
            s.finish();
            ticks = s.live().status().ticksDone;
        } else {
            s.runToEnd();
            ticks = s.result().lanes.front().metrics.samples;
        }
        QVERIFY2(s.recordError().empty(), s.recordError().c_str());
        QVERIFY(s.result().ok);
        QVERIFY(ticks >= 250);
        QCOMPARE(s.recordedRows(), ticks);
        const auto j = s.resultJson();
        QCOMPARE(j["recording"]["rows"].get<std::uint64_t>(), ticks);
        QVERIFY(j["recording"]["error"].is_null());
        const io::ReplayResult rep = io::replayRecording(r.recordPath);
        QVERIFY(rep.complete);
        QCOMPARE(rep.rows, static_cast<std::size_t>(ticks));
        QCOMPARE(rep.lanes.size(), std::size_t{3});
        // The replayed tracking error is the run's (same samples; %.9g in CSV: 1e-9 m).
        for (const auto& lane : rep.lanes) {
            const auto* res = s.result().lane(lane.supply);
            QVERIFY(res);
            QVERIFY2(std::fabs(lane.maxAbsError_m - res->metrics.maxAbsError_m) < 1e-9,
                     qPrintable(QString("%1 vs %2").arg(lane.maxAbsError_m).arg(res->metrics.maxAbsError_m)));
        }
    }

    // A setup file (as ehss-lab saves it) gives the run it describes: the same metrics as
    // the equivalent request built directly.
    void setupRunsItsRun() {
        QTemporaryDir dir;
        session::Setup setup;
        setup.experiment = {{"reference", {{"type", "builtin"}, {"id", "multistep"}}}};
        setup.controller = "pid";
        setup.supplies = {SupplyKind::Vspc};
        setup.params = experiment::makeBuiltinExperiment("multistep").applyTo(model::ParameterSet{});
        setup.params.set("vspc.alpha", 0.7);
        const std::string path = dir.filePath("setup.json").toStdString();
        session::saveSetup(setup, path);
        session::RunRequest fromFile = session::loadRunRequest(path);
        QCOMPARE(int(fromFile.runner.controller), int(control::ControllerKind::Pid));
        QCOMPARE(fromFile.runner.params.get("vspc.alpha"), 0.7);

        session::RunRequest direct;
        direct.runner.experiment = experiment::makeBuiltinExperiment("multistep");
        direct.runner.params = direct.runner.experiment.applyTo(model::ParameterSet{});
        direct.runner.params.set("vspc.alpha", 0.7);
        direct.runner.experiment.overrides.clear();
        direct.runner.controller = control::ControllerKind::Pid;
        direct.runner.supplies = {SupplyKind::Vspc};
        session::Session a(fromFile), b(direct);
        a.runToEnd();
        b.runToEnd();
        QVERIFY(a.result().ok && b.result().ok);
        QCOMPARE(a.resultJson()["supplies"].dump(), b.resultJson()["supplies"].dump());
        QCOMPARE(a.resultJson()["alpha"].get<double>(), 0.7);
    }
};

QTEST_APPLESS_MAIN(TestSession)
#include "tst_session.moc"
