#pragma once
// Shared by the chart tests: whether axis labels are round numbers.
#include <QStringList>

#include <algorithm>
#include <cmath>

// Labels a 1-2-5 step writes: parse back to whole multiples of one step, distinct, no exponent,
// no "-0"; returns the step (0 if the labels are not nice).
inline double niceStepOf(const QStringList& labels) {
    if (labels.size() < 2) return 0.0;
    QList<double> v;
    for (const QString& l : labels) {
        bool ok = false;
        v.append(l.toDouble(&ok));
        if (!ok || l.contains('e') || l.contains('E') || (l.startsWith("-0") && v.back() == 0.0)) return 0.0;
    }
    const double step = v[1] - v[0];
    const double mant = step / std::pow(10.0, std::floor(std::log10(step)));
    const bool oneTwoFive = std::abs(mant - 1) < 1e-9 || std::abs(mant - 2) < 1e-9 || std::abs(mant - 5) < 1e-9 ||
                            std::abs(mant - 10) < 1e-9;
    if (!oneTwoFive) return 0.0;
    for (qsizetype i = 0; i < v.size(); ++i) {
        const double k = v[i] / step;
        if (std::abs(k - std::round(k)) > 1e-6 * std::max(1.0, std::abs(k))) return 0.0;  // 191.8385 / 0.0005
        if (i > 0 && std::abs(v[i] - v[i - 1] - step) > 1e-9 * std::max(1.0, std::abs(step))) return 0.0;
    }
    return step;
}
