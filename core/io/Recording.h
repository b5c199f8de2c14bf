#pragma once
// Recordings of a run (ehss-cli run --record FILE.csv|FILE.mat, replay, the GUI's exports):
// every recorded signal of every lane at the control rate, one row per tick: the run's
// signals (t_s, xd_m, xd_dot_m_s), then per supply lane "<supply>.<signal>" for each per-lane
// signal of experiment::kSignals (SignalCatalogue.h), in that order, then, in a run with a
// shadow twin (header "twin": true), the lane's twin residuals (r_x_m, ...).
// The header (experiment, controller, profile, sample time, supplies, the full parameter set,
// names and units, and what the writer adds: e.g. the GUI's run label, backend, parameter edits
// and run events under "run") is JSON: a '#' comment block in CSV, the char variable
// header_json in MAT.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment/Sample.h"
#include "model/Parameters.h"
#include "model/PlantParams.h"

namespace ehss::experiment {
struct RunnerConfig;
}

namespace ehss::io {

struct RecordingInfo {
    std::string experiment, controller, profile;
    double sampleTime_s = 1e-3;
    // The experiment's length without approach and hold (header experiment_duration_s; 0: not
    // recorded, as in recordings of earlier versions): a fit checks the rows against it.
    double experimentDuration_s = 0.0;
    std::vector<model::SupplyKind> supplies;
    model::ParameterSet params;
    bool twin = false;  // the lanes carry shadow-twin residuals (header "twin": true)
};

// The recording of a run of cfg: its experiment, controller, sample time, duration, supplies and
// twin, with params (the run's, the experiment's overrides applied) and the profile's text.
RecordingInfo recordingInfo(const experiment::RunnerConfig& cfg, const model::ParameterSet& params,
                            const std::string& profile);

// Column names and units in row order for the lanes of info.
std::vector<std::string> recordingColumns(const RecordingInfo& info, std::vector<std::string>* units = nullptr);
int perLaneSignalCount(bool twin = false);
// Values in a row of that many lanes (with twin residuals or without).
std::size_t recordingRowWidth(std::size_t lanes, bool twin = false) noexcept;
// One row from one sample per lane (lanes[0] gives the run's signals).
void rowValues(const experiment::Sample* const* lanes, std::size_t laneCount, double* row, bool twin = false) noexcept;
// The samples of one row: out[i] is lane i (lane, supply and the recorded signals set; tick 0).
void samplesFromRow(const RecordingInfo& info, const double* row, experiment::Sample* out) noexcept;

// extra: an object whose keys are added to the header (nullptr: none; the header is then the
// recorder's). Throws std::invalid_argument if extra is no object or redefines a key of its own.
nlohmann::json headerJson(const RecordingInfo& info, const nlohmann::json& extra = nullptr);
RecordingInfo infoFromHeader(const nlohmann::json& header, const std::string& source);

// A recording read back (replay). Streaming: rows are handed to the callback one at a time,
// so a one-hour recording does not have to fit in memory.
struct RecordingReader {
    RecordingInfo info;
    nlohmann::json header;  // as read, with what the writer added (headerJson's extra)
    std::vector<std::string> columns;
    bool complete = true;  // false: a chunked MAT file or a CSV without its trailer (crash, full disk)
};
// Throws std::invalid_argument naming the file on a missing file, bad format or bad header;
// the header and the columns are checked before onRow sees the first row.
RecordingReader readRecording(const std::string& path,
                              const std::function<void(const std::vector<std::string>& columns,
                                                       const double* row)>& onRow);

// readRecording with each row handed out as one sample per lane (lanes.size() = supplies);
// sample.tick counts the rows from 0.
RecordingReader readRecordingSamples(const std::string& path,
                                     const std::function<void(std::span<const experiment::Sample> lanes)>& onTick);

// What a recording holds beyond its header, for a list of recordings and a fit's warnings: its
// length and the spans where the run was not under normal control. Times are the experiment
// time t_s the rows carry (negative during the approach, standing still during a hold).
struct RecordingSpan {
    double t_s = 0.0;         // the span's first row (a gap: the row before it)
    double duration_s = 0.0;  // from its first row to one sample time after its last (a hold, whose
                              // time stands: rows x sample time; a gap: the time without rows)
    std::size_t firstRow = 0;  // index of its first row (a gap: of the row after it)
    std::size_t rows = 0;      // rows in it (a gap: the ticks missing)
};
struct RecordingSummary {
    std::size_t rows = 0;
    // Rows x sample time plus the gaps: the time the recording covers.
    double duration_s = 0.0;
    bool complete = true;
    // Rows flagged kSampleTripped in any lane: the safety supervisor wrote its safe output.
    std::vector<RecordingSpan> tripped;
    // Rows flagged kSampleHold: paused on the rig, the loop holding the reference.
    std::vector<RecordingSpan> held;
    // Ticks without a row (held-over communication failures, ticks the loop skipped): the
    // experiment time jumps by more than 1.5 sample times between two rows outside a hold.
    std::vector<RecordingSpan> gaps;
};

// Builds a RecordingSummary row by row (summarizeRecording, and a fit that reads the rows anyway).
class RecordingScan {
public:
    explicit RecordingScan(double sampleTime_s) : ts_(sampleTime_s) {}
    // One row: its experiment time and the OR of its lanes' flags.
    void addRow(double t_s, std::uint32_t flags);
    RecordingSummary finish(bool complete = true) const;

private:
    double ts_;
    RecordingSummary s_;
    double lastT_s_ = 0.0;
    std::uint32_t lastFlags_ = 0;
};

// Reads the recording's rows once (streaming) and summarises them; throws like readRecording.
// info (may be null) receives the header's info.
RecordingSummary summarizeRecording(const std::string& path, RecordingInfo* info = nullptr);

// A whole run written at once (the GUI's exports), CSV or MAT by the extension, in the format
// the recorder writes, so io::readRecording and ehss-cli replay read it: one row per tick for
// the ticks all lanes have (lanes[i] is the lane of info.supplies[i]). Every write, the flush and
// the close are checked. Throws std::invalid_argument on a bad path or lanes that do not match
// info, std::runtime_error naming the file and errno's reason on an I/O error (full disk); the
// file is then left as the recorder leaves one cut short (what was flushed; readRecording says
// complete = false). Returns the rows (ticks) written.
std::size_t writeRecording(const std::string& path, const RecordingInfo& info,
                           std::span<const std::span<const experiment::Sample>> lanes,
                           const nlohmann::json& extraHeader = nullptr);

}  // namespace ehss::io
