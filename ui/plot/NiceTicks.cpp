#include "plot/NiceTicks.h"

#include "CoreText.h"

#include <algorithm>
#include <cmath>
#include <limits>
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
    // The next step of the ladder ... 1, 2, 5, 10 ... down and up.
    Step finer() const { return m == 1.0 ? Step{5.0, e - 1} : Step{m == 5.0 ? 2.0 : 1.0, e}; }
    Step coarser() const { return m == 5.0 ? Step{1.0, e + 1} : Step{m == 1.0 ? 2.0 : 5.0, e}; }
    // Whole multiples k0 .. k1 of the step that lie in [lo, hi] (k1 < k0: none).
    void multiples(double lo, double hi, double& k0, double& k1) const {
        const double s = value();
        k0 = std::ceil(lo / s - 1e-9);
        k1 = std::floor(hi / s + 1e-9);
        if (tick(k0) < lo) k0 += 1.0;  // the tolerance let one just outside in
        if (tick(k1) > hi) k1 -= 1.0;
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

// The multiples of the step in [lo, hi] and their labels.
NiceTicks ticksOf(double lo, double hi, const Step& st) {
    NiceTicks out;
    out.step = st.value();
    out.decimals = std::max(0, -st.e);
    double k0 = 0.0, k1 = -1.0;
    st.multiples(lo, hi, k0, k1);
    for (double k = k0; k <= k1; k += 1.0) {
        const double v = st.tick(k);
        out.values.append(v);
        out.labels.append(niceLabel(v, out.decimals));
    }
    return out;
}

// A step with at most one multiple in [lo, hi]: the ladders below start there.
Step coarsestStep(double lo, double hi) { return stepFor(lo, hi, 1).coarser().coarser(); }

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
    return localNumber(s);
}

NiceTicks niceTicks(double lo, double hi, int target) {
    if (hi < lo) std::swap(lo, hi);
    if (!usable(lo, hi)) return {};
    target = std::max(target, 1);
    // A range can hold a single multiple of the step chosen (0.9 .. 2.1 with step 1 holds 1
    // and 2, with step 2 only 2): then the next finer steps, until two fit.
    for (int attempt = 0;; ++attempt) {
        NiceTicks out = ticksOf(lo, hi, stepFor(lo, hi, target << attempt));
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

NiceTicks boundedTicks(double lo, double hi, int fewest, int most, int target) {
    if (hi < lo) std::swap(lo, hi);
    if (!usable(lo, hi) || most < 1) return {};
    fewest = std::clamp(fewest, 1, most);
    target = std::clamp(target, fewest, most);
    NiceTicks best, finest;
    Step st = coarsestStep(lo, hi);
    // Finer and finer: the count only grows.
    for (int i = 0; i < 64; ++i, st = st.finer()) {
        NiceTicks t = ticksOf(lo, hi, st);
        const int n = static_cast<int>(t.values.size());
        if (n > most) break;
        const int bestN = static_cast<int>(best.values.size());
        if (n >= fewest && (bestN == 0 || std::abs(n - target) < std::abs(bestN - target))) best = t;
        finest = std::move(t);
    }
    return best.values.isEmpty() ? finest : best;
}

void fitRange(double& lo, double& hi, int fewest, int most) {
    if (hi < lo) std::swap(lo, hi);
    if (!usable(lo, hi)) return;
    most = std::max(most, 1);
    fewest = std::clamp(fewest, 1, most);
    const double span = hi - lo;
    double bestLo = lo, bestHi = hi, bestWidth = std::numeric_limits<double>::infinity();
    Step best;
    Step st = coarsestStep(lo, hi);
    for (int i = 0; i < 64; ++i, st = st.finer()) {
        double k0 = 0.0, k1 = -1.0;
        st.multiples(lo, hi, k0, k1);
        const int inside = static_cast<int>(k1 - k0) + 1;
        if (inside > most) break;  // and every finer step
        // Too few inside: the missing ones added below and above, the split that widens least
        // (ties: the coarser step, then the more even split).
        const int missing = std::max(0, fewest - inside);
        int bestSplit = 0;
        for (int j = 0; j <= missing; ++j) {  // j below, missing - j above
            const double l = std::min(lo, st.tick(k0 - j));
            const double h = std::max(hi, st.tick(k1 + (missing - j)));
            const bool narrower = h - l < bestWidth - 1e-9 * span;
            const bool asNarrowMoreEven = std::abs(h - l - bestWidth) <= 1e-9 * span && best.value() == st.value() &&
                                          std::abs(2 * j - missing) < bestSplit;
            if (narrower || asNarrowMoreEven) {
                bestWidth = h - l;
                bestLo = l;
                bestHi = h;
                best = st;
                bestSplit = std::abs(2 * j - missing);
            }
        }
    }
    // Ends on round values, a tenth of the span, where that adds no tick beyond `most`.
    double l = bestLo, h = bestHi;
    niceRange(l, h, 10);
    double k0 = 0.0, k1 = -1.0;
    best.multiples(l, h, k0, k1);
    if (static_cast<int>(k1 - k0) + 1 <= most) {
        bestLo = l;
        bestHi = h;
    }
    lo = bestLo;
    hi = bestHi;
}

}  // namespace ehss::ui
