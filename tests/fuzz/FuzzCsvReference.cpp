// fuzz_csv_reference: a reference CSV (time s, position m) as an experiment's "csv" reference
// and ehss-cli run FILE.csv read it; the first input byte picks the smoothing (0 or a cutoff).
// An accepted reference must evaluate to finite values at its ends and between samples.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "FuzzSupport.h"
#include "experiment/Reference.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ehss;
    if (size == 0) return 0;
    experiment::CsvReferenceSpec spec;
    if (data[0] & 1) spec.smoothing = experiment::csvSmoothingForCutoff_s6(0.5 + (data[0] >> 1));
    const std::string text(fuzz::asText(data + 1, size - 1));
    fuzz::expectSuccessOrBadInput([&] {
        const auto ref = experiment::parseCsvReference(text, "reference.csv", spec);
        // A run evaluates the reference at most over one day (the experiments' duration cap).
        const double T = std::min(ref->duration_s(), 86400.0);
        for (double t : {-1.0, 0.0, 0.37 * T, T, T + 1.0}) {
            const auto s = ref->evaluate(t);
            if (!std::isfinite(s.position_m) || !std::isfinite(s.velocity_m_s) || !std::isfinite(s.accel_m_s2) ||
                !std::isfinite(s.jerk_m_s3)) {
                std::fprintf(stderr, "fuzz: reference not finite at t = %g s (duration %g s)\n", t, T);
                std::abort();
            }
        }
        (void)ref->describe();
    });
    return 0;
}
