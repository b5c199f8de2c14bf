#include "Decimate.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace ehss::ui {

namespace {

// Min and max of get over samples [i, j), as two points in time order (one if the same sample).
struct ColumnExtremes {
    QPointF a, b;
    bool two;
};
ColumnExtremes reduceColumn(const experiment::Sample* samples, std::size_t i, std::size_t j, SampleGetter get) {
    std::size_t iMin = i, iMax = i;
    double vMin = get(samples[i]), vMax = vMin;
    for (std::size_t m = i + 1; m < j; ++m) {
        const double v = get(samples[m]);
        if (v < vMin) { vMin = v; iMin = m; }
        if (v > vMax) { vMax = v; iMax = m; }
    }
    const std::size_t a = std::min(iMin, iMax), b = std::max(iMin, iMax);
    return {QPointF(samples[a].t_s, a == iMin ? vMin : vMax), QPointF(samples[b].t_s, b == iMin ? vMin : vMax), b != a};
}

}  // namespace

void decimateMinMaxMulti(const experiment::Sample* samples, std::size_t n, const SampleGetter* gets,
                         std::size_t channels, double t0_s, double t1_s, int columns, QList<QPointF>* const* outs,
                         double gap_s) {
    if (n == 0 || channels == 0) return;
    columns = std::max(columns, 1);
    const auto gapBefore = [&](std::size_t i) { return i > 0 && samples[i].t_s - samples[i - 1].t_s > gap_s; };
    if (n <= static_cast<std::size_t>(2 * columns) || !(t1_s > t0_s)) {
        for (std::size_t k = 0; k < channels; ++k) {
            QList<QPointF>& out = *outs[k];
            out.reserve(out.size() + static_cast<qsizetype>(n));
            for (std::size_t i = 0; i < n; ++i) {
                if (gapBefore(i)) out.append(gapBreak(samples[i - 1].t_s, samples[i].t_s));
                out.append(QPointF(samples[i].t_s, gets[k](samples[i])));
            }
        }
        return;
    }
    for (std::size_t k = 0; k < channels; ++k) outs[k]->reserve(outs[k]->size() + 2 * columns + 2);
    const double scale = columns / (t1_s - t0_s);
    std::size_t i = 0;
    while (i < n) {
        // The column's samples [i, j) once, then every channel over them (they are in L1 now).
        // Column of sample i, and the time where the next column begins: one comparison per
        // sample instead of a floor (the column bounds are the same up to rounding at an edge).
        const double c = std::floor((samples[i].t_s - t0_s) * scale);
        const double tEnd = t0_s + (c + 1.0) / scale;
        std::size_t j = i + 1;
        while (j < n && samples[j].t_s < tEnd) ++j;
        const bool gap = gapBefore(i);
        for (std::size_t k = 0; k < channels; ++k) {
            if (gap) outs[k]->append(gapBreak(samples[i - 1].t_s, samples[i].t_s));
            const ColumnExtremes e = reduceColumn(samples, i, j, gets[k]);
            outs[k]->append(e.a);
            if (e.two) outs[k]->append(e.b);
        }
        i = j;
    }
}

void decimateMinMax(const experiment::Sample* samples, std::size_t n, SampleGetter get,
                    double t0_s, double t1_s, int columns, QList<QPointF>& out, double gap_s) {
    QList<QPointF>* outs[1] = {&out};
    decimateMinMaxMulti(samples, n, &get, 1, t0_s, t1_s, columns, outs, gap_s);
}

namespace {

// RDP on [a, b] of pts (all finite), marking kept points; an explicit stack, no recursion.
void rdp(const QList<QPointF>& pts, qsizetype a, qsizetype b, double sx, double sy, std::vector<char>& keep,
         std::vector<std::pair<qsizetype, qsizetype>>& stack) {
    stack.clear();
    stack.emplace_back(a, b);
    while (!stack.empty()) {
        const auto [i, j] = stack.back();
        stack.pop_back();
        if (j - i < 2) continue;
        const double x0 = pts[i].x() * sx, y0 = pts[i].y() * sy;
        const double dx = pts[j].x() * sx - x0, dy = pts[j].y() * sy - y0;
        const double len2 = dx * dx + dy * dy;
        double worst = 1.0;  // squared distance in tolerance units: only beyond 1 is kept
        qsizetype at = -1;
        for (qsizetype k = i + 1; k < j; ++k) {
            const double px = pts[k].x() * sx - x0, py = pts[k].y() * sy - y0;
            double d2;
            if (len2 <= 0.0) {
                d2 = px * px + py * py;
            } else {
                const double cross = px * dy - py * dx;
                d2 = cross * cross / len2;
                // Beyond the ends of the chord, the distance to the nearer end (an overshoot
                // in time order cannot happen, but a value spike at equal t can).
                const double dot = px * dx + py * dy;
                if (dot < 0.0) d2 = px * px + py * py;
                else if (dot > len2) d2 = (px - dx) * (px - dx) + (py - dy) * (py - dy);
            }
            if (d2 > worst) {
                worst = d2;
                at = k;
            }
        }
        if (at < 0) continue;
        keep[static_cast<std::size_t>(at)] = 1;
        stack.emplace_back(i, at);
        stack.emplace_back(at, j);
    }
}

}  // namespace

