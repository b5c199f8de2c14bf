// Recordings (io/Recorder.h, io/Replay.h): CSV and MAT v5 round trips of a run, the file is
// valid while the run is still going (flushed, chunked MAT), replay's paper-style energies
// agree with the runner's, and bad paths are refused before any work.
#include <QTemporaryDir>
#include <QtTest>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <matio.h>

#include <nlohmann/json.hpp>

#include "experiment/ExperimentRunner.h"
#include "io/Recorder.h"
#include "io/Replay.h"

using namespace ehss;

namespace {

experiment::RunnerConfig shortRun(double duration) {
    experiment::RunnerConfig cfg;
    cfg.experiment = experiment::makeBuiltinExperiment("harmonic");
    cfg.experiment.duration_s = duration;
    cfg.params = cfg.experiment.applyTo(model::ParameterSet{});
    cfg.experiment.overrides.clear();
    return cfg;
}

io::RecordingInfo infoFor(const experiment::RunnerConfig& cfg) { return io::recordingInfo(cfg, cfg.params, "reference"); }

// A hand-made recording: header JSON, column names, rows (row-major).
void writeCsv(const std::string& path, const nlohmann::json& header, const std::vector<std::string>& cols,
              const std::vector<std::vector<double>>& rows, bool trailer = true) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fprintf(f, "# %s\n", header.dump().c_str());
    for (std::size_t i = 0; i < cols.size(); ++i) std::fprintf(f, "%s%s", i ? "," : "", cols[i].c_str());
    std::fputc('\n', f);
    for (const auto& r : rows) {
        for (std::size_t i = 0; i < r.size(); ++i) std::fprintf(f, "%s%.9g", i ? "," : "", r[i]);
        std::fputc('\n', f);
    }
    if (trailer) std::fprintf(f, "# end: %zu rows\n", rows.size());
    std::fclose(f);
}

// A final-form MAT recording (one column variable per signal), written with matio;
// `complexVar` is written as a complex variable (imaginary part 1) and `chunked` stores the
// rows as one chunk_000001 matrix instead.
void writeMat(const std::string& path, const nlohmann::json& header, const std::vector<std::string>& cols,
              std::size_t rows, const std::string& complexVar = {}, bool chunked = false) {
    mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
    QVERIFY(mat);
    auto charVar = [&](const char* name, const std::string& text) {
        size_t dims[2] = {1, text.size()};
        matvar_t* v = Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(text.data()), 0);
        Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE);
        Mat_VarFree(v);
    };
    std::string names;
    for (std::size_t i = 0; i < cols.size(); ++i) names += (i ? "," : "") + cols[i];
    charVar("header_json", header.dump());
    charVar("signal_names", names);
    std::vector<double> re(rows * (chunked ? cols.size() : 1), 1.5), im(re.size(), 1.0);
    auto write = [&](const std::string& name, size_t r, size_t c) {
        size_t dims[2] = {r, c};
        mat_complex_split_t z{re.data(), im.data()};
        const bool cx = name == complexVar;
        matvar_t* v = Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                                    cx ? static_cast<void*>(&z) : re.data(), cx ? MAT_F_COMPLEX : 0);
        Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE);
        Mat_VarFree(v);
    };
    if (chunked) {
        write("chunk_000001", rows, cols.size());
    } else {
        for (auto c : cols) {
            for (char& ch : c) {
                if (ch == '.') ch = '_';
            }
            write(c, rows, 1);
        }
    }
    Mat_Close(mat);
}

// Raw MAT v5 words appended to a file (a hostile variable after a valid recording).
void appendWords(const std::string& path, const std::vector<std::uint32_t>& words) {
    std::FILE* f = std::fopen(path.c_str(), "ab");
    std::fwrite(words.data(), 4, words.size(), f);
    std::fclose(f);
}

nlohmann::json headerWith(const std::vector<model::SupplyKind>& supplies) {
    auto cfg = shortRun(1.0);
    cfg.supplies = supplies;
    return io::headerJson(infoFor(cfg));
}

