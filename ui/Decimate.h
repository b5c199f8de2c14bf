#pragma once
// Min/max-per-pixel-column decimation (PlotJuggler, and every scope): for each of `columns`
// equal slices of [t0, t1] the samples' min and max are kept in time order, so a line drawn
// through them has the same envelope as the raw data at that width. Spikes never vanish.
//
// Gaps: where two consecutive samples are more than gap_s apart in t (no samples arrived, e.g.
// a lost connection to the rig), a break point (t in the middle of the gap, y NaN) goes
// between them, and the plot draws no line across (Plot.h). Times may be negative (the
// approach before the experiment clock starts) and repeat (a hold freezes t).
#include <QList>
#include <QPointF>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "Channels.h"

namespace ehss::ui {

inline constexpr double kNoGap = std::numeric_limits<double>::infinity();

// The break point drawn between two samples a gap apart.
inline QPointF gapBreak(double tBefore_s, double tAfter_s) {
    return {0.5 * (tBefore_s + tAfter_s), std::numeric_limits<double>::quiet_NaN()};
}

// Appends to out (not cleared) the decimated points of get(samples[i]) for i in [0, n).
// When n <= 2 * columns the samples are copied as they are (with the gap breaks).
void decimateMinMax(const experiment::Sample* samples, std::size_t n, SampleGetter get,
                    double t0_s, double t1_s, int columns, QList<QPointF>& out, double gap_s = kNoGap);

// The same for several channels of one sample array in a single pass: column by column, each
// column's samples are read from memory once and every channel is reduced over them while
// they sit in cache (a Sample is about 200 bytes; one pass per channel was memory bound).
// outs[k] receives exactly what decimateMinMax(..., gets[k], ..., *outs[k]) would append.
void decimateMinMaxMulti(const experiment::Sample* samples, std::size_t n, const SampleGetter* gets,
                         std::size_t channels, double t0_s, double t1_s, int columns, QList<QPointF>* const* outs,
                         double gap_s = kNoGap);

// Incremental min/max decimation for a live, growing history: the columns are anchored at
// t = 0 (column k holds the samples with k w <= t < (k + 1) w, w = (t1 - t0) / columns), so while
// the rolling window slides or the whole-run view grows, the columns already reduced stay
// valid and only the newest one or two are recomputed: a frame costs O(new samples), not
// O(samples in view). The cache is keyed by the source (store, its generation, lane), the
// channels, the column width and the gap; a change of any of them, or a pan to earlier
// columns, recomputes from the samples. Output per channel: the min and max of each column in
// time order, one column either side of [t0, t1] included so lines run to the plot edges, and
// a break before each column whose first sample is more than gap_s after the sample before it
// (a gap shorter than a column inside one column is below a pixel and drawn through).
class IncrementalDecimator {
public:
    struct Source {
        const void* store = nullptr;
        std::uint64_t generation = 0;
        int lane = -1;
        bool operator==(const Source&) const = default;
    };
    // samples: the lane's whole history (times ascending); appends to *outs[k] (not cleared).
    void run(const Source& source, const experiment::Sample* samples, std::size_t n, const SampleGetter* gets,
             std::size_t channels, double t0_s, double t1_s, int columns, QList<QPointF>* const* outs,
             double gap_s = kNoGap);
    void reset();
    // Samples read by the last run (a test sees the incremental path at work).
    std::size_t lastScanned() const { return scanned_; }

private:
    struct Column {
        std::int64_t k;
        std::size_t first;  // index of its first sample
        bool gapBefore;     // samples[first - 1] is more than gap_ before samples[first]
    };
    struct Pair {
        QPointF a, b;
        bool two;
    };
    std::size_t appendColumns(const experiment::Sample* samples, std::size_t n, std::size_t from, std::int64_t kMax);

    Source source_;
    std::vector<SampleGetter> gets_;
    double width_ = 0.0;
    double gap_ = kNoGap;
    std::vector<Column> cols_;  // ascending k; [head_, size) live
    std::vector<Pair> pairs_;   // channels per column, same order
    std::size_t head_ = 0;
    std::int64_t kStart_ = 0;  // leftmost column the cache covers
    std::size_t next_ = 0;     // first sample not yet in a column (valid while no column is cached)
    std::size_t scanned_ = 0;
};

// Removes, in place, the points a line drawn through the rest passes within tolerance of
// (Ramer-Douglas-Peucker, perpendicular distance after scaling x by 1/tolX and y by 1/tolY).
// With the tolerances set to a fraction of a pixel the drawn line is unchanged to that
// fraction, every peak that stands out by more than it is kept, and a smooth trace drops from
// two points per pixel column to a few per curve: Qt Charts strokes every point of a series
// (for its hit-test shape, on each data and axis change), which dominated the GUI frame.
// The first and last points are always kept; non-finite points are kept and split the line.
void simplifyPolyline(QList<QPointF>& pts, double tolX, double tolY);

// What the charts need to know about one lane's history beyond its values, kept up to date
// incrementally: each update() reads only the samples appended since the last one (all of
// them after the source changed: another store, a new generation, another lane).
//  - the intervals of the run phases in `flags` (approach, tripped: Sample.h), each from its
//    first flagged sample to the first sample after it without the flag, or to its last
//    sample while the phase lasts;
//  - the sample period: the median spacing of the first 15 increasing steps of t from
//    samples[fullFrom] on (a hold repeats t: those steps are left out; before fullFrom the
//    samples are a decimated history, SampleStore.h), and from it the gap threshold, 3 periods.
class LaneScan {
public:
    struct Interval {
        double t0_s, t1_s;
        std::uint32_t flag;
        bool operator==(const Interval&) const = default;
    };
    explicit LaneScan(std::uint32_t flags = experiment::kSampleApproach | experiment::kSampleTripped)
        : flags_(flags) {}
    void update(const IncrementalDecimator::Source& source, const experiment::Sample* samples, std::size_t n,
                std::size_t fullFrom = 0);
    const std::vector<Interval>& intervals() const { return intervals_; }
    double period_s() const { return period_; }  // 0 until known
    double gap_s() const { return period_ > 0.0 ? 3.0 * period_ : kNoGap; }
    std::size_t lastScanned() const { return scanned_; }

private:
    std::uint32_t flags_;
    IncrementalDecimator::Source source_;
    bool started_ = false;
    std::size_t next_ = 0;
    std::vector<Interval> intervals_;
    std::vector<std::pair<std::uint32_t, std::size_t>> open_;  // flag, index into intervals_
    std::vector<double> steps_;
    double period_ = 0.0;
    std::size_t scanned_ = 0;
};

}  // namespace ehss::ui
