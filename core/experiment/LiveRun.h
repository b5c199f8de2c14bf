#pragma once
// A paced live run: one loop thread owns an ExperimentRunner and ticks it against the wall
// clock (ros2_control's control-node loop). Backend-agnostic: the simulated plant at any
// speed, or a hardware backend at 1x, through the same code.
//
// Pacing. Tick k is due at the ABSOLUTE wall time  wall_anchor + (k Ts - sim_anchor) / speed,
// slept to with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), so sleep errors never
// accumulate. The tick is handed the true elapsed simulated time at wake-up,
// sim_anchor + (now - wall_anchor) speed, not the nominal k Ts. A late wake-up never bursts:
// every deadline already passed by more than a period is skipped and counted, so
//     ticksDone + ticksSkipped == totalTicks   when the run ends on its own
// (totalTicks includes the approach and any hardware hold). Skipped ticks are also counted in a
// sliding window (safety.overload_window, in ten buckets) that is reported to the runner's tick
// guard ten times per window: a loop or a rig that cannot keep the period trips as an overload.
// With LiveRunConfig::nominalTicks (simulated backends) nothing is skipped: ticks run at k Ts
// and a late wake-up re-anchors the clock instead (the simulation slips behind the wall).
// The anchors are reset on resume and on a speed change (the simulated clock continues where
// it stopped). speed == kAsFastAsPossible ticks back-to-back at the nominal times k Ts; with
// backpressure on it waits (sleeping, never spinning a lock) while the sample ring is nearly
// full, so a slow consumer loses nothing.
//
// Measurements (lock-free, readable from any thread via status()): wake-up lateness in a
// fixed histogram (p50/p99/p99.9/max, no allocation), overruns (a tick that ends after the
// next deadline), skipped ticks, samples pushed and dropped by the ring.
//
// Real-time requests (optional): SCHED_FIFO for the loop thread and mlockall(MCL_CURRENT |
// MCL_FUTURE) for the process; status() reports whether the OS granted them (usually not
// without CAP_SYS_NICE / CAP_IPC_LOCK or rtprio/memlock limits) and the errno otherwise.
//
// Thread contract: construct, start(), pause(), resume(), step(), stop(), setSpeed(), join()
// from one controlling thread (the GUI); status() and the ring consumers from any one
// consumer thread; runner().submitParameters() from anywhere (it is thread-safe). Other
// runner methods only before start() or after the loop has ended (isEnded()).
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include "experiment/ExperimentRunner.h"
#include "experiment/SampleRing.h"
#include "rig/DurationHistogram.h"

namespace ehss::experiment {

inline constexpr double kAsFastAsPossible = 0.0;
inline constexpr double kMinLiveSpeed = 0.1;
inline constexpr double kMaxLiveSpeed = 10.0;

struct LiveRunConfig {
    // Simulated seconds per wall second, in [kMinLiveSpeed, kMaxLiveSpeed], or
    // kAsFastAsPossible. Hardware runs use 1.
    double speed = 1.0;
    bool realtimePriority = false;  // request SCHED_FIFO for the loop thread
    int fifoPriority = 80;          // 1..99
    bool lockMemory = false;        // request mlockall(MCL_CURRENT | MCL_FUTURE)
    std::size_t ringCapacity = 1u << 16;  // samples (all lanes)
    std::size_t eventCapacity = 1024;     // parameter-applied events
    bool backpressure = true;       // as-fast-as-possible only: wait for ring space
    // Simulated backends keep their own clock: every tick runs at its nominal time k Ts and a
    // late wake-up makes the simulated clock slip behind the wall clock (re-anchored, counted
    // in clockSlips) instead of skipping ticks, so a paced simulated run is tick for tick the
    // batch run. Hardware runs (false) skip missed ticks and hand the tick the true time.
    bool nominalTicks = false;
    // Hardware: pause keeps the loop running and the runner holds the reference frozen
    // (RunPhase::Hold), so the rig gets fresh commands and heartbeats and never sits on the
    // last valve command until its watchdog fires (ros2_control #1756). step() is ignored then.
    bool holdWhilePaused = false;
};

enum class LiveState : int { Idle = 0, Running, Paused, Finished, Stopped, Failed };
const char* liveStateName(LiveState state);
inline bool isTerminal(LiveState s) {
    return s == LiveState::Finished || s == LiveState::Stopped || s == LiveState::Failed;
}

struct LiveStatus {
    LiveState state = LiveState::Idle;
    double speed = 1.0;                  // kAsFastAsPossible = 0
    double simTime_s = 0.0;              // time handed to the last tick
    double duration_s = 0.0;             // experiment duration
    double wallRunning_s = 0.0;          // wall time spent running (pauses excluded)
    double realTimeFactor = 0.0;         // simulated / wall while running
    std::uint64_t ticksExpected = 0;     // runner.totalTicks()
    std::uint64_t ticksDone = 0;
    std::uint64_t ticksSkipped = 0;      // deadlines missed by more than a period
    std::uint64_t overruns = 0;          // ticks that ended after the next deadline
    std::uint64_t clockSlips = 0;        // nominalTicks: re-anchors after a late wake-up
    rig::DurationHistogram::Stats lateness;  // wake-up lateness (paced mode only)
    RunPhase phase = RunPhase::Experiment;
    double experimentTime_s = 0.0;       // the experiment clock (negative during the approach)
    double approach_s = 0.0;             // the approach planned at start (0: none)
    std::uint64_t samplesPushed = 0;
    std::uint64_t samplesDropped = 0;    // ring full
    std::uint64_t eventsDropped = 0;
    bool realtimeApplied = false;        // the loop thread has made its requests (below)
    bool fifoRequested = false, fifoGranted = false;
    bool mlockRequested = false, mlockGranted = false;
    int fifoErrno = 0, mlockErrno = 0;
};

class LiveRun {
public:
    // Takes the runner before its start(); attaches its own ring sink (add other sinks, e.g.
    // a recorder, to the runner before handing it over). Throws std::invalid_argument on a
    // bad speed or capacity.
    LiveRun(std::unique_ptr<ExperimentRunner> runner, const LiveRunConfig& config);
    ~LiveRun();  // stop() and join()
    LiveRun(const LiveRun&) = delete;
    LiveRun& operator=(const LiveRun&) = delete;

