// AlphaExplorer, the judging half: the Pareto front, whether alpha costs tracking, the knee,
// the readable axis ranges, and the verdict the panel shows after a finished sweep. The
// widgets, the sweep and the plots are in AlphaExplorer.cpp.
#include <QLabel>
#include <QPushButton>
#include <algorithm>
#include <cmath>
#include <limits>

#include "AlphaExplorer.h"
#include "Channels.h"
#include "plot/NiceTicks.h"

namespace ehss::ui {

namespace {
QString mmText(double m, int digits) { return QString::number(m * kMm, 'g', digits); }
constexpr double kMinIntervals = 3.0, kMaxIntervals = 4.0;
// The 1-2-5 step after `step` (1 -> 2 -> 5 -> 10).
double nextNiceStep(double step) {
    const double decade = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    const double m = step / decade;
    return (m < 1.5 ? 2.0 : m < 3.5 ? 5.0 : 10.0) * decade;
}
}  // namespace

std::vector<int> AlphaExplorer::paretoFront(const std::vector<SweepPoint>& points, int supply) {
    // (mean error, energy, point) of the supply's successful points, by error then energy:
    // a point is on the front when its energy is below that of every point with less error.
    struct Entry {
        double error, energy;
        int index;
    };
    std::vector<Entry> e;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (!points[i].ok) continue;
        for (const auto& l : points[i].lanes) {
            if (l.supply == supply) e.push_back({l.meanError_m, l.energy_J, static_cast<int>(i)});
        }
    }
    std::sort(e.begin(), e.end(), [](const Entry& a, const Entry& b) {
        return a.error < b.error || (a.error == b.error && a.energy < b.energy);
    });
    std::vector<int> front;
    double best = std::numeric_limits<double>::infinity();
    for (const Entry& x : e) {
        if (x.energy < best) {
            front.push_back(x.index);
            best = x.energy;
        }
    }
    return front;
}

TrackingCost AlphaExplorer::trackingCost(const std::vector<SweepPoint>& points, int supply) {
    TrackingCost c;
    c.supply = supply;
    c.min_m = std::numeric_limits<double>::infinity();
    c.max_m = -c.min_m;
    double sum = 0.0;
    for (const auto& p : points) {
        if (!p.ok) continue;
        for (const auto& l : p.lanes) {
            if (l.supply != supply) continue;
            c.min_m = std::min(c.min_m, l.meanError_m);
            c.max_m = std::max(c.max_m, l.meanError_m);
            sum += l.meanError_m;
            ++c.points;
        }
    }
    if (c.points == 0) return TrackingCost{supply};
    c.mean_m = sum / c.points;
    c.threshold_m = std::max(kMinCostSpread_m, kRelativeCost * c.mean_m);
    c.has = c.points >= 2 && c.spread_m() >= c.threshold_m;
    return c;
}

int AlphaExplorer::knee(const std::vector<SweepPoint>& points, int supply) {
    struct Entry {
        double alpha, error, energy;
        int index;
    };
    std::vector<Entry> e;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (!points[i].ok) continue;
        for (const auto& l : points[i].lanes) {
            if (l.supply == supply) e.push_back({points[i].alpha, l.meanError_m, l.energy_J, static_cast<int>(i)});
        }
    }
    if (e.size() < 3) return -1;
    std::sort(e.begin(), e.end(), [](const Entry& a, const Entry& b) { return a.alpha < b.alpha; });
    double e0 = e[0].error, e1 = e0, q0 = e[0].energy, q1 = q0;
    for (const Entry& x : e) {
        e0 = std::min(e0, x.error);
        e1 = std::max(e1, x.error);
        q0 = std::min(q0, x.energy);
        q1 = std::max(q1, x.energy);
    }
    const auto ex = [&](const Entry& x) { return e1 > e0 ? (x.error - e0) / (e1 - e0) : 0.0; };
    const auto qx = [&](const Entry& x) { return q1 > q0 ? (x.energy - q0) / (q1 - q0) : 0.0; };
    // Distance from the chord through the first and the last point (alpha order).
    const double dx = ex(e.back()) - ex(e.front()), dy = qx(e.back()) - qx(e.front());
    const double len = std::hypot(dx, dy);
    if (!(len > 0.0)) return -1;
    int best = -1;
    double far = 0.0;
    for (const Entry& x : e) {
        const double d = std::abs(dx * (qx(x) - qx(e.front())) - dy * (ex(x) - ex(e.front()))) / len;
        if (d > far) {
            far = d;
            best = x.index;
        }
    }
    return best;
}

