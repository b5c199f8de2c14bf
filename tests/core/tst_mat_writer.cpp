// The MAT recording writer keeps no state per chunk: writing 20,000 chunks (a 1 kHz hardware
// run's flushes over 17 minutes) leaves the heap as it was, to a small allowance; matio's
// Mat_VarWrite kept each variable's name (about 40 bytes a chunk: 800 kB here, ~3 MB per hour
// of a hardware run). The chunked file and its consolidation read back every row, in order.
#include <QTemporaryDir>
#include <QtTest>

#include <malloc.h>

#include <cstddef>
#include <vector>

#include "io/RecordFormat.h"
#include "io/Recording.h"
#include "model/PlantParams.h"

using namespace ehss;

namespace {

std::size_t heapInUse() { return mallinfo2().uordblks; }

io::RecordingInfo oneLane() {
    io::RecordingInfo info;
    info.experiment = "harmonic";
    info.controller = "absmc";
    info.profile = "paper";
    info.supplies = {model::SupplyKind::LoadSensing};
    return info;
}

// Row r's value in column c.
double value(std::size_t r, std::size_t c) { return 1e-3 * static_cast<double>(r) + static_cast<double>(c); }

// Reads every row; checks each value, returns the row count.
std::size_t readBack(const std::string& path, bool& complete) {
    std::size_t rows = 0;
    bool ok = true;
    io::readMatRecording(
        path, complete, [](const nlohmann::json&, const std::vector<std::string>&) {},
        [&](const std::vector<std::string>& columns, const double* row) {
            for (std::size_t c = 0; c < columns.size(); ++c) ok = ok && row[c] == value(rows, c);
            ++rows;
        });
    return ok ? rows : 0;
}

}  // namespace

class TestMatWriter : public QObject {
    Q_OBJECT
private slots:
    void noStatePerChunk() {
        QTemporaryDir dir;
        const std::string path = dir.filePath("rec.mat").toStdString();
        const io::RecordingInfo info = oneLane();
        const auto columns = io::recordingColumns(info);
        auto format = io::makeMatFormat(path, io::headerJson(info), columns);
        constexpr std::size_t kChunks = 20000;
        std::vector<double> row(columns.size());
        std::size_t r = 0;
        const auto writeChunk = [&] {
            for (std::size_t c = 0; c < columns.size(); ++c) row[c] = value(r, c);
            format->writeRows(row.data(), 1, columns.size());
            ++r;
            if (r % 50 == 0) format->flush();
        };
        for (std::size_t i = 0; i < 1000; ++i) writeChunk();  // buffers and caches settle
        const std::size_t before = heapInUse();
        for (std::size_t i = 1000; i < kChunks; ++i) writeChunk();
        format->flush();
        const std::size_t after = heapInUse();
        // 19,000 chunks: matio's directory grew by ~760 kB; 64 kB allows for allocator noise.
        QVERIFY2(after < before + 64 * 1024, qPrintable(QStringLiteral("heap grew by %1 bytes over %2 chunks")
                                                            .arg(static_cast<qlonglong>(after - before))
                                                            .arg(kChunks - 1000)));
        bool complete = true;
        QCOMPARE(readBack(path, complete), kChunks);  // the chunked file, while running
        QVERIFY(!complete);
        format->finish();
        QCOMPARE(readBack(path, complete), kChunks);  // consolidated
        QVERIFY(complete);
    }
};

QTEST_GUILESS_MAIN(TestMatWriter)
#include "tst_mat_writer.moc"
