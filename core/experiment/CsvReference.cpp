// CSV position references: parser and the spline-backed Reference (MODEL.md section 5).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "experiment/QuinticSmoothingSpline.h"
#include "experiment/Reference.h"
#include "model/JsonFile.h"
#include "model/Number.h"

namespace ehss::experiment {
namespace {

constexpr std::size_t kMinRows = 4;
constexpr std::size_t kMaxQuotedField = 80;  // characters of a bad field quoted in a message

std::string formatNumber(double value) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", value);
    return buf;
}

std::string_view trim(std::string_view s) {
    constexpr std::string_view kSpace = " \t\r\v\f";
    const auto first = s.find_first_not_of(kSpace);
    if (first == std::string_view::npos) return {};
    return s.substr(first, s.find_last_not_of(kSpace) - first + 1);
}

std::string quote(std::string_view field) {
    std::string text(field.substr(0, kMaxQuotedField));
    if (field.size() > kMaxQuotedField) text += "...";
    return "'" + text + "'";
}

// Fields of one content line. ';' separates if present (then ',' is read as a decimal comma,
// as spreadsheets in many locales write it), else ',' separates, else runs of whitespace.
std::vector<std::string> splitFields(std::string_view line) {
    std::vector<std::string> fields;
    const bool semicolon = line.find(';') != std::string_view::npos;
    const bool comma = !semicolon && line.find(',') != std::string_view::npos;
    if (semicolon || comma) {
        const char sep = semicolon ? ';' : ',';
        std::size_t begin = 0;
        while (true) {
            const std::size_t end = line.find(sep, begin);
            std::string field(trim(line.substr(begin, end - begin)));
            if (semicolon) {
                for (char& c : field) c = (c == ',') ? '.' : c;
            }
            fields.push_back(std::move(field));
            if (end == std::string_view::npos) break;
            begin = end + 1;
        }
        return fields;
    }
    std::istringstream words{std::string(line)};
    for (std::string word; words >> word;) fields.push_back(word);
    return fields;
}

using model::NumberStatus;

struct CsvData {
    std::vector<double> time_s;
    std::vector<double> position_m;
    std::vector<std::size_t> line;
};

CsvData parseRows(std::string_view text, const std::string& source) {
    static constexpr const char* kColumnName[2] = {"time", "position"};
    static constexpr const char* kColumnUnit[2] = {"s", "m"};
    static constexpr double kLimit[2] = {1e9, 100.0};
    constexpr std::string_view kBom = "\xEF\xBB\xBF";
    if (text.substr(0, kBom.size()) == kBom) text.remove_prefix(kBom.size());

    CsvData data;
    bool seenContent = false;
    std::size_t lineNo = 0;
    std::size_t pos = 0;
    while (pos < text.size()) {
        const std::size_t eol = text.find('\n', pos);
        const std::string_view raw =
            text.substr(pos, eol == std::string_view::npos ? std::string_view::npos : eol - pos);
        pos = eol == std::string_view::npos ? text.size() : eol + 1;
        ++lineNo;
        const std::string_view line = trim(raw);
        if (line.empty() || line.front() == '#') continue;
        const std::string where = source + ":" + std::to_string(lineNo) + ": ";
        const std::vector<std::string> fields = splitFields(line);
        double values[2] = {0.0, 0.0};
        NumberStatus status[2] = {NumberStatus::NotANumber, NumberStatus::NotANumber};
        bool anyNumber = false;
        for (std::size_t k = 0; k < fields.size() && k < 2; ++k) {
            status[k] = model::toNumber(fields[k], values[k]);
            anyNumber = anyNumber || status[k] != NumberStatus::NotANumber;
        }
        const bool firstContent = !seenContent;
        seenContent = true;
        if (firstContent && !anyNumber) continue;  // header line
        if (fields.size() != 2) {
            throw std::invalid_argument(where +
                                        "expected 2 columns (time in s, position in m), found " +
                                        std::to_string(fields.size()));
        }
        for (std::size_t k = 0; k < 2; ++k) {
            if (status[k] == NumberStatus::NotANumber) {
                throw std::invalid_argument(where + "column " + std::to_string(k + 1) + " (" +
                                            kColumnName[k] + " in " + kColumnUnit[k] + ") " +
                                            quote(fields[k]) + " is not a number");
            }
            if (status[k] == NumberStatus::OutOfRange) {
                throw std::invalid_argument(where + kColumnName[k] + " " + quote(fields[k]) + " " +
                                            kColumnUnit[k] +
                                            " is not finite (NaN and Inf are not allowed)");
            }
            // Beyond these the spline's arithmetic overflows (found by fuzz_csv_reference: samples
            // 1e105 s apart gave NaN positions); no cylinder is 100 m long, and the experiment's
            // duration cap (86400 s) judges the last time.
            if (std::abs(values[k]) > kLimit[k]) {
                throw std::invalid_argument(where + kColumnName[k] + " " + quote(fields[k]) + " " +
                                            kColumnUnit[k] + " is outside [-" + formatNumber(kLimit[k]) + ", " +
                                            formatNumber(kLimit[k]) + "] " + kColumnUnit[k]);
            }
        }
        if (!data.time_s.empty() && !(values[0] > data.time_s.back())) {
            throw std::invalid_argument(
                where + "time " + formatNumber(values[0]) + " s must be greater than " +
                formatNumber(data.time_s.back()) + " s on line " +
                std::to_string(data.line.back()) + " (times must be strictly increasing)");
        }
        data.time_s.push_back(values[0]);
        data.position_m.push_back(values[1]);
        data.line.push_back(lineNo);
    }
    if (data.time_s.size() < kMinRows) {
        throw std::invalid_argument(source + ":" +
                                    std::to_string(std::max<std::size_t>(lineNo, 1)) +
                                    ": end of file after " + std::to_string(data.time_s.size()) +
                                    " data rows; a CSV reference needs at least " +
                                    std::to_string(kMinRows) + " (time in s, position in m) rows");
    }
    return data;
}

// Reference read from (time s, position m) samples. x_d and its derivatives up to x_d''' come
// from the natural quintic smoothing spline f minimising (QuinticSmoothingSpline.h)
//   sum_i w_i (x_i - f(t_i))^2 + lambda * integral (f''')^2 dt,   lambda = smoothing in s^6,
// which is C4, so x_d''' is continuous (piecewise quadratic) and x_d'''' bounded; lambda = 0
// interpolates the samples. Before the first sample the first fitted value is held, after the
// last the last one, with zero derivatives; the natural duration is the last sample time.
class CsvReference final : public Reference {
public:
    CsvReference(const CsvData& data, std::string source, double smoothing)
        : spline_(data.time_s, data.position_m, smoothing),
          source_(std::move(source)),
          smoothing_(smoothing) {}

