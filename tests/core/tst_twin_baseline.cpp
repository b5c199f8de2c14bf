// The twin baseline (core/calibrate/TwinBaseline.h, ehss-cli twin-baseline): known answers on
// simulated recordings (a perfect model gives the floors, an injected residual of known RMS
// gives factor times it, flagged rows are not counted, a rig recording's one-sample command
// delay is the twin's own), the CLI end to end (record, baseline, run with it: no alarm) and
// every bad input (exit 2 naming the option or the file).
#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <nlohmann/json.hpp>

#include "CliProcess.h"
#include "calibrate/TwinBaseline.h"
#include "experiment/Sample.h"
#include "io/Recording.h"
#include "rig/ResidualMonitor.h"

using namespace ehss;

namespace {

// Rows of a clean recording the baseline does not judge: the anchor, its anchoring window (11
// ticks: until 10 in a row were regular after the first interval) and the 0.5 s settle after it.
constexpr std::size_t kUnjudged = 1 + 11 + 499;

constexpr auto kPs = static_cast<std::size_t>(rig::TwinSignal::Ps);
constexpr auto kX = static_cast<std::size_t>(rig::TwinSignal::Position);
constexpr auto kV = static_cast<std::size_t>(rig::TwinSignal::Velocity);
constexpr auto kP1 = static_cast<std::size_t>(rig::TwinSignal::P1);
constexpr auto kP2 = static_cast<std::size_t>(rig::TwinSignal::P2);

// A recording of n rows on one lane, every row flagged (no experiment row).
void writeFlagged(const std::string& path, std::uint32_t flags, std::size_t n) {
    io::RecordingInfo info;
    info.experiment = "harmonic";
    info.controller = "absmc";
    info.profile = "reference";
    info.supplies = {model::SupplyKind::LoadSensing};
    std::vector<experiment::Sample> lane(n);
    for (std::size_t k = 0; k < n; ++k) {
        lane[k].t_s = 1e-3 * static_cast<double>(k);
        lane[k].x_m = 0.1;
        lane[k].p1_Pa = lane[k].p2_Pa = 20e5;
        lane[k].ps_Pa = 40e5;
        lane[k].flags = flags;
    }
    const std::span<const experiment::Sample> lanes[] = {lane};
    io::writeRecording(path, info, lanes);
}

std::string at(const QTemporaryDir& dir, const char* name) {
    return dir.filePath(name).toStdString();
}

}  // namespace

