#include "io/Recording.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>

#include "control/Controller.h"
#include "experiment/ExperimentRunner.h"
#include "experiment/SignalCatalogue.h"
#include "io/RecordFormat.h"
#include "model/JsonFile.h"

namespace ehss::io {

using experiment::kLaneSignals;
using experiment::kRunSignals;

using experiment::kTwinLaneSignals;
using experiment::laneSignalCount;

RecordingInfo recordingInfo(const experiment::RunnerConfig& cfg, const model::ParameterSet& params,
                            const std::string& profile) {
    RecordingInfo info;
    info.experiment = cfg.experiment.id;
    info.controller = control::controllerName(cfg.controller);
    info.profile = profile;
    info.sampleTime_s = params.get("control.sample_time");
    info.experimentDuration_s = cfg.experiment.duration_s;
    info.supplies = cfg.supplies;
    info.params = params;
    info.twin = cfg.twin.enabled;
    return info;
}

int perLaneSignalCount(bool twin) { return static_cast<int>(laneSignalCount(twin)); }

std::size_t recordingRowWidth(std::size_t lanes, bool twin) noexcept {
    return kRunSignals.size() + lanes * laneSignalCount(twin);
}

void rowValues(const experiment::Sample* const* lanes, std::size_t laneCount, double* row, bool twin) noexcept {
    if (laneCount == 0) return;
    experiment::runValues(*lanes[0], row);
    for (std::size_t l = 0; l < laneCount; ++l) {
        experiment::laneValues(*lanes[l], row + kRunSignals.size() + l * laneSignalCount(twin), twin);
    }
}

void samplesFromRow(const RecordingInfo& info, const double* row, experiment::Sample* out) noexcept {
    for (std::size_t l = 0; l < info.supplies.size(); ++l) {
        experiment::Sample& s = out[l];
        s = experiment::Sample{};
        s.lane = static_cast<std::int32_t>(l);
        s.supply = static_cast<std::int32_t>(info.supplies[l]);
        experiment::setRunValues(row, s);
        experiment::setLaneValues(row + kRunSignals.size() + l * laneSignalCount(info.twin), s, info.twin);
    }
}

std::vector<std::string> recordingColumns(const RecordingInfo& info, std::vector<std::string>* units) {
    std::vector<std::string> c;
    c.reserve(recordingRowWidth(info.supplies.size(), info.twin));
    for (const auto* s : kRunSignals) {
        c.emplace_back(s->name);
        if (units) units->emplace_back(s->unit);
    }
    for (const auto k : info.supplies) {
        auto add = [&](const experiment::SignalDef* s) {
            c.push_back(std::string(model::supplyName(k)) + "." + std::string(s->name));
            if (units) units->emplace_back(s->unit);
        };
        for (const auto* s : kLaneSignals) add(s);
        if (info.twin) {
            for (const auto* s : kTwinLaneSignals) add(s);
        }
    }
    return c;
}

nlohmann::json headerJson(const RecordingInfo& info, const nlohmann::json& extra) {
    nlohmann::json j;
    j["format"] = "ehss-lab recording 1";
    j["experiment"] = info.experiment;
    j["controller"] = info.controller;
    j["profile"] = info.profile;
    j["sample_time_s"] = info.sampleTime_s;
    if (info.experimentDuration_s > 0.0) j["experiment_duration_s"] = info.experimentDuration_s;
    if (info.twin) j["twin"] = true;
    for (const auto k : info.supplies) j["supplies"].push_back(model::supplyName(k));
    std::vector<std::string> units;
    const auto cols = recordingColumns(info, &units);
    for (std::size_t i = 0; i < cols.size(); ++i) j["signals"].push_back({{"name", cols[i]}, {"unit", units[i]}});
    j["parameters"] = info.params.toJson();
    if (!extra.is_null()) {
        if (!extra.is_object()) throw std::invalid_argument("recording header: the extra header is not a JSON object");
        for (const auto& [key, value] : extra.items()) {
            if (j.contains(key)) {
                throw std::invalid_argument("recording header: the extra header redefines '" + key + "'");
            }
            j[key] = value;
        }
    }
    return j;
}

std::string errnoText(int err) {
    return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")";
}

std::string clipForMessage(const std::string& text, std::size_t max) {
    return text.size() <= max ? text : text.substr(0, max) + "...";
}

namespace {

// Every '...'-quoted part of an error message (a value from the file, as the JSON parser and
// the parameter checks quote it) cut to 80 characters, the whole message to 600.
std::string clipQuoted(const std::string& msg) {
    std::string out;
    std::size_t pos = 0;
    while (pos < msg.size()) {
        const auto open = msg.find('\'', pos);
        const auto close = open == std::string::npos ? std::string::npos : msg.find('\'', open + 1);
        if (close == std::string::npos) {
            out += msg.substr(pos);
            break;
        }
        out += msg.substr(pos, open + 1 - pos) + clipForMessage(msg.substr(open + 1, close - open - 1)) + "'";
        pos = close + 1;
    }
    return clipForMessage(out, 600);
}

}  // namespace

RecordingInfo infoFromHeader(const nlohmann::json& h, const std::string& src) {
    const auto format = h.is_object() ? h.find("format") : h.end();
    if (!h.is_object() || format == h.end() || !format->is_string() || *format != "ehss-lab recording 1") {
        throw std::invalid_argument(src + ": not an ehss-lab recording (header 'format' missing)");
    }
    RecordingInfo info;
    try {
        info.experiment = h.value("experiment", "");
        info.controller = h.value("controller", "");
        info.profile = h.value("profile", "");
        info.sampleTime_s = h.at("sample_time_s").get<double>();
        if (!(info.sampleTime_s > 0.0) || !std::isfinite(info.sampleTime_s)) {
            throw std::invalid_argument("'sample_time_s' must be a positive number of seconds");
        }
        if (h.contains("experiment_duration_s")) {
            const auto& d = h.at("experiment_duration_s");
            if (!d.is_number() || !(d.get<double>() > 0.0) || !std::isfinite(d.get<double>())) {
                throw std::invalid_argument("'experiment_duration_s' must be a positive number of seconds");
            }
            info.experimentDuration_s = d.get<double>();
        }
        if (h.contains("twin")) {
            if (!h.at("twin").is_boolean()) throw std::invalid_argument("'twin' must be true or false");
            info.twin = h.at("twin").get<bool>();
        }
        const auto& supplies = h.at("supplies");
        if (!supplies.is_array() || supplies.empty()) {
            throw std::invalid_argument("'supplies' lists no supply (a recording has at least one lane)");
        }
        for (const auto& s : supplies) {
            const auto k = model::parseSupplyKind(s.get<std::string>());
            if (std::find(info.supplies.begin(), info.supplies.end(), k) != info.supplies.end()) {
                throw std::invalid_argument("supply '" + s.get<std::string>() + "' listed twice");
            }
            info.supplies.push_back(k);
        }
        if (!h.contains("parameters") || !h.at("parameters").is_object()) {
            throw std::invalid_argument("'parameters' is not an object");
        }
    } catch (const std::exception& e) {
        throw std::invalid_argument(src + ": bad recording header (" + clipQuoted(e.what()) + ")");
    }
    info.params.mergeJson(h.at("parameters"), src + ": header parameters");
    return info;
}

namespace {

// readRecording; onChecked sees the reader's info and columns once they are checked, before the
// first row.
RecordingReader readChecked(const std::string& path, const std::function<void(const RecordingReader&)>& onChecked,
                            const RowCallback& onRow) {
    if (!std::filesystem::exists(path)) throw std::invalid_argument(path + ": no such recording");
    // Before open(): a named pipe would block it until a writer comes, a device never ends.
    if (const std::string bad = model::notRegularFileProblem(path, model::NewPath::Refused); !bad.empty()) {
        throw std::invalid_argument(path + ": cannot read the recording: it " + bad);
    }
    RecordingReader r;
    const auto ext = std::filesystem::path(path).extension().string();
    // The header and the columns are checked before the first row reaches onRow.
    auto onHeader = [&](const nlohmann::json& h, const std::vector<std::string>& columns) {
        r.info = infoFromHeader(h, path);
        r.header = h;
        r.columns = columns;
        if (columns != recordingColumns(r.info)) {
            throw std::invalid_argument(path + ": the columns do not match the header's supplies (" +
                                        std::to_string(columns.size()) + " columns, " +
                                        std::to_string(recordingColumns(r.info).size()) + " expected)");
        }
        if (onChecked) onChecked(r);
    };
    try {
        if (ext == ".csv") readCsvRecording(path, r.complete, onHeader, onRow);
        else if (ext == ".mat") readMatRecording(path, r.complete, onHeader, onRow);
        else throw std::invalid_argument(path + ": recording must end in .csv or .mat");
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(clipQuoted(e.what()));
    } catch (const nlohmann::json::exception& e) {
        throw std::invalid_argument(path + ": " + clipQuoted(e.what()));
    }
    return r;
}

}  // namespace

RecordingReader readRecording(const std::string& path,
                              const std::function<void(const std::vector<std::string>&, const double*)>& onRow) {
    return readChecked(path, nullptr, onRow);
}

RecordingReader readRecordingSamples(const std::string& path,
                                     const std::function<void(std::span<const experiment::Sample>)>& onTick) {
    RecordingInfo info;
    std::vector<experiment::Sample> lanes;
    std::uint64_t tick = 0;
    return readChecked(
        path,
        [&](const RecordingReader& r) {
            info = r.info;
            lanes.resize(info.supplies.size());
        },
        [&](const std::vector<std::string>&, const double* row) {
            samplesFromRow(info, row, lanes.data());
            for (auto& s : lanes) s.tick = tick;
            ++tick;
            onTick(lanes);
        });
}

void RecordingScan::addRow(double t_s, std::uint32_t flags) {
    const std::size_t k = s_.rows;
    const bool hold = (flags & experiment::kSampleHold) != 0;
    const bool wasHold = k > 0 && (lastFlags_ & experiment::kSampleHold) != 0;
    // A span grows by the time from the row before (a gap inside a trip is the trip's), or by
    // one sample time where the experiment time stands (a hold).
    const double step = k > 0 ? std::max(ts_, t_s - lastT_s_) : ts_;
    auto extend = [&](std::vector<RecordingSpan>& spans, std::uint32_t flag) {
        if ((flags & flag) == 0) return;
        if (k > 0 && (lastFlags_ & flag) != 0) {
            spans.back().rows += 1;
            spans.back().duration_s += step;
        } else {
            spans.push_back({t_s, ts_, k, 1});
        }
    };
    extend(s_.tripped, experiment::kSampleTripped);
    extend(s_.held, experiment::kSampleHold);
    if (k > 0 && !hold && !wasHold && t_s - lastT_s_ > 1.5 * ts_) {
        const double missing = t_s - lastT_s_ - ts_;
        s_.gaps.push_back({lastT_s_, missing, k, static_cast<std::size_t>(std::max(1.0, std::round(missing / ts_)))});
        s_.duration_s += missing;
    }
    s_.duration_s += ts_;
    s_.rows = k + 1;
    lastT_s_ = t_s;
    lastFlags_ = flags;
}

RecordingSummary RecordingScan::finish(bool complete) const {
    RecordingSummary out = s_;
    out.complete = complete;
    return out;
}

RecordingSummary summarizeRecording(const std::string& path, RecordingInfo* info) {
    std::optional<RecordingScan> scan;
    RecordingInfo header;
    std::vector<experiment::Sample> lanes;
    const RecordingReader r = readChecked(
        path,
        [&](const RecordingReader& checked) {
            header = checked.info;
            scan.emplace(header.sampleTime_s);
            lanes.resize(header.supplies.size());
        },
        [&](const std::vector<std::string>&, const double* row) {
            samplesFromRow(header, row, lanes.data());
            std::uint32_t flags = 0;
            for (const auto& s : lanes) flags |= s.flags;
            scan->addRow(lanes[0].t_s, flags);
        });
    if (info) *info = r.info;
    return scan->finish(r.complete);
}

std::size_t writeRecording(const std::string& path, const RecordingInfo& info,
                           std::span<const std::span<const experiment::Sample>> lanes,
                           const nlohmann::json& extraHeader) {
    const auto ext = std::filesystem::path(path).extension().string();
    if (ext != ".csv" && ext != ".mat") throw std::invalid_argument(path + ": the file must end in .csv or .mat");
    if (info.supplies.empty()) throw std::invalid_argument(path + ": no supply lane to write");
    if (lanes.size() != info.supplies.size()) {
        throw std::invalid_argument(path + ": " + std::to_string(lanes.size()) + " lanes of samples for " +
                                    std::to_string(info.supplies.size()) + " supplies");
    }
    std::size_t ticks = lanes[0].size();
    for (const auto& l : lanes) ticks = std::min(ticks, l.size());
    const auto header = headerJson(info, extraHeader);
    const auto columns = recordingColumns(info);
    std::unique_ptr<RecordFormat> format =
        ext == ".csv" ? makeCsvFormat(path, header, columns) : makeMatFormat(path, header, columns);
    constexpr std::size_t kChunkRows = 4096;
    const std::size_t width = recordingRowWidth(lanes.size(), info.twin);
    std::vector<double> chunk(kChunkRows * width);
    std::vector<const experiment::Sample*> tick(lanes.size());
    // Flushed (for MAT: verified on disk) after every chunk, so a full disk stops the export
    // at the chunk that hit it; the file is then left as a recording cut short.
    for (std::size_t first = 0; first < ticks; first += kChunkRows) {
        const std::size_t n = std::min(kChunkRows, ticks - first);
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t l = 0; l < lanes.size(); ++l) tick[l] = &lanes[l][first + i];
            rowValues(tick.data(), tick.size(), &chunk[i * width], info.twin);
        }
        format->writeRows(chunk.data(), n, width);
        format->flush();
    }
    format->finish();
    return ticks;
}

}  // namespace ehss::io
