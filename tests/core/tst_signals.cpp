// The signal catalogue (experiment/SignalCatalogue.h) drives the recordings: the columns and
// the header's signal list are the catalogue's recorded signals, a sample written as a row
// reads back equal through every setter, and io::writeRecording (the GUI's exports) writes a
// file the replay reader takes back lane by lane, signal by signal, checking every write up to
// the close (a full disk names ENOSPC and leaves a file that reads as incomplete).
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <filesystem>
#include <set>
#include <vector>

#include "ScopedTmpfs.h"
#include "experiment/SignalCatalogue.h"
#include "io/Recording.h"
#include "io/Replay.h"

using namespace ehss;
using experiment::Sample;
using experiment::SignalScope;

namespace {

io::RecordingInfo infoFor(std::vector<model::SupplyKind> supplies) {
    io::RecordingInfo info;
    info.experiment = "harmonic";
    info.controller = "absmc";
    info.profile = "ideal";
    info.sampleTime_s = 1e-3;
    info.supplies = std::move(supplies);
    return info;
}

// A sample whose every recorded signal has its own value (k distinguishes ticks and lanes);
// flags a valid bit pattern. Values are not round in decimal, so a CSV round trip is tested at
// its %.9g precision.
Sample distinctSample(int lane, int supply, std::size_t k) {
    Sample s;
    s.lane = lane;
    s.supply = supply;
    s.tick = k;
    double v = 0.1234567 + 0.001 * static_cast<double>(k) + 10.0 * lane;
    for (const auto& d : experiment::kSignals) {
        if (!d.set) continue;
        if (d.id == experiment::SignalId::Flags)
            d.set(s, static_cast<double>((k + static_cast<std::size_t>(lane)) % 3));
        else if (d.id == experiment::SignalId::Time)
            d.set(s, 1e-3 * static_cast<double>(k));
        else
            d.set(s, v);
        v += 1.37;
    }
    return s;
}

// Relative agreement; %.9g keeps 9 significant digits (relative error below 5e-9).
bool near(double a, double b, double rel) {
    return std::abs(a - b) <= rel * std::max(1.0, std::abs(b));
}

}  // namespace

class TestSignals : public QObject {
    Q_OBJECT
private slots:
    // The columns are the catalogue's recorded signals: the run's once, then every per-lane
    // one per supply as "<supply>.<name>", with the catalogue's unit; nothing else.
    // What the header's static_assert cannot check under every compiler: each signal has a
    // getter, and exactly the recorded ones a setter (replay writes them back).
    void everySignalReadsAndRecordedOnesReplay() {
        for (const auto& d : experiment::kSignals) {
            QVERIFY2(d.get != nullptr, std::string(d.name).c_str());
            QVERIFY2(d.recorded == (d.set != nullptr), std::string(d.name).c_str());
        }
    }