class TestTwinBaseline : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        // The clean run as the command writes it: 15 s of harmonic on the simulated
        // load-sensing lane, the model in its header.
        const auto r = test::runCli({"run", "harmonic", "--supply", "load_sensing", "--record",
                                     dir_.filePath("clean.csv")});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        // The three supplies in lockstep: several lanes.
        const auto r3 = test::runCli({"run", "harmonic", "--record", dir_.filePath("three.csv")});
        QVERIFY2(r3.exitCode == 0, r3.err.constData());
        const auto rv = test::runCli(
            {"run", "harmonic", "--supply", "vspc", "--record", dir_.filePath("vspc.csv")});
        QVERIFY2(rv.exitCode == 0, rv.err.constData());
        writeFlagged(at(dir_, "all-hold.csv"), experiment::kSampleHold, 2000);
    }

    // The twin of the model the run was made with: residuals at rounding level, every threshold
    // its floor, every counted row after the settle time.
    void perfectModelGivesTheFloors() {
        const auto rec = calibrate::loadTwinBaselineRecording(at(dir_, "clean.csv"));
        QCOMPARE(rec.recording.lanes.size(), std::size_t{1});
        QCOMPARE(rec.flags.size(), rec.recording.lanes[0].t.size());
        const auto r = calibrate::twinBaseline({rec});
        qInfo("largest moving RMS: x %.3g m, v %.3g m/s, p1 %.3g Pa, p2 %.3g Pa, ps %.3g Pa",
              r.largest[0], r.largest[1], r.largest[2], r.largest[3], r.largest[4]);
        // tst_twin: a perfect model's x residual is below 1e-6 m (the trapezoidal rule's error),
        // pressures below 1 Pa; the CSV's rounding adds no more than that.
        QVERIFY(r.largest[kX] < 1e-6);
        for (std::size_t i = 2; i < rig::kTwinSignals; ++i) QVERIFY(r.largest[i] < 1.0);
        for (std::size_t i = 0; i < rig::kTwinSignals; ++i)
            QCOMPARE(r.config.threshold[i], r.floor[i]);
        // Every row but the anchor, the 11 of its anchoring window (10 regular ticks in a row
        // after the first interval) and the 499 after them (0.5 s settle) is counted.
        QCOMPARE(r.rowsUsed, rec.flags.size() - kUnjudged);
        QCOMPARE(r.config.window_s, rig::MonitorConfig{}.window_s);
    }

    // ps measured +-a around the truth on alternate rows: the moving RMS of the residual is a
    // (the twin's pressure correction, gain 1e-3 / 2 s per tick, moves the twin by 5e-4 a), so the
    // threshold is factor * a. Tolerance 1 %: the EWMA after 14.5 s is at its limit.
    void knownResidualGivesFactorTimesIt_data() {
        QTest::addColumn<double>("factor");
        QTest::newRow("factor 3 (default)") << 3.0;
        QTest::newRow("factor 5") << 5.0;
    }
    void knownResidualGivesFactorTimesIt() {
        QFETCH(double, factor);
        auto rec = calibrate::loadTwinBaselineRecording(at(dir_, "clean.csv"));
        const double a = 1e5;
        auto& ps = rec.recording.lanes[0].measured[kPs];
        for (std::size_t k = 0; k < ps.size(); ++k) ps[k] += k % 2 ? a : -a;
        calibrate::TwinBaselineOptions o;
        o.factor = factor;
        const auto r = calibrate::twinBaseline({rec}, o);
        QVERIFY2(std::abs(r.largest[kPs] - a) < 0.01 * a,
                 qPrintable(QString::number(r.largest[kPs])));
        QVERIFY(std::abs(r.config.threshold[kPs] - factor * a) < 0.01 * factor * a);
        // The chambers stay at their floors; the twin's position, its own integral held to the
        // measured one over 1 s, takes a little of the ps noise through the valve flow (1.2e-5 m).
        QCOMPARE(r.config.threshold[kP1], r.floor[kP1]);
        QCOMPARE(r.config.threshold[kP2], r.floor[kP2]);
        QVERIFY2(r.largest[kX] < 2e-5, qPrintable(QString::number(r.largest[kX])));
        const auto j = calibrate::twinBaselineResultJson(r);
        QCOMPARE(j["thresholds"]["ps"].get<double>(), r.config.threshold[kPs]);
        QCOMPARE(j["largest_moving_rms"]["ps"].get<double>(), r.largest[kPs]);
        QCOMPARE(j["factor"].get<double>(), factor);
    }

    // The same residual on the last second only, those rows flagged tripped: not counted, and
    // the rows before them are clean, so every threshold stays at its floor.
    void flaggedRowsAreNotCounted() {
        auto rec = calibrate::loadTwinBaselineRecording(at(dir_, "clean.csv"));
        auto& ps = rec.recording.lanes[0].measured[kPs];
        const std::size_t from = ps.size() - 1000;
        for (std::size_t k = from; k < ps.size(); ++k) {
            ps[k] += k % 2 ? 1e5 : -1e5;
            rec.flags[k] |= experiment::kSampleTripped;
        }
        const auto r = calibrate::twinBaseline({rec});
        QCOMPARE(r.config.threshold[kPs], r.floor[kPs]);
        QCOMPARE(r.rowsUsed, from - kUnjudged);
    }

    // A rig lane's command acts one sample later (ShadowTwin's hardware = true). The simulated
    // recording made into one: each row's command is the one that acted from the next row on.
    // The first interval cannot be made so (the simulation applied row 0's command at once, a
    // rig keeps its rest command until the next read), so the rows of the first 2 s, where the
    // moving RMS still remembers it (e^-4 of it left at 2 s), are flagged as an approach. The
    // automatic delay then reproduces the run, while --command-delay 0 replays every command
    // one tick early.
    void rigCommandsActOneSampleLate() {
        auto rec = calibrate::loadTwinBaselineRecording(at(dir_, "clean.csv"));
        auto& lane = rec.recording.lanes[0];
        for (auto* c : {&lane.valve_V, &lane.prv_V}) {
            c->erase(c->begin());
            c->push_back(c->back());
        }
        lane.hardware = true;
        for (std::size_t k = 0; k < 2000; ++k) rec.flags[k] |= experiment::kSampleApproach;
        const auto automatic = calibrate::twinBaseline({rec});
        calibrate::TwinBaselineOptions o;
        o.commandDelay_s = 0.0;
        const auto early = calibrate::twinBaseline({rec}, o);
        for (std::size_t i = 0; i < rig::kTwinSignals; ++i) {
            qInfo("largest %s residual RMS: automatic %.3g, delay 0 %.3g",
                  rig::twinSignalName(static_cast<rig::TwinSignal>(i)), automatic.largest[i],
                  early.largest[i]);
        }
        QCOMPARE(automatic.sources[0].commandDelay_s, 1e-3);
        QCOMPARE(early.sources[0].commandDelay_s, 0.0);
        // ps is at rounding level with the right delay (below 1 Pa as for the perfect model),
        // hundreds of Pa a tick early. The chamber pressures and v keep some of the first
        // interval (the twin's pressures are its own, corrected over 2 s): measured 8e-6 m/s
        // and 120 Pa against 3e-4 m/s and 3200 Pa a tick early, so a factor 10 between them.
        QVERIFY(automatic.largest[kPs] < 1.0);
        QVERIFY(early.largest[kPs] > 100.0);
        for (const std::size_t i : {kV, kP1})
            QVERIFY(early.largest[i] > 10.0 * automatic.largest[i]);
    }

    // A recording of several lanes gives its load_sensing lane unless --lane says otherwise;
    // several recordings make one baseline of one supply.
    void lanesAndSeveralRecordings() {
        const auto clean = calibrate::loadTwinBaselineRecording(at(dir_, "clean.csv"));
        const auto ls = calibrate::loadTwinBaselineRecording(at(dir_, "three.csv"));
        const auto vspc =
            calibrate::loadTwinBaselineRecording(at(dir_, "three.csv"), model::SupplyKind::Vspc);
        QCOMPARE(ls.recording.lanes.size(), std::size_t{1});
        QCOMPARE(ls.recording.lanes[0].supply, model::SupplyKind::LoadSensing);
        QCOMPARE(vspc.recording.lanes[0].supply, model::SupplyKind::Vspc);
        const auto both = calibrate::twinBaseline({clean, ls});
        QCOMPARE(both.sources.size(), std::size_t{2});
        QCOMPARE(both.rowsUsed, both.sources[0].rowsUsed + both.sources[1].rowsUsed);
        QCOMPARE(both.sources[1].rowsUsed, ls.flags.size() - kUnjudged);
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, calibrate::twinBaseline({clean, vspc}));
    }

    // ehss-cli end to end: a recorded clean run, its baseline (file and --json the same object,
    // read back by run --twin-baseline's reader), and a run with it raises no alarm.
    void cliRecordBaselineRun() {
        const QString csv = dir_.filePath("run.csv"), out = dir_.filePath("baseline.json");
        auto r = test::runCli({"run", "harmonic", "--supply", "load_sensing", "--record", csv});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        r = test::runCli({"twin-baseline", csv, "--out", out});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        for (const char* s : {"x ", "v ", "p1 ", "p2 ", "ps "})
            QVERIFY2(r.out.contains(s), r.out.constData());
        const rig::MonitorConfig c = rig::loadTwinBaseline(out.toStdString());
        const auto floor = rig::baselineThresholds({}, 1.0);
        for (std::size_t i = 0; i < rig::kTwinSignals; ++i) {
            QVERIFY(std::isfinite(c.threshold[i]));
            QVERIFY(c.threshold[i] >= floor[i]);
        }
        const auto js = test::runCli({"twin-baseline", csv, "--json"});
        QCOMPARE(js.exitCode, 0);
        QFile f(out);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const auto file = nlohmann::json::parse(f.readAll().toStdString());
        QVERIFY(nlohmann::json::parse(js.out.toStdString()) == file);
        QCOMPARE(file["lane"].get<std::string>(), std::string("load_sensing"));
        QCOMPARE(file["sources"].size(), std::size_t{1});
        QVERIFY(file["rows_used"].get<std::size_t>() > 10000);
        QVERIFY(
            QDir(dir_.path()).entryList({"baseline.json.tmp*"}).isEmpty());  // renamed, not left

        r = test::runCli({"run", "harmonic", "--supply", "load_sensing", "--twin",
                          "--twin-baseline", out, "--json"});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const auto run = nlohmann::json::parse(r.out.toStdString());
        QVERIFY(run["twin"]["ticks"].get<std::size_t>() > 10000);
        QVERIFY2(run["twin"]["alarms"].empty(), run["twin"]["alarms"].dump().c_str());
    }

    void badInput_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("message");
        const QString clean = dir_.filePath("clean.csv");
        QTest::newRow("no recording") << QStringList{"twin-baseline"} << "no recording given";
        QTest::newRow("missing file")
            << QStringList{"twin-baseline", dir_.filePath("none.csv")} << "none.csv";
        QTest::newRow("lane the recording lacks")
            << QStringList{"twin-baseline", clean, "--lane", "fixed"} << "has no 'fixed' lane";
        QTest::newRow("unknown lane") << QStringList{"twin-baseline", clean, "--lane", "hybrid"}
                                      << "--lane: unknown supply 'hybrid'";
        QTest::newRow("factor 0") << QStringList{"twin-baseline", clean, "--factor", "0"}
                                  << "--factor";
        QTest::newRow("factor negative")
            << QStringList{"twin-baseline", clean, "--factor", "-3"} << "--factor";
        QTest::newRow("factor NaN")
            << QStringList{"twin-baseline", clean, "--factor", "nan"} << "--factor";
        QTest::newRow("window 0") << QStringList{"twin-baseline", clean, "--window", "0"}
                                  << "[0.01, 10] s";
        QTest::newRow("window too long")
            << QStringList{"twin-baseline", clean, "--window", "11"} << "--window";
        QTest::newRow("delay not whole samples")
            << QStringList{"twin-baseline", clean, "--command-delay", "1.5"}
            << "not a whole number";
        QTest::newRow("delay too long")
            << QStringList{"twin-baseline", clean, "--command-delay", "20"} << "--command-delay";
        QTest::newRow("no experiment rows")
            << QStringList{"twin-baseline", dir_.filePath("all-hold.csv")} << "no experiment row";
        QTest::newRow("bad --out directory")
            << QStringList{"twin-baseline", clean, "--out", dir_.filePath("no/such/dir/b.json")}
            << "cannot write in directory";
        QTest::newRow("--out a directory")
            << QStringList{"twin-baseline", clean, "--out", dir_.path()} << "is a directory";
        QTest::newRow("missing twin params")
            << QStringList{"twin-baseline", clean, "--twin-params", dir_.filePath("p.json")}
            << "p.json";
        QTest::newRow("recordings of two supplies")
            << QStringList{"twin-baseline", clean, dir_.filePath("vspc.csv")}
            << "one baseline is for one supply";
        QTest::newRow("unknown option")
            << QStringList{"twin-baseline", clean, "--fit", "x"} << "unknown option '--fit'";
    }
    void badInput() {
        QFETCH(QStringList, args);
        QFETCH(QString, message);
        const auto r = test::runCli(args);
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(message.toUtf8()), r.err.constData());
    }

    void helpListsTheCommand() {
        auto r = test::runCli({"--help"});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.out.contains("twin-baseline RECORDING"));
        r = test::runCli({"twin-baseline", "--help"});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.out.contains("--factor"));
    }

private:
    QTemporaryDir dir_;
};

QTEST_GUILESS_MAIN(TestTwinBaseline)
#include "tst_twin_baseline.moc"