void simplifyPolyline(QList<QPointF>& pts, double tolX, double tolY) {
    const qsizetype n = pts.size();
    if (n < 3 || !(tolX > 0.0) || !(tolY > 0.0) || !std::isfinite(tolX) || !std::isfinite(tolY)) return;
    const double sx = 1.0 / tolX, sy = 1.0 / tolY;
    std::vector<char> keep(static_cast<std::size_t>(n), 0);
    std::vector<std::pair<qsizetype, qsizetype>> stack;
    // Runs of finite points are simplified separately; non-finite points are kept as breaks.
    qsizetype start = 0;
    for (qsizetype k = 0; k <= n; ++k) {
        const bool finite = k < n && std::isfinite(pts[k].x()) && std::isfinite(pts[k].y());
        if (finite) continue;
        if (k > start) {
            keep[static_cast<std::size_t>(start)] = 1;
            keep[static_cast<std::size_t>(k - 1)] = 1;
            rdp(pts, start, k - 1, sx, sy, keep, stack);
        }
        if (k < n) keep[static_cast<std::size_t>(k)] = 1;
        start = k + 1;
    }
    qsizetype w = 0;
    for (qsizetype k = 0; k < n; ++k) {
        if (keep[static_cast<std::size_t>(k)]) pts[w++] = pts[k];
    }
    pts.resize(w);
}

void IncrementalDecimator::reset() {
    source_ = {};
    gets_.clear();
    width_ = 0.0;
    gap_ = kNoGap;
    cols_.clear();
    pairs_.clear();
    head_ = 0;
    next_ = 0;
}

// Reduces the samples from index `from` (the first sample of a column) into columns up to
// kMax; returns the index where it stopped (n, or the first sample right of kMax).
std::size_t IncrementalDecimator::appendColumns(const experiment::Sample* samples, std::size_t n, std::size_t from,
                                                std::int64_t kMax) {
    const std::size_t m = gets_.size();
    const double inv = 1.0 / width_;
    std::size_t i = from;
    while (i < n) {
        // Column k holds k w <= t < (k + 1) w, evaluated with exactly these expressions
        // (floor(t / w) alone can disagree by one at a boundary), so the partition is a
        // function of t only: a fresh and an incremental pass agree column for column.
        const double t = samples[i].t_s;
        double kd = std::floor(t * inv);
        if (t >= (kd + 1.0) * width_) kd += 1.0;
        else if (t < kd * width_) kd -= 1.0;
        const auto k = static_cast<std::int64_t>(kd);
        if (k > kMax) break;
        const double tEnd = (kd + 1.0) * width_;
        std::size_t j = i + 1;
        while (j < n && samples[j].t_s < tEnd) ++j;
        scanned_ += j - i;
        cols_.push_back({k, i, i > 0 && t - samples[i - 1].t_s > gap_});
        for (std::size_t c = 0; c < m; ++c) {
            const ColumnExtremes e = reduceColumn(samples, i, j, gets_[c]);
            pairs_.push_back({e.a, e.b, e.two});
        }
        i = j;
    }
    return i;
}

