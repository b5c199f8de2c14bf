#include "model/Number.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "model/JsonFile.h"
#include "model/Parameters.h"

namespace ehss::model {

namespace {

std::string_view trimmed(std::string_view t) {
    while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
    while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
    return t;
}

}  // namespace

NumberStatus toNumber(std::string_view text, double& value, NonFinite nonFinite) noexcept {
    text = trimmed(text);
    if (!text.empty() && text.front() == '+') {
        text.remove_prefix(1);
        if (!text.empty() && text.front() == '-') return NumberStatus::NotANumber;  // "+-1"
    }
    double v = 0.0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, v, std::chars_format::general);
    if (ec == std::errc::result_out_of_range && ptr == end) return NumberStatus::OutOfRange;
    if (ec != std::errc() || ptr != end) return NumberStatus::NotANumber;
    if (!std::isfinite(v) && nonFinite == NonFinite::Reject) return NumberStatus::OutOfRange;  // "inf", "nan"
    value = v;
    return NumberStatus::Ok;
}

std::string numberProblem(std::string_view text, std::string_view field, std::string_view unit, double lo,
                          double hi, double& value) {
    double v = 0.0;
    const NumberStatus st = toNumber(text, v);
    const std::string head = std::string(field) + " = '" + quoteCapped(text) + "'";
    if (st == NumberStatus::NotANumber) return head + " is not a number";
    if (st == NumberStatus::Ok && v >= lo && v <= hi) {
        value = v;
        return "";
    }
    return head + " is out of range; allowed [" + formatValue(lo) + ", " + formatValue(hi) + "]" +
           (unit.empty() ? "" : " " + std::string(unit));
}

std::string notWholeProblem(std::string_view text, std::string_view field, std::string_view unit, double lo,
                            double hi) {
    return std::string(field) + " = '" + quoteCapped(text) + "' is not a whole number; allowed [" + formatValue(lo) +
           ", " + formatValue(hi) + "]" + (unit.empty() ? "" : " " + std::string(unit));
}

}  // namespace ehss::model
