#include "session/SampleStore.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

namespace ehss::session {

namespace {
std::uint64_t nextGeneration() {
    static std::atomic<std::uint64_t> counter{0};
    return ++counter;
}

using experiment::Sample;
using Getter = double (*)(const Sample&);

// The channels whose minimum and maximum each history bucket keeps (SI; the charts show
// positive multiples of these, so the same samples hold their extremes).
constexpr Getter kEnvelope[] = {
    [](const Sample& s) { return s.x_m; },
    [](const Sample& s) { return s.xd_m; },
    [](const Sample& s) { return s.x_m - s.xd_m; },  // e = x - x_d (MODEL.md)
    [](const Sample& s) { return s.v_m_s; },
    [](const Sample& s) { return s.p1_Pa; },
    [](const Sample& s) { return s.p2_Pa; },
    [](const Sample& s) { return s.ps_Pa; },
    [](const Sample& s) { return s.psd_Pa; },
    [](const Sample& s) { return s.psCmd_Pa; },
    [](const Sample& s) { return s.u_V; },
    [](const Sample& s) { return s.urv_V; },
    [](const Sample& s) { return s.pumpFlow_m3_s; },
    [](const Sample& s) { return s.margin_Pa; },
    [](const Sample& s) { return s.rx_m; },  // the shadow twin's residuals (0 without one)
    [](const Sample& s) { return s.rp1_Pa; },
    [](const Sample& s) { return s.rp2_Pa; },
    [](const Sample& s) { return s.rps_Pa; },
};

// The offsets in [0, m) to keep of a bucket of m samples starting at each of `lanes`: the
// first, the last and each envelope channel's argmin and argmax in every lane (a NaN value
// is never an extreme), ascending and unique.
void selectEnvelope(const std::vector<const Sample*>& lanes, std::size_t m, std::vector<std::size_t>& sel) {
    sel.clear();
    sel.push_back(0);
    sel.push_back(m - 1);
    for (const Sample* b : lanes) {
        for (Getter g : kEnvelope) {
            std::size_t lo = 0, hi = 0;
            double vlo = g(b[0]), vhi = vlo;
            for (std::size_t i = 1; i < m; ++i) {
                const double v = g(b[i]);
                if (v < vlo || std::isnan(vlo)) vlo = v, lo = i;
                if (v > vhi || std::isnan(vhi)) vhi = v, hi = i;
            }
            sel.push_back(lo);
            sel.push_back(hi);
        }
    }
    std::sort(sel.begin(), sel.end());
    sel.erase(std::unique(sel.begin(), sel.end()), sel.end());
}
}  // namespace

std::size_t SampleStore::samplesFor(double window_s, double sampleTime_s) {
    if (!(sampleTime_s > 0.0) || !std::isfinite(sampleTime_s)) {
        throw std::invalid_argument("control.sample_time = " + std::to_string(sampleTime_s) +
                                    " s: must be finite and > 0 s");
    }
    constexpr double kMaxWindow_s = 86400.0;
    if (!(window_s > 0.0) || window_s > kMaxWindow_s) {
        throw std::invalid_argument("full-resolution window = " + std::to_string(window_s) +
                                    " s: allowed (0, 86400] s");
    }
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(window_s / sampleTime_s)));
}

SampleStore::SampleStore() : generation_(nextGeneration()) {}

void SampleStore::clear() {
    for (auto& l : lanes_) l = Lane{};
    total_ = 0;
    rejected_ = 0;
    endTime_ = 0.0;
    generation_ = nextGeneration();
}

void SampleStore::setLanes(const std::vector<int>& supplies) {
    supplies_ = supplies;
    lanes_.assign(supplies.size(), Lane{});
    scratch_.assign(supplies.size(), {});
    total_ = 0;
    rejected_ = 0;
    endTime_ = 0.0;
    generation_ = nextGeneration();
}

int SampleStore::laneOfSupply(int supply) const {
    for (std::size_t i = 0; i < supplies_.size(); ++i) {
        if (supplies_[i] == supply) return static_cast<int>(i);
    }
    return -1;
}