std::vector<std::string> columnsFor(const std::vector<model::SupplyKind>& supplies) {
    auto cfg = shortRun(1.0);
    cfg.supplies = supplies;
    return io::recordingColumns(infoFor(cfg));
}

sim::IntegratorConfig rk4() {
    sim::IntegratorConfig c;
    c.rk4Substeps = 5;
    return c;
}

}  // namespace

class TestIo : public QObject {
    Q_OBJECT
private slots:
    void roundTripAndReplay_data() {
        QTest::addColumn<QString>("ext");
        QTest::newRow("csv") << ".csv";
        QTest::newRow("mat") << ".mat";
    }
    void roundTripAndReplay() {
        QFETCH(QString, ext);
        QTemporaryDir dir;
        const std::string path = dir.filePath("run" + ext).toStdString();
        const auto cfg = shortRun(2.0);
        experiment::RunResult res;
        {
            io::Recorder rec(path, infoFor(cfg));
            res = experiment::runSimulation(cfg, rk4(), {&rec});
            rec.close();
            QCOMPARE(rec.rowsWritten(), std::uint64_t(2000));
            QCOMPARE(rec.dropped(), std::uint64_t(0));
        }
        QVERIFY(res.ok);
        std::size_t rows = 0;
        double lastT = -1, lastSupply = 0;
        const auto r = io::readRecording(path, [&](const std::vector<std::string>& cols, const double* row) {
            QCOMPARE(cols[0], std::string("t_s"));
            QVERIFY(row[0] > lastT);
            lastT = row[0];
            lastSupply = row[3 + 2 * io::perLaneSignalCount() + 11];  // load_sensing.supply_J
            ++rows;
        });
        QVERIFY(r.complete);
        QCOMPARE(rows, std::size_t(2000));
        QCOMPARE(r.columns.size(), std::size_t(3 + 3 * io::perLaneSignalCount()));
        QCOMPARE(r.columns[3 + 2 * io::perLaneSignalCount() + 11], std::string("load_sensing.supply_J"));
        QVERIFY(r.info.params == cfg.params);
        QVERIFY(lastSupply > 0 && lastSupply <= res.lane(model::SupplyKind::LoadSensing)->energy_J);

        const auto rep = io::replayRecording(path);
        QCOMPARE(rep.source, std::string("load_sensing"));
        QVERIFY(std::abs(rep.duration_s - 2.0) < 1e-9);
        // The runner's paper-style figures integrate the same ps trace (trapezoid over the
        // ticks, plus the exact quadrature for the last interval): 0.5 % covers the difference
        // between the tick trapezoid and the exact integral over 2000 ticks.
        QVERIFY(std::abs(rep.fixed_J - res.paperFixed_J) < 1e-9 * res.paperFixed_J);
        QVERIFY2(std::abs(rep.vspc_J - res.paperVspc_J) < 5e-3 * res.paperVspc_J,
                 qPrintable(QString("%1 vs %2").arg(rep.vspc_J).arg(res.paperVspc_J)));
        const double exact = res.lane(model::SupplyKind::LoadSensing)->energy_J;
        // integral(ps Q_pump) from 1 kHz samples vs the exact quadrature: 2 % (the flow steps
        // with the valve inside each tick).
        QVERIFY2(std::abs(rep.loadSensing_J - exact) < 0.02 * exact,
                 qPrintable(QString("%1 vs %2").arg(rep.loadSensing_J).arg(exact)));
    }