    // With a twin (header "twin": true) each lane's residuals follow its other signals; without
    // one (and in recordings of earlier versions) they are no columns.
    void columnsAreTheCatalogues_data() {
        QTest::addColumn<bool>("twin");
        QTest::newRow("without a twin") << false;
        QTest::newRow("with a twin") << true;
    }
    void columnsAreTheCatalogues() {
        QFETCH(bool, twin);
        auto info = infoFor({model::SupplyKind::Fixed, model::SupplyKind::LoadSensing});
        info.twin = twin;
        std::vector<std::string> units;
        const auto cols = io::recordingColumns(info, &units);
        std::vector<std::string> expected, expectedUnits;
        for (const auto& d : experiment::kSignals) {
            if (d.recorded && d.scope == SignalScope::Run) {
                expected.emplace_back(d.name);
                expectedUnits.emplace_back(d.unit);
            }
        }
        for (const auto k : info.supplies) {
            for (const bool residuals : {false, true}) {
                for (const auto& d : experiment::kSignals) {
                    const bool isResidual = d.availability == experiment::SignalAvailability::TwinOnly;
                    if (d.recorded && d.scope == SignalScope::Lane && isResidual == residuals && (twin || !residuals)) {
                        expected.push_back(std::string(model::supplyName(k)) + "." + std::string(d.name));
                        expectedUnits.emplace_back(d.unit);
                    }
                }
            }
        }
        QCOMPARE(cols, expected);
        QCOMPARE(units, expectedUnits);
        QCOMPARE(cols.size(), io::recordingRowWidth(2, twin));
        // The format of existing recordings: 3 run columns, 22 per lane, pilot_J among them;
        // a twin adds 5 (r_x_m, r_v_m_s, r_p1_Pa, r_p2_Pa, r_ps_Pa).
        const int per = twin ? 27 : 22;
        QCOMPARE(experiment::kRunSignals.size(), std::size_t{3});
        QCOMPARE(io::perLaneSignalCount(twin), per);
        QCOMPARE(cols[3 + per + 17], std::string("load_sensing.pilot_J"));
        if (twin) {
            QCOMPARE(cols[3 + 22], std::string("fixed.r_x_m"));
            QCOMPARE(cols[3 + per + 26], std::string("load_sensing.r_ps_Pa"));
        }
        // The header lists the same names and units, and says whether the run had a twin.
        const auto h = io::headerJson(info);
        QCOMPARE(h.at("signals").size(), cols.size());
        for (std::size_t i = 0; i < cols.size(); ++i) {
            QCOMPARE(h["signals"][i]["name"].get<std::string>(), cols[i]);
            QCOMPARE(h["signals"][i]["unit"].get<std::string>(), units[i]);
        }
        QCOMPARE(h.value("twin", false), twin);
        QCOMPARE(io::infoFromHeader(h, "header").twin, twin);
        // Derived signals (e = x - x_d, the twin's traces) are no columns.
        for (const auto& c : cols) {
            QVERIFY2(c.find("e_m") == std::string::npos && c.find("twin_") == std::string::npos, c.c_str());
        }
    }

    // Every recorded signal: written into a row by its getter, read back by its setter; the
    // residuals only in a recording with a twin (else they read back as 0).
    void rowRoundTrip_data() { columnsAreTheCatalogues_data(); }
    void rowRoundTrip() {
        QFETCH(bool, twin);
        auto info = infoFor(
            {model::SupplyKind::Fixed, model::SupplyKind::Vspc, model::SupplyKind::LoadSensing});
        info.twin = twin;
        std::vector<Sample> in;
        for (int l = 0; l < 3; ++l)
            in.push_back(distinctSample(l, static_cast<int>(info.supplies[l]), 7));
        for (int l = 1; l < 3; ++l) {  // the run's signals are common to the lanes
            in[l].t_s = in[0].t_s;
            in[l].xd_m = in[0].xd_m;
            in[l].xdDot_m_s = in[0].xdDot_m_s;
        }
        const Sample* lanes[] = {&in[0], &in[1], &in[2]};
        std::vector<double> row(io::recordingRowWidth(3, twin));
        io::rowValues(lanes, 3, row.data(), twin);
        std::vector<Sample> out(3);
        io::samplesFromRow(info, row.data(), out.data());
        for (int l = 0; l < 3; ++l) {
            QCOMPARE(out[l].lane, l);
            QCOMPARE(out[l].supply, static_cast<int>(info.supplies[l]));
            for (const auto& d : experiment::kSignals) {
                const bool residual = d.recorded && d.availability == experiment::SignalAvailability::TwinOnly;
                if (residual && !twin) {
                    QVERIFY2(d.get(out[l]) == 0.0, std::string(d.name).c_str());
                } else if (!d.recorded && d.availability == experiment::SignalAvailability::TwinOnly && !twin) {
                    continue;  // a twin trace of a recording without a twin: the measured value
                } else {
                    QVERIFY2(d.get(out[l]) == d.get(in[l]), std::string(d.name).c_str());
                }
            }
        }
        // The setters write distinct fields: each value read back is the one written for it.
        std::set<double> seen;
        for (const auto* d : experiment::kLaneSignals) seen.insert(d->get(out[1]));
        if (twin) {
            for (const auto* d : experiment::kTwinLaneSignals) seen.insert(d->get(out[1]));
        }
        QCOMPARE(seen.size(), experiment::laneSignalCount(twin));
    }

