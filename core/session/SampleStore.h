#pragma once
// The GUI side store of a run's lanes, appended from the loop's ring once per GUI batch. Its
// memory is bounded whatever the run's length (an operator's 8-hour endurance run included):
//
//   lane(l) = [ history | recent ]
//
//  - recent: the newest samples at full resolution (Limits::recentSamples per lane, 2 min at
//    1 kHz by default: samplesFor(window_s, sampleTime_s) converts a run-time window);
//  - history: everything older, min/max-decimated in buckets of consecutive samples. A bucket
//    keeps, of its own samples, the first, the last, and for each envelope channel (position,
//    reference, error e = x - x_d, velocity, pressures p1 p2 ps p_sd, supply command, valve
//    and PRV commands, pump flow, margin) the sample holding its minimum and the one holding
//    its maximum, in time order and unaltered: peaks are never lost and every kept sample is a
//    real one (the cursor reads consistent values). Lanes filled in lockstep (the simulated
//    lanes of a run) keep the same ticks in every lane (the union of their selections), so
//    lane(a)[i] and lane(b)[i] stay one tick. When the history passes
//    Limits::historySamples, neighbouring buckets are merged pairwise (their envelope is the
//    envelope of the union, exactly) and the bucket width doubles: every bucket covers the
//    same number of samples (the newest one fills up), one resolution over the whole past.
//
// The oldest recent samples move into the history in batches (an eighth of the window), so
// a frame's append stays O(new samples) and the kept arrays move once per batch; each move
// changes generation(). Plots decimate from lane(l) on every redraw: any time range is drawn
// at the resolution kept (full resolution inside the recent window, the bucket envelope
// before fullResolutionFrom_s()); zoom and pan into the past work on the history.
//
// What an export of a long run contains (RunExport iterates lane(l)): the samples kept, i.e.
// the decimated history (irregular ticks) followed by the full-resolution window. The
// full-rate record of a long run is its recording on disk (--record, or the GUI's automatic
// recording of a hardware run), never this store. Qt-free (it moves to core/session).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "experiment/Sample.h"

namespace ehss::session {

class SampleStore {
public:
    struct Limits {
        std::size_t recentSamples = 120000;  // per lane at full resolution (2 min at 1 kHz)
        std::size_t historySamples = 16384;  // per lane (about 3.8 MB at ~232 bytes a sample)
        std::size_t bucketSamples = 64;      // samples per history bucket before any merge
    };
    // Full-resolution samples per lane for a window of run time (at least one sample);
    // throws std::invalid_argument naming the field, value, unit and range.
    static std::size_t samplesFor(double window_s, double sampleTime_s);

    SampleStore();
    void clear();
    // Changes whenever samples already stored change (clear, setLanes, and each move of the
    // oldest recent samples into the history), unique across all stores of the process, so a
    // cache keyed by it never mistakes one history for another.
    std::uint64_t generation() const { return generation_; }
    // Lanes in runner order with their supply kind (model::SupplyKind as int).
    void setLanes(const std::vector<int>& supplies);
    int laneCount() const { return static_cast<int>(lanes_.size()); }
    int laneSupply(int lane) const { return supplies_[static_cast<std::size_t>(lane)]; }
    // Lane index of a supply kind, or -1.
    int laneOfSupply(int supply) const;
    // Reserves for that many samples per lane, at most the bound maxKeptPerLane().
    void reserve(std::size_t samplesPerLane);

    // Applies from the next append (a smaller window is reached a batch per append). Throws
    // std::invalid_argument for a zero count (the field named).
    void setLimits(const Limits& limits);
    const Limits& limits() const { return limits_; }
    // Most samples a lane ever holds: the window, one batch waiting to move, the history and
    // one bucket's envelope over it.
    std::size_t maxKeptPerLane() const;

    void append(const experiment::Sample& s);
    // The lane's kept samples, times ascending: history then recent (see above).
    std::span<const experiment::Sample> lane(int lane) const {
        return lanes_[static_cast<std::size_t>(lane)].kept;
    }
    // lane(l)[0, historyCount(l)) is the decimated history.
    std::size_t historyCount(int lane) const;
    // Samples per bucket of the widest history bucket (0: no history yet); consecutive kept
    // history samples are at most that many ticks apart.
    std::size_t historyBucketSamples(int lane) const;
    // Time of the lane's first full-resolution sample; -inf while nothing was decimated.
    double fullResolutionFrom_s(int lane) const;
    std::uint64_t totalSamples() const { return total_; }  // appended (kept or decimated)
    std::size_t keptSamples() const;                       // held now, all lanes
    std::uint64_t rejected() const { return rejected_; }  // bad lane index
    double endTime_s() const { return endTime_; }
    const experiment::Sample* last(int lane) const;
    // Kept sample nearest to t (nullptr if the lane is empty).
    const experiment::Sample* nearest(int lane, double t_s) const;

private:
    struct Lane {
        std::vector<experiment::Sample> kept;
        std::vector<std::size_t> ends;  // end index in kept of each history bucket
        std::size_t width = 0;          // samples each bucket covers (the last: lastCovered)
        std::size_t lastCovered = 0;
        std::size_t history() const { return ends.empty() ? 0 : ends.back(); }
        std::size_t recent() const { return kept.size() - history(); }
    };
    std::size_t batch() const;
    void moveToHistory(int trigger);

    Limits limits_;
    std::vector<int> supplies_;
    std::vector<Lane> lanes_;
    std::vector<std::vector<experiment::Sample>> scratch_;  // per lane, reused by moveToHistory
    std::uint64_t total_ = 0;
    std::uint64_t rejected_ = 0;
    double endTime_ = 0.0;
    std::uint64_t generation_;
};

}  // namespace ehss::session
