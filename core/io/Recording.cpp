#include "io/Recording.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "io/RecordFormat.h"

namespace ehss::io {

namespace {

constexpr SignalSpec kCommon[] = {{"t_s", "s"}, {"xd_m", "m"}, {"xd_dot_m_s", "m/s"}};
constexpr SignalSpec kLane[] = {
    {"x_m", "m"},          {"v_m_s", "m/s"},       {"p1_Pa", "Pa"},          {"p2_Pa", "Pa"},
    {"ps_Pa", "Pa"},       {"psd_Pa", "Pa"},       {"ps_cmd_Pa", "Pa"},      {"u_V", "V"},
    {"u_rv_V", "V"},       {"pump_flow_m3_s", "m^3/s"}, {"margin_Pa", "Pa"}, {"supply_J", "J"},
    {"useful_J", "J"},     {"metering_J", "J"},    {"relief_J", "J"},        {"leakage_J", "J"},
    {"friction_J", "J"},   {"pilot_J", "J"},       {"stored_J", "J"},        {"theta1_m_s2", "m/s^2"},
    {"theta2_1_s", "1/s"}, {"flags", "1"},
};

}  // namespace

int perLaneSignalCount() { return static_cast<int>(std::size(kLane)); }

void laneValues(const experiment::Sample& s, double* o) noexcept {
    const double v[] = {s.x_m,      s.v_m_s,     s.p1_Pa,      s.p2_Pa,     s.ps_Pa,     s.psd_Pa,
                        s.psCmd_Pa, s.u_V,       s.urv_V,      s.pumpFlow_m3_s, s.margin_Pa, s.supply_J,
                        s.useful_J, s.metering_J, s.relief_J,  s.leakage_J, s.friction_J, s.pilot_J,
                        s.stored_J, s.theta1,    s.theta2,     static_cast<double>(s.flags)};
    static_assert(std::size(v) == std::size(kLane));
    for (std::size_t i = 0; i < std::size(v); ++i) o[i] = v[i];
}

std::vector<std::string> recordingColumns(const RecordingInfo& info, std::vector<std::string>* units) {
    std::vector<std::string> c;
    for (const auto& s : kCommon) {
        c.push_back(s.name);
        if (units) units->push_back(s.unit);
    }
    for (const auto k : info.supplies) {
        for (const auto& s : kLane) {
            c.push_back(std::string(model::supplyName(k)) + "." + s.name);
            if (units) units->push_back(s.unit);
        }
    }
    return c;
}

nlohmann::json headerJson(const RecordingInfo& info) {
    nlohmann::json j;
    j["format"] = "ehss-lab recording 1";
    j["experiment"] = info.experiment;
    j["controller"] = info.controller;
    j["profile"] = info.profile;
    j["sample_time_s"] = info.sampleTime_s;
    for (const auto k : info.supplies) j["supplies"].push_back(model::supplyName(k));
    std::vector<std::string> units;
    const auto cols = recordingColumns(info, &units);
    for (std::size_t i = 0; i < cols.size(); ++i) j["signals"].push_back({{"name", cols[i]}, {"unit", units[i]}});
    j["parameters"] = info.params.toJson();
    return j;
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

RecordingReader readRecording(const std::string& path,
                              const std::function<void(const std::vector<std::string>&, const double*)>& onRow) {
    if (!std::filesystem::exists(path)) throw std::invalid_argument(path + ": no such recording");
    RecordingReader r;
    const auto ext = std::filesystem::path(path).extension().string();
    // The header and the columns are checked before the first row reaches onRow.
    auto onHeader = [&](const nlohmann::json& h, const std::vector<std::string>& columns) {
        r.info = infoFromHeader(h, path);
        r.columns = columns;
        if (columns != recordingColumns(r.info)) {
            throw std::invalid_argument(path + ": the columns do not match the header's supplies (" +
                                        std::to_string(columns.size()) + " columns, " +
                                        std::to_string(recordingColumns(r.info).size()) + " expected)");
        }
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

}  // namespace ehss::io
