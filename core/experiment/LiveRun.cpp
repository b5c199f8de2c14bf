#include "experiment/LiveRun.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ehss::experiment {

namespace {

constexpr std::int64_t kNsPerS = 1000000000;

std::int64_t monotonicNs() noexcept {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void sleepUntilNs(std::int64_t deadline_ns) noexcept {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
    ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

}  // namespace

const char* liveStateName(LiveState state) {
    switch (state) {
        case LiveState::Idle: return "idle";
        case LiveState::Running: return "running";
        case LiveState::Paused: return "paused";
        case LiveState::Finished: return "finished";
        case LiveState::Stopped: return "stopped";
        case LiveState::Failed: return "failed";
    }
    return "?";
}

// ---- LiveRun -------------------------------------------------------------------------------

void LiveRun::validateSpeed(double speed) {
    if (speed == kAsFastAsPossible) return;
    if (!std::isfinite(speed) || speed < kMinLiveSpeed || speed > kMaxLiveSpeed) {
        throw std::invalid_argument("live run: speed " + model::formatValue(speed) +
                                    " x real time is out of range; allowed [0.1, 10] or 0 (as fast as possible)");
    }
}

LiveRun::LiveRun(std::unique_ptr<ExperimentRunner> runner, const LiveRunConfig& config)
    : config_(config),
      runner_(std::move(runner)),
      samples_(config.ringCapacity),
      events_(config.eventCapacity),
      sink_(samples_, &events_) {
    if (!runner_) throw std::invalid_argument("live run: no runner");
    validateSpeed(config.speed);
    if (config.realtimePriority && (config.fifoPriority < 1 || config.fifoPriority > 99)) {
        throw std::invalid_argument("live run: fifoPriority " + std::to_string(config.fifoPriority) +
                                    " out of range; allowed [1, 99]");
    }
    speed_.store(config.speed);
    runner_->addSink(&sink_);
}

LiveRun::~LiveRun() {
    stop();
    join();
}

void LiveRun::start() {
    if (thread_.joinable() || state() != LiveState::Idle) {
        throw std::logic_error("live run: start() called twice");
    }
    runner_->start();
    setState(LiveState::Running);
    thread_ = std::thread([this] { loop(); });
}

void LiveRun::pause() {
    pauseRequested_.store(true, std::memory_order_release);
}

void LiveRun::resume() {
    {
        std::lock_guard<std::mutex> lock(controlMutex_);
        pauseRequested_.store(false, std::memory_order_release);
        stepRequests_.store(0, std::memory_order_release);  // a step belongs to its pause
    }
    controlCv_.notify_all();
}

void LiveRun::step() {
    if (config_.holdWhilePaused) return;  // hardware: the loop never stands still
    {
        std::lock_guard<std::mutex> lock(controlMutex_);
        if (pauseRequested_.load(std::memory_order_acquire)) {
            stepRequests_.fetch_add(1, std::memory_order_acq_rel);
        } else {
            // Running: a step is "pause now", never a tick saved up for a later pause (that
            // made a breakpoint at 0.2 s followed by steps end at 205 ticks, not 200).
            pauseRequested_.store(true, std::memory_order_release);
        }
    }
    controlCv_.notify_all();
}

void LiveRun::stop() {
    {
        std::lock_guard<std::mutex> lock(controlMutex_);
        stopRequested_.store(true, std::memory_order_release);
    }
    controlCv_.notify_all();
}

void LiveRun::setSpeed(double speed) {
    validateSpeed(speed);
    speed_.store(speed, std::memory_order_release);
    speedVersion_.fetch_add(1, std::memory_order_acq_rel);
}

void LiveRun::join() {
    if (thread_.joinable()) thread_.join();
}

bool LiveRun::waitEnded(double timeout_s) {
    const std::int64_t end = monotonicNs() + static_cast<std::int64_t>(timeout_s * 1e9);
    while (!isEnded()) {
        if (monotonicNs() >= end) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
}

LiveStatus LiveRun::status() const {
    LiveStatus s;
    s.state = state();
    s.speed = speed_.load(std::memory_order_acquire);
    s.simTime_s = simTime_s_.load(std::memory_order_acquire);
    s.duration_s = runner_->config().experiment.duration_s;
    s.wallRunning_s = wallRunning_s_.load(std::memory_order_acquire);
    s.realTimeFactor = s.wallRunning_s > 0.0 ? s.simTime_s / s.wallRunning_s : 0.0;
    s.ticksExpected = runner_->totalTicks();
    s.ticksDone = ticksDone_.load(std::memory_order_acquire);
    s.ticksSkipped = ticksSkipped_.load(std::memory_order_acquire);
    s.clockSlips = clockSlips_.load(std::memory_order_acquire);
    s.overruns = overruns_.load(std::memory_order_acquire);
    s.lateness = lateness_.stats();
    s.phase = runner_->phase();
    s.experimentTime_s = runner_->experimentTime_s();
    s.approach_s = runner_->approachDuration_s();
    s.samplesPushed = samples_.pushed();
    s.samplesDropped = samples_.dropped();
    s.eventsDropped = events_.dropped();
    s.realtimeApplied = realtimeApplied_.load();
    s.fifoRequested = config_.realtimePriority;
    s.fifoGranted = fifoGranted_.load();
    s.fifoErrno = fifoErrno_.load();
    s.mlockRequested = config_.lockMemory;
    s.mlockGranted = mlockGranted_.load();
    s.mlockErrno = mlockErrno_.load();
    return s;
}

void LiveRun::applyRealtimeRequests() {
    if (config_.realtimePriority) {
        sched_param sp{};
        sp.sched_priority = config_.fifoPriority;
        const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
        fifoGranted_.store(rc == 0);
        fifoErrno_.store(rc);
    }
    if (config_.lockMemory) {
        const bool ok = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
        mlockGranted_.store(ok);
        mlockErrno_.store(ok ? 0 : errno);
    }
    realtimeApplied_.store(true);
}

void LiveRun::countLoad(std::uint64_t k, std::uint64_t skipped, double t_s) noexcept {
    // Bucket b holds the ticks k with k / bucketTicks_ == b (mod kLoadBuckets); a bucket is
    // cleared when its turn comes round again, and the window is reported at each new bucket.
    static_assert(kLoadBuckets > 1);
    const std::uint64_t span = bucketTicks_ * kLoadBuckets;
    // The skipped ticks first, then tick k itself (a stall longer than the window: its end).
    for (std::uint64_t j = skipped > 2 * span ? k - 2 * span : k - skipped; j <= k; ++j) {
        const auto bucket = static_cast<std::size_t>((j / bucketTicks_) % kLoadBuckets);
        if (j % bucketTicks_ == 0) {
            // Bucket `bucket` still holds the oldest complete one: the ten buckets are the last
            // window, reported before it is cleared for reuse.
            rig::TickGuard* guard = runner_->tickGuard();
            if (j > 0 && guard) {
                std::uint64_t scheduledSum = 0, skippedSum = 0;
                for (int b = 0; b < kLoadBuckets; ++b) {
                    scheduledSum += bucketScheduled_[static_cast<std::size_t>(b)];
                    skippedSum += bucketSkipped_[static_cast<std::size_t>(b)];
                }
                rig::LinkStats link;
                rig::RecentReplies replies;
                if (runner_->backend(0).linkStats(link)) {
                    replies = {link.recentRoundTripP50_s, link.recentRoundTripMax_s, link.recentRoundTrips};
                }
                const double ts = runner_->sampleTime_s();
                guard->onLoopLoad(t_s, skippedSum, scheduledSum, static_cast<double>(scheduledSum) * ts, replies, ts);
            }
            bucketScheduled_[bucket] = 0;
            bucketSkipped_[bucket] = 0;
        }
        ++bucketScheduled_[bucket];
        if (j < k) ++bucketSkipped_[bucket];
    }
}

bool LiveRun::tickOnce(double t_s) {
    const TickStatus st = runner_->tick(t_s);
    simTime_s_.store(t_s, std::memory_order_release);
    ticksDone_.fetch_add(1, std::memory_order_acq_rel);
    if (st == TickStatus::Failed) {
        setState(LiveState::Failed);
        return false;
    }
    return st == TickStatus::Running;
}

void LiveRun::loop() {
    applyRealtimeRequests();
    const double ts = runner_->sampleTime_s();
    const std::size_t lanes = runner_->laneCount();
    const double window = runner_->activeParameters().get("safety.overload_window");
    bucketTicks_ = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(window / kLoadBuckets / ts)));
    bucketScheduled_.fill(0);
    bucketSkipped_.fill(0);
    bool holding = false;

    std::uint64_t k = 0;  // next scheduled tick
    std::int64_t wallAnchor = monotonicNs();
    double simAnchor = 0.0;
    double speed = speed_.load(std::memory_order_acquire);
    std::uint32_t speedSeen = speedVersion_.load(std::memory_order_acquire);
    std::int64_t runningSince = wallAnchor;
    double wallBefore = 0.0;  // running wall time before the current running stretch
    auto updateWall = [&](std::int64_t now) {
        wallRunning_s_.store(wallBefore + static_cast<double>(now - runningSince) * 1e-9,
                             std::memory_order_release);
    };
    auto reanchor = [&](std::int64_t now) {
        wallAnchor = now;
        simAnchor = static_cast<double>(k) * ts;
    };
    LiveState endState = LiveState::Finished;

    while (true) {
        if (stopRequested_.load(std::memory_order_acquire)) {
            endState = LiveState::Stopped;
            break;
        }
        std::uint64_t total = runner_->totalTicks();  // grows during the approach and holds
        if (k >= total) break;
        if (static_cast<double>(k) * ts >= pauseAt_s_.load(std::memory_order_acquire)) {
            pauseAt_s_.store(std::numeric_limits<double>::infinity(), std::memory_order_release);
            pauseRequested_.store(true, std::memory_order_release);
        }
        const bool pause = pauseRequested_.load(std::memory_order_acquire);
        if (config_.holdWhilePaused && pause != holding) {
            // Hardware: the loop goes on, holding the reference (see LiveRunConfig).
            holding = pause;
            runner_->setHold(holding);
            stepRequests_.store(0, std::memory_order_release);
            setState(holding ? LiveState::Paused : LiveState::Running);
        }

        if (pause && !config_.holdWhilePaused) {
            std::int64_t now = monotonicNs();
            updateWall(now);
            wallBefore = wallRunning_s_.load();
            setState(LiveState::Paused);
            bool ended = false;
            {
                std::unique_lock<std::mutex> lock(controlMutex_);
                while (true) {
                    controlCv_.wait(lock, [&] {
                        return stopRequested_.load() || !pauseRequested_.load() ||
                               stepRequests_.load() > 0;
                    });
                    if (stopRequested_.load() || !pauseRequested_.load()) break;
                    stepRequests_.fetch_sub(1);
                    lock.unlock();
                    // One unpaced tick at the next nominal time.
                    const bool more = tickOnce(static_cast<double>(k) * ts);
                    ++k;
                    lock.lock();
                    if (!more || k >= total) {
                        ended = true;
                        break;
                    }
                }
            }
            if (ended) {
                endState = state() == LiveState::Failed ? LiveState::Failed : LiveState::Finished;
                break;
            }
            if (stopRequested_.load()) {
                endState = LiveState::Stopped;
                break;
            }
            setState(LiveState::Running);
            now = monotonicNs();
            runningSince = now;
            reanchor(now);
            continue;
        }

        const std::uint32_t sv = speedVersion_.load(std::memory_order_acquire);
        if (sv != speedSeen) {
            speedSeen = sv;
            speed = speed_.load(std::memory_order_acquire);
            reanchor(monotonicNs());
        }

        if (speed == kAsFastAsPossible) {
            if (config_.backpressure) {
                while (samples_.freeSpace() < lanes && !stopRequested_.load(std::memory_order_acquire) &&
                       !pauseRequested_.load(std::memory_order_acquire)) {
                    sleepUntilNs(monotonicNs() + 200000);
                }
                if (samples_.freeSpace() < lanes) continue;  // stop or pause requested
            }
            const bool more = tickOnce(static_cast<double>(k) * ts);
            ++k;
            if ((k & 63u) == 0) updateWall(monotonicNs());
            if (!more) break;
            continue;
        }

        // Paced: sleep to the absolute deadline of tick k.
        const double period_ns = ts / speed * 1e9;
        const std::uint64_t kBefore = k;
        const std::int64_t deadline =
            wallAnchor + static_cast<std::int64_t>(std::llround((static_cast<double>(k) * ts - simAnchor) / speed * 1e9));
        sleepUntilNs(deadline);
        const std::int64_t now = monotonicNs();
        const std::int64_t late = now - deadline;
        lateness_.record(late);
        // Deadlines passed by more than a whole period are skipped, never burst through.
        const auto behind = static_cast<std::uint64_t>(static_cast<double>(late > 0 ? late : 0) / period_ns);
        if (behind > 0 && config_.nominalTicks) {
            // The simulated clock slips: tick k now, at its nominal time, and pace from here.
            clockSlips_.fetch_add(1, std::memory_order_acq_rel);
            reanchor(now);
        } else if (behind > 0) {
            std::uint64_t skip = std::min<std::uint64_t>(behind, total - k);
            // Never skip over a breakpoint: stop skipping at its tick and pause there.
            const double bp = pauseAt_s_.load(std::memory_order_acquire);
            if (std::isfinite(bp)) {
                const auto kb = static_cast<std::uint64_t>(std::max(0.0, std::ceil(bp / ts - 1e-9)));
                if (kb > k) skip = std::min(skip, kb - k);
            }
            ticksSkipped_.fetch_add(skip, std::memory_order_acq_rel);
            k += skip;
            if (k >= total) {
                updateWall(now);
                break;
            }
            if (static_cast<double>(k) * ts >= bp) continue;  // pauses at the top of the loop
        }
        const double t = config_.nominalTicks
                             ? static_cast<double>(k) * ts
                             : simAnchor + static_cast<double>(now - wallAnchor) * 1e-9 * speed;
        const bool more = tickOnce(t);
        if (!config_.nominalTicks) countLoad(k, k - kBefore, t);
        ++k;
        const std::int64_t after = monotonicNs();
        const std::int64_t nextDeadline =
            wallAnchor + static_cast<std::int64_t>(std::llround((static_cast<double>(k) * ts - simAnchor) / speed * 1e9));
        if (after > nextDeadline) overruns_.fetch_add(1, std::memory_order_acq_rel);
        updateWall(after);
        if (!more) break;
    }
    if (state() == LiveState::Failed) endState = LiveState::Failed;
    if (state() != LiveState::Paused) updateWall(monotonicNs());
    result_ = runner_->finish();
    setState(endState);
    ended_.store(true, std::memory_order_release);
}

}  // namespace ehss::experiment
