#pragma once
// Recordings of a run (ehss-cli run --record FILE.csv|FILE.mat, replay): every signal of every
// lane at the control rate, one row per tick:
//   t_s, xd_m, xd_dot_m_s, then per supply lane "<supply>.<signal>": x_m, v_m_s, p1_Pa, p2_Pa,
//   ps_Pa, psd_Pa, ps_cmd_Pa, u_V, u_rv_V, pump_flow_m3_s, margin_Pa, cumulative energies
//   supply_J, useful_J, metering_J, relief_J, leakage_J, friction_J, pilot_J, stored_J, and the
//   controller estimates theta1_m_s2, theta2_1_s, flags.
// The header (experiment, controller, profile, sample time, supplies, the full parameter set,
// names and units) is JSON: a '#' comment block in CSV, the char variable header_json in MAT.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment/Sample.h"
#include "model/Parameters.h"
#include "model/PlantParams.h"

namespace ehss::io {

struct RecordingInfo {
    std::string experiment, controller, profile;
    double sampleTime_s = 1e-3;
    std::vector<model::SupplyKind> supplies;
    model::ParameterSet params;
};

struct SignalSpec {
    const char* name;  // per-lane signals get "<supply>." prepended
    const char* unit;
};

// Column names and units in row order for the lanes of info.
std::vector<std::string> recordingColumns(const RecordingInfo& info, std::vector<std::string>* units = nullptr);
int perLaneSignalCount();
// Writes one lane's part of the row (perLaneSignalCount() values).
void laneValues(const experiment::Sample& s, double* out) noexcept;

nlohmann::json headerJson(const RecordingInfo& info);
RecordingInfo infoFromHeader(const nlohmann::json& header, const std::string& source);

// A recording read back (replay). Streaming: rows are handed to the callback one at a time,
// so a one-hour recording does not have to fit in memory.
struct RecordingReader {
    RecordingInfo info;
    std::vector<std::string> columns;
    bool complete = true;  // false: a chunked MAT file or a CSV without its trailer (crash, full disk)
};
// Throws std::invalid_argument naming the file on a missing file, bad format or bad header;
// the header and the columns are checked before onRow sees the first row.
RecordingReader readRecording(const std::string& path,
                              const std::function<void(const std::vector<std::string>& columns,
                                                       const double* row)>& onRow);

}  // namespace ehss::io