void SampleStore::setLimits(const Limits& limits) {
    const auto check = [](std::size_t v, const char* field) {
        if (v == 0) throw std::invalid_argument(std::string("sample store ") + field + " = 0 samples: must be >= 1");
    };
    check(limits.recentSamples, "recentSamples");
    check(limits.historySamples, "historySamples");
    check(limits.bucketSamples, "bucketSamples");
    limits_ = limits;
}

std::size_t SampleStore::maxKeptPerLane() const {
    // A bucket's envelope: first, last and two per channel in up to every lane.
    const std::size_t bucketMax = 2 + 2 * std::size(kEnvelope) * std::max<std::size_t>(1, lanes_.size());
    return limits_.recentSamples + batch() + limits_.historySamples + bucketMax;
}

void SampleStore::reserve(std::size_t samplesPerLane) {
    const std::size_t n = std::min(samplesPerLane, maxKeptPerLane());
    for (auto& l : lanes_) l.kept.reserve(n);
}

std::size_t SampleStore::historyCount(int lane) const { return lanes_[static_cast<std::size_t>(lane)].history(); }

std::size_t SampleStore::historyBucketSamples(int lane) const {
    const Lane& l = lanes_[static_cast<std::size_t>(lane)];
    return l.ends.empty() ? 0 : l.width;
}

double SampleStore::fullResolutionFrom_s(int lane) const {
    const Lane& l = lanes_[static_cast<std::size_t>(lane)];
    if (l.ends.empty()) return -std::numeric_limits<double>::infinity();
    return l.history() < l.kept.size() ? l.kept[l.history()].t_s : l.kept.back().t_s;
}

std::size_t SampleStore::keptSamples() const {
    std::size_t n = 0;
    for (const auto& l : lanes_) n += l.kept.size();
    return n;
}

// An eighth of the window, at least a bucket.
std::size_t SampleStore::batch() const { return std::max(limits_.bucketSamples, limits_.recentSamples / 8); }

void SampleStore::append(const experiment::Sample& s) {
    if (s.lane < 0 || s.lane >= laneCount()) {
        ++rejected_;
        return;
    }
    Lane& l = lanes_[static_cast<std::size_t>(s.lane)];
    l.kept.push_back(s);
    ++total_;
    endTime_ = std::max(endTime_, s.t_s);
    if (l.recent() >= limits_.recentSamples + batch()) moveToHistory(s.lane);
}

