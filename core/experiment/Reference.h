#pragma once
// Position references x_d(t) with analytic derivatives up to the third (MODEL.md section 5).
// The ABSMC needs x_d, x_d', x_d'', x_d''' at every control tick.
#include <memory>
#include <string>
#include <vector>

#include "model/ReferenceSample.h"

namespace ehss::experiment {

using ReferenceSample = model::ReferenceSample;  // the controllers' view (control/ needs no experiment/)

class Reference {
public:
    virtual ~Reference() = default;
    // Must be noexcept and allocation-free: called at 1 kHz on the control path.
    virtual ReferenceSample evaluate(double t_s) const noexcept = 0;
    // Natural duration of the reference (the experiment may override it).
    virtual double duration_s() const noexcept = 0;
    // Human-readable one-line description, e.g. "0.2 - 0.15 cos(2 pi 0.2 t) m".
    virtual std::string describe() const = 0;
};

// x_d = offset - amplitude * cos(2 pi f t) (+ phase); the paper's harmonic reference.
struct HarmonicSpec {
    double offset_m = 0.20;
    double amplitude_m = 0.15;
    double frequency_Hz = 0.2;
    double duration_s = 15.0;
};
std::unique_ptr<Reference> makeHarmonic(const HarmonicSpec& spec);

// One quintic (minimum-jerk) move: x = x0 + (x1-x0)(10s^3 - 15s^4 + 6s^5), s = (t-t0)/d.
struct QuinticMove {
    double start_s = 0.0;
    double duration_s = 1.0;
    double target_m = 0.0;
};
// Holds start_m until the first move, chains the moves (each starts at the previous target),
// holds the last target afterwards. Moves must be ordered and must not overlap.
struct StepListSpec {
    double start_m = 0.05;
    std::vector<QuinticMove> moves;
    double duration_s = 0.0;  // 0 = end of last move + 1 s
};
std::unique_ptr<Reference> makeStepList(const StepListSpec& spec);

// Trapezoidal-free ramp between two positions with quintic blends of blend_s at both ends,
// so x_d''' stays bounded: hold, ramp, hold (and back if returning).
struct RampSpec {
    double start_m = 0.05;
    double end_m = 0.35;
    double start_s = 1.0;
    double speed_m_s = 0.1;
    double blend_s = 0.2;
    bool returning = true;   // ramp back to start_m after hold_s at end_m
    double hold_s = 1.0;
    double duration_s = 0.0;  // 0 = natural end + 1 s
};
std::unique_ptr<Reference> makeRamp(const RampSpec& spec);

// CSV of (time in s, position in m), optional header line, '#' comments. Derivatives by a
// smoothing quintic spline. Malformed rows throw std::invalid_argument naming the file line.
// Separators: ';' (then ',' is a decimal comma), else ',', else whitespace.
struct CsvReferenceSpec {
    // lambda in s^6 of min sum w_i (x_i - f(t_i))^2 + lambda int (f''')^2 dt (w_i: sample
    // spacing in s); a zero-phase low-pass 1/(1 + lambda w^6). 0 = interpolating spline.
    double smoothing = 0.0;
};
// lambda that halves the amplitude at cutoff_Hz: (2 pi cutoff_Hz)^-6. Throws if cutoff_Hz <= 0.
double csvSmoothingForCutoff_s6(double cutoff_Hz);
std::unique_ptr<Reference> loadCsvReference(const std::string& path, const CsvReferenceSpec& spec);
std::unique_ptr<Reference> parseCsvReference(const std::string& text, const std::string& sourceName,
                                             const CsvReferenceSpec& spec);

}  // namespace ehss::experiment
