#pragma once
// Incremental recorder: a SampleSink whose onSample() only copies the sample into a lock-free
// ring (no file I/O, no allocation, no lock on the 1 kHz path); a writer thread drains the
// ring, assembles one row per tick and writes it. It flushes at least every 50 ms, so a crash
// loses at most the last 100 ms and the file is valid up to the last flush. Memory is bounded
// by the ring and one chunk of rows, whatever the run's length.
//
// CSV: '#' JSON header block, a row of column names, rows of numbers (%.9g), and at close()
// the trailer "# end: N rows" (a file without it was cut short: replay says incomplete). A
// failed write cuts the file back to its last whole row on disk (no partial row is left).
// MAT v5: while running, header_json, signal_names, params (struct; written by matio) and one
// double matrix chunk_NNNNNN (rows x columns) per flush (appended with write(2): no state per
// chunk stays in memory); close() consolidates into one column variable per signal (name
// with '.' -> '_') plus params and header_json, streamed column by column (a MiB in memory at
// a time) to FILE.tmp and renamed over FILE only once FILE.tmp is verified whole and synced,
// so the file is valid at every moment. Every write is checked (matio ignores short writes:
// each flush verifies on disk what was written); the first error (e.g. a full disk, with
// errno's reason) stops the recording, leaves the file as it was at the last good flush, and
// close() throws.
#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "experiment/SampleRing.h"
#include "io/Recording.h"

namespace ehss::io {

enum class RingFullPolicy {
    Wait,  // batch runs: the producer yields until the writer makes room (no sample lost)
    Drop,  // paced/hardware runs: drop and count, never delay the tick
};

class RecordFormat;  // CSV or MAT writer (RecordFormat.h)

class Recorder final : public experiment::SampleSink {
public:
    // Validates the path (extension .csv or .mat, writable directory) and opens the file
    // before any run starts; throws std::invalid_argument with the path and the reason.
    Recorder(const std::string& path, const RecordingInfo& info,
             RingFullPolicy policy = RingFullPolicy::Wait);
    ~Recorder() override;  // close()s, swallowing errors

    void onSample(const experiment::Sample& s) noexcept override;
    // Drains, writes, finalises and joins the writer. Throws std::runtime_error on I/O errors.
    void close();
    // close(), its error (e.g. "x.mat: No space left on device") returned instead of thrown;
    // empty when the recording is complete.
    std::string closeReportingError() noexcept;

    // The writer stopped on an I/O error (a full disk, a file size limit): any thread, never
    // the 1 kHz path. The recording is over from then on (the file as at its last whole row or
    // chunk, see above); error() names the file, what failed and errno; close() throws it.
    bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }
    const std::string& error() const noexcept { return error_; }  // valid once failed()

    std::uint64_t dropped() const noexcept { return ring_.dropped(); }
    std::uint64_t rowsWritten() const noexcept { return rows_.load(); }  // flushed without error
    const std::string& path() const noexcept { return path_; }

private:
    void writerLoop();

    std::string path_;
    RecordingInfo info_;
    RingFullPolicy policy_;
    std::unique_ptr<RecordFormat> format_;
    experiment::SpscRing<experiment::Sample> ring_;
    std::atomic<bool> stop_{false};
    std::atomic<std::uint64_t> rows_{0};
    std::string error_;  // written by the writer thread before failed_ is set
    std::atomic<bool> failed_{false};
    std::thread writer_;
    bool closed_ = false;
};

// A file size limit (RLIMIT_FSIZE, `ulimit -f`) kills a process with SIGXFSZ by default, in the
// middle of a rig run; ignored, the write fails with EFBIG and the recorder reports it like a
// full disk (the run then stops safely or goes on, as its setup says). The programs that record
// (ehss-cli, ehss-lab) call this once at start.
void ignoreFileSizeSignal();

// Checks that path can be recorded to (extension, directory exists and is writable).
void validateRecordPath(const std::string& path);

}  // namespace ehss::io