// Moves the oldest batch of the trigger lane's recent samples, and of every lane in lockstep
// with it (the same history layout, and due now or at its next sample), into the
// history: the batch first tops up the last bucket to `width` samples, then fills new
// buckets of `width`; each bucket is reduced to its envelope. Then, while the history is over
// its limit, neighbouring buckets are merged pairwise and the width doubles, so every bucket
// but the last covers exactly `width` samples (uniform resolution over the run).
void SampleStore::moveToHistory(int trigger) {
    Lane& t = lanes_[static_cast<std::size_t>(trigger)];
    const std::size_t b = batch();
    std::vector<std::size_t> group;
    for (std::size_t i = 0; i < lanes_.size(); ++i) {
        const Lane& l = lanes_[i];
        if (static_cast<int>(i) == trigger ||
            (l.recent() + 1 >= limits_.recentSamples + b && l.ends == t.ends && l.width == t.width &&
             l.lastCovered == t.lastCovered)) {
            group.push_back(i);
        }
    }
    std::vector<std::size_t> ends = t.ends;
    std::size_t width = t.width ? t.width : limits_.bucketSamples;
    std::size_t lastCovered = t.lastCovered;
    std::vector<const Sample*> heads(group.size());
    std::vector<std::size_t> sel;
    // Reduces scratch[begin, size) of every lane in the group to its envelope, in place (a
    // selection never grows; the offsets ascend).
    const auto reduceTail = [&](std::size_t begin) {
        const std::size_t m = scratch_[group[0]].size() - begin;
        for (std::size_t g = 0; g < group.size(); ++g) heads[g] = scratch_[group[g]].data() + begin;
        selectEnvelope(heads, m, sel);
        for (std::size_t g : group) {
            Sample* v = scratch_[g].data();
            for (std::size_t j = 0; j < sel.size(); ++j) v[begin + j] = v[begin + sel[j]];
            scratch_[g].resize(begin + sel.size());
        }
    };
    const std::size_t hist = t.history();
    for (std::size_t g : group) {
        const Lane& l = lanes_[g];
        scratch_[g].assign(l.kept.begin(), l.kept.begin() + static_cast<std::ptrdiff_t>(hist));
    }
    for (std::size_t pos = 0; pos < b;) {
        const bool topUp = !ends.empty() && lastCovered < width;
        const std::size_t m = std::min(topUp ? width - lastCovered : width, b - pos);
        const std::size_t begin = topUp ? (ends.size() > 1 ? ends[ends.size() - 2] : 0) : scratch_[group[0]].size();
        for (std::size_t g : group) {
            const auto from = lanes_[g].kept.begin() + static_cast<std::ptrdiff_t>(hist + pos);
            scratch_[g].insert(scratch_[g].end(), from, from + static_cast<std::ptrdiff_t>(m));
        }
        reduceTail(begin);
        if (topUp) {
            ends.back() = scratch_[group[0]].size();
            lastCovered += m;
        } else {
            ends.push_back(scratch_[group[0]].size());
            lastCovered = m;
        }
        pos += m;
    }
    // Over the limit: merge neighbouring buckets (the envelope of two is that of the union
    // of their envelopes, exactly).
    while (scratch_[group[0]].size() > limits_.historySamples && ends.size() > 1) {
        std::vector<std::size_t> merged;
        std::size_t write = 0, begin = 0;
        for (std::size_t k = 0; k < ends.size(); k += 2) {
            const bool pair = k + 1 < ends.size();
            const std::size_t end = pair ? ends[k + 1] : ends[k];
            for (std::size_t g = 0; g < group.size(); ++g) heads[g] = scratch_[group[g]].data() + begin;
            selectEnvelope(heads, end - begin, sel);
            for (std::size_t g : group) {
                Sample* v = scratch_[g].data();
                for (std::size_t j = 0; j < sel.size(); ++j) v[write + j] = v[begin + sel[j]];
            }
            write += sel.size();
            merged.push_back(write);
            if (k + 2 >= ends.size() && pair) lastCovered += width;  // the last bucket and a full one
            begin = end;
        }
        for (std::size_t g : group) scratch_[g].resize(write);
        ends = std::move(merged);
        width *= 2;
    }
    // Back into the kept arrays: the new history, then the rest of the recent samples.
    for (std::size_t g : group) {
        Lane& l = lanes_[g];
        const std::vector<Sample>& h = scratch_[g];
        std::copy(h.begin(), h.end(), l.kept.begin());
        const auto tail = l.kept.begin() + static_cast<std::ptrdiff_t>(hist + b);
        const auto newEnd = std::copy(tail, l.kept.end(), l.kept.begin() + static_cast<std::ptrdiff_t>(h.size()));
        l.kept.erase(newEnd, l.kept.end());
        l.ends = ends;
        l.width = width;
        l.lastCovered = lastCovered;
    }
    generation_ = nextGeneration();
}

const experiment::Sample* SampleStore::last(int lane) const {
    if (lane < 0 || lane >= laneCount() || lanes_[static_cast<std::size_t>(lane)].kept.empty()) return nullptr;
    return &lanes_[static_cast<std::size_t>(lane)].kept.back();
}

const experiment::Sample* SampleStore::nearest(int lane, double t_s) const {
    if (lane < 0 || lane >= laneCount()) return nullptr;
    const auto& v = lanes_[static_cast<std::size_t>(lane)].kept;
    if (v.empty()) return nullptr;
    auto it = std::lower_bound(v.begin(), v.end(), t_s,
                               [](const experiment::Sample& s, double t) { return s.t_s < t; });
    if (it == v.end()) return &v.back();
    if (it != v.begin() && (t_s - (it - 1)->t_s) < (it->t_s - t_s)) --it;
    return &*it;
}

}  // namespace ehss::session