    // runner.start() on the calling thread (backend activation may throw), then the loop.
    void start();
    void pause();
    void resume();
    // Paused (or a pause requested): one tick at the next nominal time, no pacing; n calls
    // run exactly n ticks. Running: the same as pause() (the loop stops at the next tick
    // boundary, no tick is queued). resume() drops steps not yet run. Ignored with
    // holdWhilePaused (hardware).
    void step();
    // Ends the loop at the next iteration (within one period); the result is the partial run.
    void stop();
    // Throws std::invalid_argument naming the value and the allowed range.
    void setSpeed(double speed);
    // Pause by itself before the first tick whose nominal time k Ts is >= t_s (a breakpoint;
    // infinity clears it). Exact in every mode, so "run 6 simulated seconds" is 6 s.
    void pauseAt(double t_s) { pauseAt_s_.store(t_s, std::memory_order_release); }
    void join();
    // Waits up to timeout_s for the loop to end; true if it has.
    bool waitEnded(double timeout_s);

    bool isEnded() const { return ended_.load(std::memory_order_acquire); }
    LiveStatus status() const;
    LiveState state() const { return static_cast<LiveState>(state_.load(std::memory_order_acquire)); }

    SampleRing& samples() { return samples_; }
    ParameterEventRing& parameterEvents() { return events_; }
    ExperimentRunner& runner() { return *runner_; }
    const ExperimentRunner& runner() const { return *runner_; }
    // Valid once isEnded(): runner.finish() as called on the loop thread.
    const RunResult& result() const { return result_; }

    static void validateSpeed(double speed);

private:
    void loop();
    void applyRealtimeRequests();
    void setState(LiveState s) { state_.store(static_cast<int>(s), std::memory_order_release); }
    bool tickOnce(double t_s);  // false when the run must end

    LiveRunConfig config_;
    std::unique_ptr<ExperimentRunner> runner_;
    SampleRing samples_;
    ParameterEventRing events_;
    RingSink sink_;
    std::thread thread_;

    std::mutex controlMutex_;  // only for the paused wait, never taken while ticking
    std::condition_variable controlCv_;
    std::atomic<bool> pauseRequested_{false};
    std::atomic<bool> stopRequested_{false};
    std::atomic<std::uint32_t> stepRequests_{0};
    std::atomic<double> speed_{1.0};
    std::atomic<double> pauseAt_s_{std::numeric_limits<double>::infinity()};
    std::atomic<std::uint32_t> speedVersion_{0};

    std::atomic<int> state_{static_cast<int>(LiveState::Idle)};
    std::atomic<bool> ended_{false};
    std::atomic<double> simTime_s_{0.0};
    std::atomic<double> wallRunning_s_{0.0};
    std::atomic<std::uint64_t> ticksDone_{0};
    std::atomic<std::uint64_t> ticksSkipped_{0};
    std::atomic<std::uint64_t> overruns_{0};
    std::atomic<std::uint64_t> clockSlips_{0};
    // Overload window (loop thread only): scheduled and skipped ticks per bucket.
    static constexpr int kLoadBuckets = 10;
    std::array<std::uint64_t, kLoadBuckets> bucketScheduled_{}, bucketSkipped_{};
    std::uint64_t bucketTicks_ = 100;
    void countLoad(std::uint64_t k, std::uint64_t skipped, double t_s) noexcept;
    rig::DurationHistogram lateness_;
    std::atomic<bool> fifoGranted_{false}, mlockGranted_{false}, realtimeApplied_{false};
    std::atomic<int> fifoErrno_{0}, mlockErrno_{0};
    RunResult result_;
};

}  // namespace ehss::experiment