    ReferenceSample evaluate(double t_s) const noexcept override { return spline_.evaluate(t_s); }
    double duration_s() const noexcept override { return spline_.lastTime_s(); }
    std::string describe() const override {
        std::string text = "CSV " + source_ + ": " + std::to_string(spline_.knotCount()) +
                           " samples, " + formatNumber(spline_.firstTime_s()) + " .. " +
                           formatNumber(spline_.lastTime_s()) + " s, ";
        if (smoothing_ == 0.0) return text + "interpolating quintic spline";
        return text + "smoothing quintic spline (lambda " + formatNumber(smoothing_) + " s^6)";
    }

private:
    QuinticSmoothingSpline spline_;
    std::string source_;
    double smoothing_;
};

void validate(const CsvReferenceSpec& spec, const std::string& source) {
    if (!std::isfinite(spec.smoothing) || spec.smoothing < 0.0) {
        throw std::invalid_argument(source +
                                    ": CSV reference smoothing = " + formatNumber(spec.smoothing) +
                                    " s^6: must be >= 0 and finite (0 = interpolate)");
    }
}

}  // namespace

double csvSmoothingForCutoff_s6(double cutoff_Hz) {
    if (!std::isfinite(cutoff_Hz) || cutoff_Hz <= 0.0) {
        throw std::invalid_argument("CSV reference cutoff_Hz = " + formatNumber(cutoff_Hz) +
                                    " Hz: must be > 0 and finite");
    }
    return std::pow(2.0 * std::numbers::pi * cutoff_Hz, -6.0);
}

std::unique_ptr<Reference> parseCsvReference(const std::string& text, const std::string& sourceName,
                                             const CsvReferenceSpec& spec) {
    validate(spec, sourceName);
    const CsvData data = parseRows(text, sourceName);
    return std::make_unique<CsvReference>(data, sourceName, spec.smoothing);
}

std::unique_ptr<Reference> loadCsvReference(const std::string& path, const CsvReferenceSpec& spec) {
    validate(spec, path);
    const CsvData data = parseRows(model::readTextFile(path, "CSV reference file"), path);
    return std::make_unique<CsvReference>(data, path, spec.smoothing);
}

}  // namespace ehss::experiment