    // While the run goes on the file is valid up to the last flush (<= 100 ms old).
    void validBeforeClose_data() {
        QTest::addColumn<QString>("ext");
        QTest::newRow("csv") << ".csv";
        QTest::newRow("mat chunked") << ".mat";
    }
    void validBeforeClose() {
        QFETCH(QString, ext);
        QTemporaryDir dir;
        const std::string path = dir.filePath("live" + ext).toStdString();
        const auto cfg = shortRun(1.0);
        io::Recorder rec(path, infoFor(cfg), io::RingFullPolicy::Drop);
        experiment::Sample s;
        for (std::uint64_t k = 0; k < 300; ++k) {
            for (int lane = 0; lane < 3; ++lane) {
                s.tick = k;
                s.lane = lane;
                s.t_s = k * 1e-3;
                s.ps_Pa = 14e5;
                rec.onSample(s);
            }
        }
        std::size_t rows = 0;
        bool complete = true;
        double lastT = -1.0;
        // Bounded wait: the writer flushes every 50 ms.
        for (int i = 0; i < 100 && rows < 300; ++i) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            rows = 0;
            complete = io::readRecording(path, [&](const std::vector<std::string>&, const double* row) {
                           ++rows;
                           lastT = row[0];
                       }).complete;
        }
        QCOMPARE(rows, std::size_t(300));
        QVERIFY(std::abs(lastT - 0.299) < 1e-12);
        if (ext == ".mat") QVERIFY(!complete);
        rec.close();
        rows = 0;
        QVERIFY(io::readRecording(path, [&](const std::vector<std::string>&, const double*) { ++rows; }).complete);
        QCOMPARE(rows, std::size_t(300));
    }

    void badPaths_data() {
        QTest::addColumn<QString>("path");
        QTest::addColumn<QString>("expected");
        QTest::newRow("extension") << "run.txt" << "must end in .csv or .mat";
        QTest::newRow("no directory") << "/nonexistent-dir/run.csv" << "does not exist";
        QTest::newRow("is a directory") << "/tmp" << "must end in";
    }
    void badPaths() {
        QFETCH(QString, path);
        QFETCH(QString, expected);
        try {
            io::validateRecordPath(path.toStdString());
            QFAIL("no error");
        } catch (const std::invalid_argument& e) {
            QVERIFY2(QString(e.what()).contains(expected), e.what());
        }
    }


    // Recordings that are not what they claim: each is refused with the file and the problem
    // (std::invalid_argument: exit 2 from ehss-cli replay), never a crash, never a row handed to
    // the caller before the header and the columns are checked, never a value dumped whole.
    void replayRejectsBadRecordings_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QString>("expected");
        QTest::newRow("csv header lists no supplies") << "no-supplies.csv" << "lists no supply";
        QTest::newRow("mat header lists no supplies") << "no-supplies.mat" << "lists no supply";
        QTest::newRow("csv lane columns incomplete") << "short-lane.csv" << "columns do not match";
        QTest::newRow("mat lane columns incomplete") << "short-lane.mat" << "columns do not match";
        QTest::newRow("mat complex signal") << "complex.mat" << "'fixed_ps_Pa' is complex";
        QTest::newRow("mat complex chunk") << "complex-chunk.mat" << "'chunk_000001' is complex";
        // Declared sizes that do not fit the bytes holding them, refused before matio allocates
        // (io/MatStructure.h; fuzz_recording_mat: 8 GB for a struct field's dimensions).
        QTest::newRow("mat struct field dims 4 GB") << "struct-dims.mat" << "dimensions of 4294967288 bytes";
        QTest::newRow("mat cell of 1e9 members") << "cell.mat" << "a cell declares 1000000000 members";
        QTest::newRow("mat array larger than its data") << "array.mat" << "an array of 1000000 elements whose data holds 1";
        QTest::newRow("csv 8 kB supply name") << "long-value.csv" << "unknown supply 'xxxxxxxx";
        QTest::newRow("csv format not a string") << "format-number.csv" << "not an ehss-lab recording";
        QTest::newRow("csv duplicate supply") << "twice.csv" << "listed twice";
        QTest::newRow("csv trailer row count") << "trailer.csv" << "the trailer says 3 rows, the file holds 2";
        // Through the model's JSON boundary (model/JsonFile.h), not a raw library message.
        QTest::newRow("csv header number overflows") << "overflow.csv" << "number '1e400' does not fit a double";
        QTest::newRow("csv header nested 50000 deep") << "deep.csv" << "nesting deeper than 64 levels";
    }
    void replayRejectsBadRecordings() {
        QFETCH(QString, name);
        QFETCH(QString, expected);
        QTemporaryDir dir;
        const std::string path = dir.filePath(name).toStdString();
        using model::SupplyKind;
        const std::vector<std::string> common = {"t_s", "xd_m", "xd_dot_m_s"};
        const std::vector<double> commonRow = {0.0, 0.0, 0.0};
        auto noSupplies = headerWith({SupplyKind::Fixed});
        noSupplies["supplies"] = nlohmann::json::array();
        noSupplies["signals"] = nlohmann::json::array();
        // One lane's name and ps_Pa but none of its other columns.
        const std::vector<std::string> shortLane = {"t_s", "xd_m", "xd_dot_m_s", "fixed.ps_Pa"};
        const auto fixed = headerWith({SupplyKind::Fixed});
        const auto fixedCols = columnsFor({SupplyKind::Fixed});
        const std::vector<double> fixedRow(fixedCols.size(), 1.0);
        if (name == "no-supplies.csv") writeCsv(path, noSupplies, common, {commonRow, commonRow});
        else if (name == "no-supplies.mat") writeMat(path, noSupplies, common, 2);
        else if (name == "short-lane.csv") writeCsv(path, fixed, shortLane, {{0, 0, 0, 1e6}, {1e-3, 0, 0, 1e6}});
        else if (name == "short-lane.mat") writeMat(path, fixed, shortLane, 2);
        else if (name == "complex.mat") writeMat(path, fixed, fixedCols, 2, "fixed_ps_Pa");
        else if (name == "complex-chunk.mat") writeMat(path, fixed, fixedCols, 2, "chunk_000001", true);
        else if (name == "struct-dims.mat" || name == "cell.mat" || name == "array.mat") {
            writeMat(path, fixed, fixedCols, 2);
            const std::uint32_t flags = 6, dims = 5, small = 1u << 16;
            if (name == "struct-dims.mat") {  // struct p with field a, whose dimensions claim 4 GB
                appendWords(path, {14, 96, flags, 8, 2, 0, dims, 8, 1, 1, small | 1, 'p', (4u << 16) | 5, 8, 1, 8, 'a', 0,
                                   14, 24, flags, 8, 6, 0, dims, 0xFFFFFFF8u});
            } else if (name == "cell.mat") {
                appendWords(path, {14, 40, flags, 8, 1, 0, dims, 8, 1000000000, 1, small | 1, 'c'});
            } else {
                appendWords(path, {14, 56, flags, 8, 6, 0, dims, 8, 1000000, 1, small | 1, 'd', 9, 8, 0, 0});
            }
        }
        else if (name == "long-value.csv") {
            auto h = fixed;
            h["supplies"] = {std::string(8192, 'x')};
            writeCsv(path, h, fixedCols, {fixedRow});
        } else if (name == "format-number.csv") {
            auto h = fixed;
            h["format"] = 1;
            writeCsv(path, h, fixedCols, {fixedRow});
        } else if (name == "twice.csv") {
            auto h = fixed;
            h["supplies"] = {"fixed", "fixed"};
            writeCsv(path, h, fixedCols, {fixedRow});
        } else if (name == "overflow.csv" || name == "deep.csv") {
            std::FILE* f = std::fopen(path.c_str(), "w");
            if (name == "overflow.csv") std::fputs("# {\"format\": \"ehss-lab recording 1\", \"sample_time_s\": 1e400}\n", f);
            else std::fputs(("# " + std::string(50000, '[') + "\n").c_str(), f);
            std::fputs("t_s,xd_m\n0,0\n", f);
            std::fclose(f);
        } else if (name == "trailer.csv") {
            writeCsv(path, fixed, fixedCols, {fixedRow, fixedRow}, false);
            std::FILE* f = std::fopen(path.c_str(), "a");
            std::fputs("# end: 3 rows\n", f);
            std::fclose(f);
        }
        std::size_t rowsSeen = 0;
        try {
            io::readRecording(path, [&](const std::vector<std::string>&, const double*) { ++rowsSeen; });
            io::replayRecording(path);
            QFAIL("accepted");
        } catch (const std::invalid_argument& e) {
            const QString msg = e.what();
            QVERIFY2(msg.contains(expected) && msg.contains(QString::fromStdString(path)), e.what());
            QVERIFY2(msg.size() < 400, qPrintable(QString("message of %1 characters").arg(msg.size())));
        }
        if (name.startsWith("short-lane") || name.startsWith("no-supplies")) QCOMPARE(rowsSeen, std::size_t(0));
    }

    // A recording re-saved compressed (as MATLAB's save -v7 does) passes the structure check
    // (io/MatStructure.h inflates each variable: the params struct whole, the signals' headers)
    // and reads back the same rows.
    void compressedMatRecordingReads() {
        QTemporaryDir dir;
        const std::string plain = dir.filePath("plain.mat").toStdString();
        const std::string packed = dir.filePath("packed.mat").toStdString();
        const auto cfg = shortRun(0.5);
        {
            io::Recorder rec(plain, infoFor(cfg));
            QVERIFY(experiment::runSimulation(cfg, rk4(), {&rec}).ok);
            rec.close();
        }
        mat_t* in = Mat_Open(plain.c_str(), MAT_ACC_RDONLY);
        mat_t* out = Mat_CreateVer(packed.c_str(), nullptr, MAT_FT_MAT5);
        QVERIFY(in && out);
        int vars = 0;
        bool sawStruct = false;
        while (matvar_t* v = Mat_VarReadNext(in)) {
            sawStruct = sawStruct || v->class_type == MAT_C_STRUCT;
            QCOMPARE(Mat_VarWrite(out, v, MAT_COMPRESSION_ZLIB), 0);
            Mat_VarFree(v);
            ++vars;
        }
        Mat_Close(in);
        Mat_Close(out);
        QVERIFY(vars > 10 && sawStruct);
        auto rowsOf = [](const std::string& path) {
            std::vector<double> all;
            const auto r = io::readRecording(path, [&](const std::vector<std::string>& cols, const double* row) {
                all.insert(all.end(), row, row + cols.size());
            });
            return std::make_pair(r.complete, all);
        };
        const auto a = rowsOf(plain), b = rowsOf(packed);
        QVERIFY(a.first && b.first);
        QCOMPARE(b.second.size(), std::size_t(500) * (3 + 3 * io::perLaneSignalCount()));
        QVERIFY(a.second == b.second);
    }

    // A CSV recording cut short (crash, full disk) has no "# end" trailer: it replays as
    // incomplete, up to its last whole row; the complete one replays as complete.
    void truncatedCsvIsIncomplete() {
        QTemporaryDir dir;
        const std::string path = dir.filePath("cut.csv").toStdString();
        const auto cfg = shortRun(0.5);
        {
            io::Recorder rec(path, infoFor(cfg));
            experiment::runSimulation(cfg, rk4(), {&rec});
            rec.close();
        }
        QVERIFY(io::replayRecording(path).complete);
        QCOMPARE(io::replayRecording(path).rows, std::size_t(500));
        const auto size = std::filesystem::file_size(path);
        std::filesystem::resize_file(path, size - size / 3);  // mid-row, trailer gone
        const auto rep = io::replayRecording(path);
        QVERIFY(!rep.complete);
        QVERIFY(rep.rows > 100 && rep.rows < 500);
        QVERIFY(!io::toJson(rep)["complete"].get<bool>());
    }

    // A recording without a lane could not be replayed: refused before the file is created.
    void recorderRefusesNoSupplies() {
        QTemporaryDir dir;
        auto info = infoFor(shortRun(1.0));
        info.supplies.clear();
        const std::string path = dir.filePath("none.csv").toStdString();
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, io::Recorder(path, info));
        QVERIFY(!std::filesystem::exists(path));
    }

    void replayRejectsOtherFiles() {
        QTemporaryDir dir;
        const std::string path = dir.filePath("x.csv").toStdString();
        {
            std::FILE* f = std::fopen(path.c_str(), "w");
            std::fputs("# {\"format\": \"something else\"}\nt_s\n0\n", f);
            std::fclose(f);
        }
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, io::replayRecording(path));
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, io::replayRecording(dir.filePath("none.mat").toStdString()));
    }
};

QTEST_GUILESS_MAIN(TestIo)
#include "tst_io.moc"
