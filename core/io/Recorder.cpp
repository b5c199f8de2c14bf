#include "io/Recorder.h"

#include <chrono>
#include <csignal>
#include <filesystem>
#include <vector>

#include "experiment/SignalCatalogue.h"
#include "io/RecordFormat.h"
#include "model/JsonFile.h"

namespace ehss::io {

namespace {
constexpr std::size_t kRingCapacity = 1 << 14;  // samples (~4 MB)
constexpr auto kFlushPeriod = std::chrono::milliseconds(50);
constexpr std::size_t kChunkRows = 4096;        // rows written per call at most
}  // namespace

void ignoreFileSizeSignal() { std::signal(SIGXFSZ, SIG_IGN); }

void validateRecordPath(const std::string& path) {
    namespace fs = std::filesystem;
    const fs::path p(path);
    const std::string ext = p.extension().string();
    if (ext != ".csv" && ext != ".mat") {
        throw std::invalid_argument("--record '" + path + "': the file must end in .csv or .mat");
    }
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        throw std::invalid_argument("--record '" + path + "': directory '" + dir.string() + "' does not exist");
    }
    if (fs::is_directory(p, ec)) throw std::invalid_argument("--record '" + path + "' is a directory");
    // A new path or a regular file to replace: a named pipe would block the open() for ever.
    if (const std::string bad = model::notRegularFileProblem(path, model::NewPath::Allowed); !bad.empty()) {
        throw std::invalid_argument("--record '" + path + "' " + bad + "; give a new file or a regular one to replace");
    }
}

Recorder::Recorder(const std::string& path, const RecordingInfo& info, RingFullPolicy policy)
    : path_(path), info_(info), policy_(policy), ring_(kRingCapacity) {
    validateRecordPath(path);
    if (info_.supplies.empty()) {
        throw std::invalid_argument("--record '" + path + "': no supply lane to record (replay needs at least one)");
    }
    const auto header = headerJson(info_);
    const auto columns = recordingColumns(info_);
    if (std::filesystem::path(path).extension() == ".csv") format_ = makeCsvFormat(path, header, columns);
    else format_ = makeMatFormat(path, header, columns);
    writer_ = std::thread([this] { writerLoop(); });
}

Recorder::~Recorder() {
    try {
        close();
    } catch (const std::exception&) {
    }
}

void Recorder::onSample(const experiment::Sample& s) noexcept {
    // Wait policy (batch runs only): yield until the writer makes room, so nothing is lost.
    // Drop policy: a full ring drops and counts the sample; the tick is never delayed.
    if (policy_ == RingFullPolicy::Wait) {
        while (ring_.freeSpace() == 0 && !failed_.load(std::memory_order_acquire)) std::this_thread::yield();
    }
    ring_.push(s);
}

void Recorder::writerLoop() {
    const std::size_t lanes = info_.supplies.size();
    const std::size_t per = experiment::laneSignalCount(info_.twin);
    const std::size_t cols = recordingRowWidth(lanes, info_.twin);
    std::vector<double> row(cols, 0.0), chunk;
    chunk.reserve(kChunkRows * cols);
    std::vector<experiment::Sample> batch(1024);
    auto lastFlush = std::chrono::steady_clock::now();
    std::size_t pendingRows = 0, unflushedRows = 0;
    try {
        for (;;) {
            const bool stopping = stop_.load(std::memory_order_acquire);
            const std::size_t n = ring_.popBulk(batch.data(), batch.size());
            for (std::size_t i = 0; i < n; ++i) {
                const auto& s = batch[i];
                const std::size_t lane = static_cast<std::size_t>(s.lane);
                if (lane >= lanes) continue;
                if (lane == 0) experiment::runValues(s, row.data());
                experiment::laneValues(s, &row[experiment::kRunSignals.size() + lane * per], info_.twin);
                if (lane + 1 == lanes) {
                    chunk.insert(chunk.end(), row.begin(), row.end());
                    ++pendingRows;
                    if (pendingRows == kChunkRows) {
                        format_->writeRows(chunk.data(), pendingRows, cols);
                        unflushedRows += pendingRows;
                        chunk.clear();
                        pendingRows = 0;
                    }
                }
            }
            const auto now = std::chrono::steady_clock::now();
            if ((now - lastFlush >= kFlushPeriod || (stopping && n == 0))) {
                if (pendingRows) {
                    format_->writeRows(chunk.data(), pendingRows, cols);
                    unflushedRows += pendingRows;
                    chunk.clear();
                    pendingRows = 0;
                }
                format_->flush();
                rows_ += unflushedRows;  // on disk (verified for MAT) from here on
                unflushedRows = 0;
                lastFlush = now;
            }
            if (stopping && n == 0 && ring_.size() == 0) break;
            if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
    } catch (const std::exception& e) {
        error_ = e.what();
        failed_.store(true, std::memory_order_release);
        // Keep draining so a Wait-policy producer never blocks forever.
        while (!stop_.load()) {
            ring_.popBulk(batch.data(), batch.size());
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
    }
}

std::string Recorder::closeReportingError() noexcept {
    try {
        close();
        return {};
    } catch (const std::exception& e) {
        return e.what();
    }
}

void Recorder::close() {
    if (closed_) return;
    closed_ = true;
    stop_.store(true, std::memory_order_release);
    if (writer_.joinable()) writer_.join();
    if (!error_.empty()) throw std::runtime_error(error_);  // names the file and the reason (errno)
    format_->finish();
}

}  // namespace ehss::io