    void flagsThatAreNoBitPatternReadAsNone() {
        Sample s;
        const auto& flags = experiment::signal(experiment::SignalId::Flags);
        for (const double bad : {std::nan(""), -1.0, 1e10}) {
            s.flags = 5;
            flags.set(s, bad);
            QCOMPARE(s.flags, 0u);
        }
        flags.set(s, 36.0);
        QCOMPARE(s.flags, 36u);
    }

    // Where a signal is meaningful: the ledger only on simulated lanes, pilot_J only for the
    // physical pump, the measured signals everywhere.
    void availability() {
        using experiment::LaneKind;
        using experiment::SignalId;
        const auto& pilot = experiment::signal(SignalId::PilotEnergy);
        QVERIFY(experiment::meaningfulOn(pilot, LaneKind::Simulated, true));
        QVERIFY(!experiment::meaningfulOn(pilot, LaneKind::Simulated, false));
        QVERIFY(!experiment::meaningfulOn(pilot, LaneKind::Hardware, true));
        QVERIFY(!experiment::meaningfulOn(experiment::signal(SignalId::UsefulEnergy),
                                          LaneKind::Hardware, false));
        QVERIFY(experiment::meaningfulOn(experiment::signal(SignalId::SupplyEnergy),
                                         LaneKind::Hardware, false));
        QVERIFY(
            experiment::meaningfulOn(experiment::signal(SignalId::Ps), LaneKind::Hardware, false));
        QCOMPARE(experiment::findSignal("pilot_J"), &pilot);
        QVERIFY(experiment::findSignal("nope") == nullptr);
        Sample s;
        s.x_m = 0.25;
        s.xd_m = 0.2;
        QCOMPARE(experiment::signal(SignalId::TrackingError).get(s), 0.25 - 0.2);  // e = x - x_d
    }

    // writeRecording (the GUI's exports) writes what readRecordingSamples and replay read back:
    // every lane, every recorded signal, the extra header kept; lanes of unequal length give
    // the ticks they all have.
    void writeRecordingReadsBack_data() {
        QTest::addColumn<QString>("file");
        QTest::addColumn<double>("tolerance");
        QTest::addColumn<bool>("twin");
        QTest::newRow("csv (%.9g)") << "w.csv" << 5e-9 << false;
        QTest::newRow("mat (binary doubles)") << "w.mat" << 0.0 << false;
        QTest::newRow("csv with twin residuals") << "w.csv" << 5e-9 << true;
        QTest::newRow("mat with twin residuals") << "w.mat" << 0.0 << true;
    }
    void writeRecordingReadsBack() {
        QFETCH(QString, file);
        QFETCH(double, tolerance);
        QFETCH(bool, twin);
        QTemporaryDir dir;
        const std::string path = dir.filePath(file).toStdString();
        auto info = infoFor({model::SupplyKind::Vspc, model::SupplyKind::LoadSensing});
        info.twin = twin;
        std::vector<std::vector<Sample>> lanes(2);
        for (std::size_t k = 0; k < 5000; ++k) {
            for (int l = 0; l < 2; ++l)
                lanes[l].push_back(distinctSample(l, static_cast<int>(info.supplies[l]), k));
            lanes[1].back().t_s = lanes[0].back().t_s;
            lanes[1].back().xd_m = lanes[0].back().xd_m;
            lanes[1].back().xdDot_m_s = lanes[0].back().xdDot_m_s;
        }
        lanes[1].pop_back();  // the last tick is not in every lane
        std::vector<std::span<const Sample>> spans(lanes.begin(), lanes.end());
        const nlohmann::json extra = {
            {"run", {{"label", "run 3"}, {"events", {{{"kind", "start"}}}}}}};
        QCOMPARE(io::writeRecording(path, info, spans, extra), std::size_t{4999});
        std::size_t ticks = 0;
        bool equal = true;
        std::string firstDiff;
        const auto rec = io::readRecordingSamples(path, [&](std::span<const Sample> got) {
            for (std::size_t l = 0; l < got.size(); ++l) {
                const Sample& want = lanes[l][ticks];
                std::vector<const experiment::SignalDef*> recorded(experiment::kLaneSignals.begin(),
                                                                   experiment::kLaneSignals.end());
                if (twin) recorded.insert(recorded.end(), experiment::kTwinLaneSignals.begin(), experiment::kTwinLaneSignals.end());
                for (const auto* d : recorded) {
                    if (!near(d->get(got[l]), d->get(want), tolerance) && equal) {
                        equal = false;
                        firstDiff = std::string(d->name) + " lane " + std::to_string(l) + " tick " +
                                    std::to_string(ticks);
                    }
                }
                for (const auto* d : experiment::kRunSignals) {
                    if (!near(d->get(got[l]), d->get(want), tolerance) && equal) {
                        equal = false;
                        firstDiff = std::string(d->name) + " tick " + std::to_string(ticks);
                    }
                }
                if (got[l].tick != ticks || got[l].supply != static_cast<int>(info.supplies[l]))
                    equal = false;
            }
            ++ticks;
        });
        QVERIFY2(equal, firstDiff.c_str());
        QCOMPARE(ticks, std::size_t{4999});
        QVERIFY(rec.complete);
        QCOMPARE(rec.header.at("run"), extra.at("run"));
        QCOMPARE(rec.info.supplies, info.supplies);
        const auto replay = io::replayRecording(path);
        QCOMPARE(replay.rows, std::size_t{4999});
        QCOMPARE(replay.source, std::string("load_sensing"));
    }