void IncrementalDecimator::run(const Source& source, const experiment::Sample* samples, std::size_t n,
                               const SampleGetter* gets, std::size_t channels, double t0_s, double t1_s,
                               int columns, QList<QPointF>* const* outs, double gap_s) {
    scanned_ = 0;
    if (channels == 0) return;
    columns = std::max(columns, 1);
    if (!(t1_s > t0_s) || !std::isfinite(t0_s) || !std::isfinite(t1_s)) {
        for (std::size_t c = 0; c < channels; ++c) {
            decimateMinMax(samples, n, gets[c], t0_s, t1_s, columns, *outs[c], gap_s);
        }
        reset();
        return;
    }
    double width = (t1_s - t0_s) / columns;
    // A window of w seconds sliding along gives (t1 - t0) equal to w only up to rounding:
    // the same width to 1e-9 is the same column grid (the cached one, exactly).
    if (width_ > 0.0 && std::abs(width - width_) <= 1e-9 * width_) width = width_;
    const auto kLo = static_cast<std::int64_t>(std::floor(t0_s / width)) - 1;
    const auto kHi = static_cast<std::int64_t>(std::floor(t1_s / width)) + 1;
    const bool sameKey = source == source_ && width == width_ && gap_s == gap_ && gets_.size() == channels &&
                         std::equal(gets_.begin(), gets_.end(), gets);
    // Reusable when nothing left of the cached start is wanted and the history only grew.
    bool usable = sameKey && kStart_ <= kLo && next_ <= n;
    if (usable) {
        while (head_ < cols_.size() && cols_[head_].k < kLo) ++head_;
        kStart_ = kLo;
        // Everything cached was dropped (a jump far to the right): the scan position is lost.
        if (head_ == cols_.size() && !cols_.empty()) usable = false;
    }
    if (!usable) {
        reset();
        source_ = source;
        gets_.assign(gets, gets + channels);
        width_ = width;
        gap_ = gap_s;
        kStart_ = kLo;
        const double tFirst = static_cast<double>(kLo) * width;
        next_ = static_cast<std::size_t>(
            std::lower_bound(samples, samples + n, tFirst,
                             [](const experiment::Sample& s, double t) { return s.t_s < t; }) -
            samples);
    } else if (head_ < cols_.size()) {
        // Redo the last column (it may have been partial) and reduce what arrived since.
        next_ = cols_.back().first;
        cols_.pop_back();
        pairs_.resize(pairs_.size() - channels);
    }
    const std::size_t stop = appendColumns(samples, n, next_, kHi);
    if (head_ == cols_.size()) next_ = stop;  // no column yet: resume the scan there
    if (head_ > 4096 && head_ * 2 > cols_.size()) {
        cols_.erase(cols_.begin(), cols_.begin() + static_cast<std::ptrdiff_t>(head_));
        pairs_.erase(pairs_.begin(), pairs_.begin() + static_cast<std::ptrdiff_t>(head_ * channels));
        head_ = 0;
    }
    for (std::size_t c = 0; c < channels; ++c) outs[c]->reserve(outs[c]->size() + 2 * (columns + 3));
    bool any = false;  // no break before the first column shown: nothing to break from
    for (std::size_t col = head_; col < cols_.size() && cols_[col].k <= kHi; ++col) {
        if (cols_[col].k < kLo) continue;
        const bool gap = any && cols_[col].gapBefore;
        any = true;
        for (std::size_t c = 0; c < channels; ++c) {
            if (gap) {
                const std::size_t f = cols_[col].first;
                outs[c]->append(gapBreak(samples[f - 1].t_s, samples[f].t_s));
            }
            const Pair& p = pairs_[col * channels + c];
            outs[c]->append(p.a);
            if (p.two) outs[c]->append(p.b);
        }
    }
}

void LaneScan::update(const IncrementalDecimator::Source& source, const experiment::Sample* samples, std::size_t n,
                      std::size_t fullFrom) {
    if (!started_ || !(source == source_) || n < next_) {
        source_ = source;
        started_ = true;
        next_ = 0;
        intervals_.clear();
        open_.clear();
        steps_.clear();
        period_ = 0.0;
    }
    scanned_ = n - next_;
    constexpr std::size_t kSteps = 15;
    for (std::size_t i = next_; i < n; ++i) {
        const experiment::Sample& s = samples[i];
        if (period_ == 0.0 && i > fullFrom && s.t_s > samples[i - 1].t_s) {
            steps_.push_back(s.t_s - samples[i - 1].t_s);
            if (steps_.size() == kSteps) {
                std::nth_element(steps_.begin(), steps_.begin() + kSteps / 2, steps_.end());
                period_ = steps_[kSteps / 2];
            }
        }
        // Close the phases this sample is out of; open or extend the ones it is in.
        for (std::size_t k = 0; k < open_.size();) {
            Interval& iv = intervals_[open_[k].second];
            iv.t1_s = s.t_s;
            if (s.flags & open_[k].first) {
                ++k;
            } else {
                open_.erase(open_.begin() + static_cast<std::ptrdiff_t>(k));
            }
        }
        for (std::uint32_t bit = 1; bit != 0 && bit <= flags_; bit <<= 1) {
            if (!(flags_ & bit) || !(s.flags & bit)) continue;
            const bool isOpen = std::any_of(open_.begin(), open_.end(), [bit](const auto& o) { return o.first == bit; });
            if (isOpen) continue;
            intervals_.push_back({s.t_s, s.t_s, bit});
            open_.emplace_back(bit, intervals_.size() - 1);
        }
    }
    next_ = n;
}

}  // namespace ehss::ui
