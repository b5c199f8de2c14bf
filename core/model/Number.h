#pragma once
// The one strict number parser of the project, for every number a person or a file writes as
// text: command-line options, KEY=VALUE assignments, sweep specs, reference and recording CSV.
// A number is the whole text (surrounding spaces and tabs aside): an optional sign, digits
// with an optional decimal point and exponent ("1e-3", "+0.5", "-.25"). Rejected: empty text,
// trailing characters ("15kg", "1,5"), hexadecimal; "inf", "nan" and values that do not fit a
// double ("1e999", "1e-999") are out of range. One message format for every caller:
//   FIELD = 'TEXT' is not a number
//   FIELD = 'TEXT' is out of range; allowed [LO, HI] UNIT
// with TEXT cut to model::kMaxQuotedChars characters.
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ehss::model {

enum class NumberStatus { Ok, NotANumber, OutOfRange };
// Accept "inf", "-inf" and "nan" spelt out: only for files this program writes itself with
// printf("%g"), where a non-finite sample is data (recordings). Overflow stays out of range.
enum class NonFinite { Reject, Accept };

// The status form, for readers that report with their own position (line, column); no
// allocation, no exception. value is set only when Ok. OutOfRange: a number, but not a finite
// double (inf, nan, overflow, underflow).
NumberStatus toNumber(std::string_view text, double& value, NonFinite nonFinite = NonFinite::Reject) noexcept;

// The message for text as FIELD, or "" when it is a number in [lo, hi] (then value is set).
std::string numberProblem(std::string_view text, std::string_view field, std::string_view unit, double lo,
                          double hi, double& value);

// Parses text as FIELD in [lo, hi] UNIT; throws Error (constructible from std::string) with
// the message above. Callers pick their error type: std::invalid_argument, ParameterError,
// the CLI's UsageError.
template <class Error = std::invalid_argument>
double parseNumber(std::string_view text, std::string_view field, std::string_view unit = "",
                   double lo = -std::numeric_limits<double>::max(),
                   double hi = std::numeric_limits<double>::max()) {
    double value = 0.0;
    if (std::string problem = numberProblem(text, field, unit, lo, hi, value); !problem.empty()) {
        throw Error(problem);
    }
    return value;
}

// "FIELD = 'TEXT' is not a whole number; allowed [LO, HI] UNIT".
std::string notWholeProblem(std::string_view text, std::string_view field, std::string_view unit, double lo,
                            double hi);

// parseNumber for counts, ports, milliseconds: also refuses a fraction ("2.5").
template <class Error = std::invalid_argument>
long long parseWholeNumber(std::string_view text, std::string_view field, std::string_view unit, long long lo,
                           long long hi) {
    const double v = parseNumber<Error>(text, field, unit, static_cast<double>(lo), static_cast<double>(hi));
    if (static_cast<double>(static_cast<long long>(v)) != v) {
        throw Error(notWholeProblem(text, field, unit, static_cast<double>(lo), static_cast<double>(hi)));
    }
    return static_cast<long long>(v);
}

}  // namespace ehss::model