    void writeRecordingRefusesBadInput() {
        QTemporaryDir dir;
        const auto info = infoFor({model::SupplyKind::Fixed});
        std::vector<Sample> one(3);
        std::vector<std::span<const Sample>> lanes{one};
        std::vector<std::span<const Sample>> two{one, one};
        QVERIFY_THROWS_EXCEPTION(
            std::invalid_argument,
            io::writeRecording(dir.filePath("x.txt").toStdString(), info, lanes));
        QVERIFY_THROWS_EXCEPTION(
            std::invalid_argument,
            io::writeRecording(dir.filePath("x.csv").toStdString(), info, two));
        // The extra header adds keys; it does not replace the recorder's own.
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                                 io::writeRecording(dir.filePath("x.csv").toStdString(), info,
                                                    lanes, {{"format", "x"}}));
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                                 io::headerJson(info, nlohmann::json::array()));
        QCOMPARE(io::headerJson(info, nullptr), io::headerJson(info));
    }

    // A full disk (a real one: ScopedTmpfs.h): the error names the file and ENOSPC's reason.
    void writeRecordingOnFullDisk_data() {
        QTest::addColumn<QString>("file");
        QTest::newRow("csv") << "x.csv";
        QTest::newRow("mat") << "x.mat";
    }
    void writeRecordingOnFullDisk() {
        QFETCH(QString, file);
        QTemporaryDir dir;
        const test::ScopedTmpfs disk(dir.path().toStdString(), "200k");
        QVERIFY2(disk.mounted(), disk.error().c_str());
        const std::string path = dir.filePath(file).toStdString();
        const auto info = infoFor(
            {model::SupplyKind::Fixed, model::SupplyKind::Vspc, model::SupplyKind::LoadSensing});
        std::vector<std::vector<Sample>> lanes(3);
        for (std::size_t k = 0; k < 20000;
             ++k) {  // 20000 rows of 69 values: MBs, far beyond 200 kB
            for (int l = 0; l < 3; ++l) lanes[l].push_back(distinctSample(l, l, k));
        }
        std::vector<std::span<const Sample>> spans(lanes.begin(), lanes.end());
        std::string error;
        try {
            io::writeRecording(path, info, spans);
        } catch (const std::runtime_error& e) {
            error = e.what();
        }
        QVERIFY2(error.find("No space left on device") != std::string::npos, error.c_str());
        QVERIFY2(error.find(dir.path().toStdString()) != std::string::npos, error.c_str());
        // What was flushed before the disk filled is left, a recording cut short: the reader
        // takes it and says it is incomplete (no CSV trailer, a chunked MAT file).
        std::size_t rows = 0;
        const auto rec = io::readRecording(
            path, [&](const std::vector<std::string>&, const double*) { ++rows; });
        QVERIFY(!rec.complete);
        QVERIFY(rows < 20000);
    }
};

QTEST_APPLESS_MAIN(TestSignals)
#include "tst_signals.moc"
