// QtChartsPlot, its axes and bands: the time range, the value autoscale, the nice ticks as
// categories and the shaded bands. The series, the export, the mapping to widget pixels and
// the interaction are in QtChartsPlot.cpp.
#include "plot/QtChartsPlot.h"

#include <QFontMetricsF>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <algorithm>
#include <cmath>
#include <limits>

#include "plot/NiceTicks.h"

namespace ehss::ui {

namespace {

// About one tick per 80 px of time axis. On the value axis Qt Charts gives each of the n + 1
// category bounds (the ticks and the start below the first) height / (n + 1) less twice its
// 4 px label padding, and writes "..." for a label taller than that: as many ticks as fit (one
// at least, eight at most), so a small chart shows fewer numbers, never ellipses.
constexpr double kQtLabelPadding = 4.0;
// A chart asking for value labels (setMinimumValueLabels) gets about one per 60 px when it
// is taller than that many need (an exported image, a chart shown alone).
constexpr double kValuePxPerTick = 60.0;

int maxValueLabels(const QRectF& area, const QFont& labels) {
    const double perLabel = QFontMetricsF(labels).height() + 2.0 * kQtLabelPadding + 1.0;
    return std::max(1, static_cast<int>(area.height() / perLabel) - 1);
}

int tickTarget(const QRectF& area, Qt::Orientation o, const QFont& labels) {
    if (o == Qt::Horizontal) return std::clamp(static_cast<int>(area.width() / 80.0), 2, 10);
    return std::clamp(maxValueLabels(area, labels) - 1, 1, 8);
}

// The round ticks of the range for `target`, with fewer asked for until at most `most` remain
// (a 1-2-5 step still); if even two do not fit, the tick nearest zero alone.
NiceTicks fittingTicks(double lo, double hi, int target, int most) {
    NiceTicks t = niceTicks(lo, hi, target);
    while (t.values.size() > most && target > 1) t = niceTicks(lo, hi, --target);
    if (t.values.size() > most && !t.values.isEmpty()) {
        qsizetype best = 0;
        for (qsizetype k = 1; k < t.values.size(); ++k) {
            if (std::fabs(t.values[k]) < std::fabs(t.values[best])) best = k;
        }
        t.values = {t.values[best]};
        t.labels = {t.labels[best]};
    }
    return t;
}

}  // namespace

void QtChartsPlot::setXRange(double lo, double hi) {
    if (!(hi > lo)) hi = lo + 1e-9;
    if (batching_) {
        pendingX_ = std::make_pair(lo, hi);
        return;
    }
    applyXRange(lo, hi);
}

// Ticks at multiples of a 1-2-5 step, as on a scope: while the window scrolls the grid moves
// with the data and the labels keep their values (updateTicks, on the range change).
void QtChartsPlot::applyXRange(double lo, double hi) { axisX_->setRange(lo, hi); }

int QtChartsPlot::mostValueLabels() const { return maxValueLabels(chart_->plotArea(), axisY_->labelsFont()); }

void QtChartsPlot::updateTicks(QCategoryAxis* axis) {
    const Qt::Orientation o = axis == axisX_ ? Qt::Horizontal : Qt::Vertical;
    const QRectF area = chart_->plotArea();
    // A chart asked for a number of value labels: the coarsest round step giving that many
    // that fit (autoscaleY chose the range for it).
    const NiceTicks t =
        o == Qt::Vertical && minValueLabels_ > 0
            ? boundedTicks(axis->min(), axis->max(), minValueLabels_, mostValueLabels(),
                           static_cast<int>(area.height() / kValuePxPerTick))
            : fittingTicks(axis->min(), axis->max(), tickTarget(area, o, axis->labelsFont()),
                           o == Qt::Vertical ? maxValueLabels(area, axis->labelsFont()) : 1000);
    QList<double>& now = o == Qt::Horizontal ? ticksX_ : ticksY_;
    if (t.values == now) return;
    now = t.values;
    // A category per tick, ending on it, its label drawn on that value; the first begins one
    // step lower (outside the range: no grid line there). Every category ends inside the range
    // (Qt draws an out-of-range label clamped to the plot edge).
    const QStringList old = axis->categoriesLabels();
    for (const QString& l : old) axis->remove(l);
    axis->setStartValue(t.values.isEmpty() ? axis->min() : t.values.front() - t.step);
    for (qsizetype k = 0; k < t.values.size(); ++k) axis->append(t.labels[k], t.values[k]);
    if (o == Qt::Horizontal) fitRightMargin();
}

void QtChartsPlot::fitRightMargin() {
    const QFontMetricsF fm(axisX_->labelsFont());
    double widest = 0.0;
    for (const QString& l : axisX_->categoriesLabels()) widest = std::max(widest, fm.horizontalAdvance(l));
    QMargins m = chart_->margins();
    const int right = std::max(6, static_cast<int>(std::ceil(widest / 2.0)) + 2);
    if (right <= m.right() && right + 8 >= m.right()) return;  // close enough: no relayout
    m.setRight(right);
    chart_->setMargins(m);
}

QStringList QtChartsPlot::tickLabels(Qt::Orientation axis) const {
    return (axis == Qt::Horizontal ? axisX_ : axisY_)->categoriesLabels();
}

void QtChartsPlot::setBands(const QList<PlotBand>& bands) {
    if (bands == bands_) return;
    bands_ = bands;
    layoutBands();
}

void QtChartsPlot::layoutBands() {
    while (bandRects_.size() < static_cast<std::size_t>(bands_.size())) {
        auto* r = new QGraphicsRectItem(chart_);
        r->setPen(Qt::NoPen);
        r->setZValue(0.5);  // over the plot-area background (0), under shades, grid and series
        auto* t = new QGraphicsSimpleTextItem(r);
        QFont f = t->font();
        f.setPointSizeF(7.5);
        t->setFont(f);
        bandRects_.push_back(r);
        bandLabels_.push_back(t);
    }
    const QRectF area = chart_->plotArea();
    const double x0 = axisX_->min(), span = axisX_->max() - x0;
    for (std::size_t i = 0; i < bandRects_.size(); ++i) {
        QGraphicsRectItem* r = bandRects_[i];
        if (i >= static_cast<std::size_t>(bands_.size()) || !(span > 0.0) || area.isEmpty()) {
            r->hide();
            continue;
        }
        const PlotBand& b = bands_[static_cast<qsizetype>(i)];
        double left = area.left() + (b.x0 - x0) / span * area.width();
        double right = area.left() + (b.x1 - x0) / span * area.width();
        if (right - left < 2.0) right = left + 2.0;  // an instant (a trip while held) stays visible
        left = std::max(left, area.left());
        right = std::min(right, area.right());
        if (!(right > left)) {
            r->hide();
            continue;
        }
        r->setRect(QRectF(left, area.top(), right - left, area.height()));
        r->setBrush(b.color);
        QGraphicsSimpleTextItem* t = bandLabels_[i];
        t->setText(b.label);
        QColor ink = b.color.darker(250);
        ink.setAlpha(255);
        t->setBrush(ink);
        t->setPos(left + 3.0, area.top() + 2.0);
        t->setVisible(t->boundingRect().width() + 6.0 <= right - left);
        r->show();
    }
}

double QtChartsPlot::xMin() const { return axisX_->min(); }
double QtChartsPlot::xMax() const { return axisX_->max(); }

void QtChartsPlot::setYRange(double lo, double hi) {
    autoscale_ = false;
    if (!(hi > lo)) hi = lo + 1e-9;
    axisY_->setRange(lo, hi);
}

void QtChartsPlot::setYAutoscale(bool on) {
    autoscale_ = on;
    if (on) autoscaleY();
}

void QtChartsPlot::autoscaleY() {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const double x0 = axisX_->min(), x1 = axisX_->max();
    for (std::size_t i = 0; i < data_.size(); ++i) {
        if (!series_[i]->isVisible()) continue;
        for (const QPointF& p : data_[i]) {
            if (p.x() < x0 || p.x() > x1 || !std::isfinite(p.y())) continue;
            lo = std::min(lo, p.y());
            hi = std::max(hi, p.y());
        }
    }
    const bool labelled = minValueLabels_ > 0;
    if (!std::isfinite(lo)) {
        if (!labelled) return;
        lo = 0.0;  // no data yet: an empty chart labelled with round ticks all the same
        hi = 1.0;
    } else {
        double span = hi - lo;
        if (span < 1e-9) span = std::max(std::abs(hi) * 0.1, 1.0);
        lo -= 0.08 * span;
        hi += 0.08 * span;
    }
    // Keep the axis still while the data wobble inside it (no jitter at 30 Hz), as long as the
    // ticks it has fit the plot area (which a resize may have changed).
    const double curLo = axisY_->min(), curHi = axisY_->max();
    const double curSpan = curHi - curLo;
    const int most = mostValueLabels();
    const bool ticksFit = !labelled || (ticksY_.size() >= std::min(minValueLabels_, most) && ticksY_.size() <= most);
    if (lo >= curLo && hi <= curHi && (hi - lo) > 0.6 * curSpan && ticksFit) return;
    if (labelled) {
        fitRange(lo, hi, minValueLabels_, most);  // round ticks, as many as asked for, that fit
    } else {
        niceRange(lo, hi, 10);  // ends on round values, to a tenth of the span
    }
    axisY_->setRange(lo, hi);
}

int QtChartsPlot::plotWidthPx() const {
    return std::max(50, static_cast<int>(chart_->plotArea().width()));
}

int QtChartsPlot::plotHeightPx() const {
    return std::max(20, static_cast<int>(chart_->plotArea().height()));
}

double QtChartsPlot::yMin() const { return axisY_->min(); }
double QtChartsPlot::yMax() const { return axisY_->max(); }

}  // namespace ehss::ui
