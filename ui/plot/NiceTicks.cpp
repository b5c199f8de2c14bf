#include "plot/NiceTicks.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ehss::ui {

namespace {

// A step m * 10^e, m in {1, 2, 5}: k * step is computed as (k m) / 10^-e for e < 0, a quotient
// of two exactly represented integers, so 0.3 is the double nearest 0.3 (3 * 0.1 is not).
struct Step {
    double m = 1.0;
    int e = 0;
    double value() const { return e >= 0 ? m * std::pow(10.0, e) : m / std::pow(10.0, -e); }
    double tick(double k) const {
        const double v = e >= 0 ? k * m * std::pow(10.0, e) : (k * m) / std::pow(10.0, -e);
        return v == 0.0 ? 0.0 : v;  // k = -0.0 from ceil(-0.3) would give -0.0
    }
};

bool usable(double lo, double hi) { return std::isfinite(lo) && std::isfinite(hi) && hi > lo; }

Step stepFor(double lo, double hi, int target) {
    const double raw = (hi - lo) / std::max(target, 1);
    int e = static_cast<int>(std::floor(std::log10(raw)));
    const double f = raw / std::pow(10.0, e);
    double m = 1.0;
    if (f >= 7.5) {
        m = 1.0;
        ++e;
    } else if (f >= 3.5) {
        m = 5.0;
    } else if (f >= 1.5) {
        m = 2.0;
    }
    return {m, e};
}

}  // namespace

double niceStep(double lo, double hi, int target) {
    if (hi < lo) std::swap(lo, hi);
    return usable(lo, hi) ? stepFor(lo, hi, target).value() : 0.0;
}

QString niceLabel(double value, int decimals) {
    QString s = QString::number(value == 0.0 ? 0.0 : value, 'f', std::max(decimals, 0));
    // A value that rounds to zero at these decimals is written as zero, without a sign.
    if (s.startsWith(QLatin1Char('-')) &&
        std::all_of(s.cbegin() + 1, s.cend(), [](QChar c) { return c == QLatin1Char('0') || c == QLatin1Char('.'); })) {
        s.remove(0, 1);
    }
    return s;
}

NiceTicks niceTicks(double lo, double hi, int target) {
    if (hi < lo) std::swap(lo, hi);
    if (!usable(lo, hi)) return {};
    target = std::max(target, 1);
    // A range can hold a single multiple of the step chosen (0.9 .. 2.1 with step 1 holds 1
    // and 2, with step 2 only 2): then the next finer steps, until two fit.
    for (int attempt = 0;; ++attempt) {
        NiceTicks out;
        const Step st = stepFor(lo, hi, target << attempt);
        out.step = st.value();
        out.decimals = std::max(0, -st.e);
        // Candidate multiples (a little beyond each end for rounding), then only those inside.
        const double k0 = std::ceil(lo / out.step - 1e-9), k1 = std::floor(hi / out.step + 1e-9);
        for (double k = k0; k <= k1; k += 1.0) {
            const double v = st.tick(k);
            if (v < lo || v > hi) continue;
            out.values.append(v);
            out.labels.append(niceLabel(v, out.decimals));
        }
        if (out.values.size() >= 2 || attempt == 3) return out;
    }
}

void niceRange(double& lo, double& hi, int target) {
    if (hi < lo) std::swap(lo, hi);
    if (!usable(lo, hi)) return;
    const Step st = stepFor(lo, hi, target);
    const double step = st.value();
    lo = st.tick(std::floor(lo / step + 1e-9));
    hi = st.tick(std::ceil(hi / step - 1e-9));
}

}  // namespace ehss::ui