void AlphaExplorer::readableRange(double& lo, double& hi, double pad, double minSpan, Qt::Orientation axis) {
    if (!(hi >= lo) || !std::isfinite(lo) || !std::isfinite(hi)) return;
    const double dataLo = lo, dataHi = hi;
    lo -= pad * (dataHi - dataLo);
    hi += pad * (dataHi - dataLo);
    const double need = std::max(minSpan, kMinSpanFraction * std::max(std::abs(dataLo), std::abs(dataHi)));
    if (hi - lo < need) {
        const double mid = 0.5 * (dataLo + dataHi);
        lo = mid - 0.5 * need;
        hi = mid + 0.5 * need;
    }
    if (dataLo >= 0.0 && lo < 0.0) {  // an error or an energy axis never shows negative values
        hi -= lo;
        lo = 0.0;
    }
    if (!(hi > lo)) return;
    if (axis == Qt::Horizontal) {  // the plot fits as many x labels as its width allows
        niceRange(lo, hi, 5);
        return;
    }
    // The value axis: three or four intervals of a 1-2-5 step, the ends on its multiples. The
    // plot writes as many value labels as its height fits and drops to a coarser step when a
    // finer one has more: such a range keeps at least four round labels wherever five fit
    // (its own step then equals this one or divides it); five intervals could fall to three.
    double step = niceStep(lo, hi, 4);
    double a = 0.0, b = 0.0;
    for (int guard = 0; guard < 12; ++guard) {
        a = std::floor(lo / step + 1e-9);
        b = std::ceil(hi / step - 1e-9);
        if (b - a <= kMaxIntervals) break;
        step = nextNiceStep(step);
    }
    // Too few: one more interval above, then below (while that stays >= 0 for such data), ...
    for (bool up = true; b - a < kMinIntervals; up = !up) {
        if (up || !(a > 0.0 || dataLo < 0.0)) b += 1.0;
        else a -= 1.0;
    }
    // The ends as NiceTicks writes its ticks (0.03 the double nearest 0.03, not 3 * 0.01), so
    // each end is a labelled tick: niceRange with b - a parts picks this very step.
    lo = a * step;
    hi = b * step;
    niceRange(lo, hi, static_cast<int>(b - a));
}

bool AlphaExplorer::studyOffered() const { return verdict_->isVisibleTo(this) && offerStudy_->isVisibleTo(this); }

QString AlphaExplorer::costNote() const { return verdict_->isVisibleTo(this) ? costNote_->text() : QString(); }

void AlphaExplorer::updateVerdict() {
    std::vector<TrackingCost> costs;
    for (int s = 1; s < 3; ++s) {
        const TrackingCost c = trackingCost(points_, s);
        if (c.points > 0) costs.push_back(c);
    }
    if (!complete_ || costs.empty()) {
        verdict_->setVisible(false);
        costNote_->clear();
        return;
    }
    double a0 = 1e300, a1 = -1e300;
    for (const auto& p : points_) {
        if (!p.ok) continue;
        a0 = std::min(a0, p.alpha);
        a1 = std::max(a1, p.alpha);
    }
    const QString experimentId = QString::fromStdString(swept_.experiment.id);
    const QString range = tr("alpha %1 - %2").arg(alphaText(a0), alphaText(a1));
    const bool anyCost = std::any_of(costs.begin(), costs.end(), [](const TrackingCost& c) { return c.has; });
    QString text;
    if (!anyCost) {
        // The largest move relative to its threshold: what the sentence quotes.
        const TrackingCost& c = *std::max_element(costs.begin(), costs.end(), [](const auto& a, const auto& b) {
            return a.spread_m() / a.threshold_m < b.spread_m() / b.threshold_m;
        });
        text = tr("<b>Alpha has no tracking cost on %1.</b> Over %2 the mean tracking error moves by %3 mm only "
                  "(%4 % of %5 mm; a cost is at least %6 mm and %7 %): alpha trades energy against pressure "
                  "margin alone.")
                   .arg(experimentId.toHtmlEscaped(), range, mmText(c.spread_m(), 2))
                   .arg(c.mean_m > 0 ? 100.0 * c.spread_m() / c.mean_m : 0.0, 0, 'f', 1)
                   .arg(mmText(c.mean_m, 3), mmText(c.threshold_m, 2))
                   .arg(kRelativeCost * 100.0, 0, 'f', 0);
        if (experimentId != QLatin1String(kStudyExperiment)) {
            text += QLatin1Char(' ') + tr("<b>%1</b> (non-ideal plant) shows the tracking cost and its knee.")
                                           .arg(QString::fromLatin1(kStudyExperiment));
        }
    } else {
        QStringList parts, knees;
        for (const TrackingCost& c : costs) {
            if (!c.has) continue;
            parts << tr("%1 from %2 to %3 mm").arg(supplyTitle(c.supply), mmText(c.min_m, 3), mmText(c.max_m, 3));
            const int k = knee(points_, c.supply);
            if (k >= 0) {
                knees << tr("%1 at alpha %2").arg(supplyTitle(c.supply), alphaText(points_[static_cast<std::size_t>(k)].alpha));
            }
        }
        text = tr("<b>Alpha costs tracking on %1.</b> Over %2 the mean tracking error moves: %3.")
                   .arg(experimentId.toHtmlEscaped(), range, parts.join(QStringLiteral("; ")));
        if (!knees.isEmpty()) {
            text += QLatin1Char(' ') + tr("Knee (triangle): %1; beyond it more alpha saves little energy and costs "
                                          "tracking.")
                                           .arg(knees.join(QStringLiteral(", ")));
        }
    }
    costNote_->setText(text);
    offerStudy_->setVisible(!anyCost && experimentId != QLatin1String(kStudyExperiment));
    verdict_->setVisible(true);
}

}  // namespace ehss::ui
