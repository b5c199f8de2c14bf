// Modbus loop benchmark against ehss-virtual-rig on loopback (a benchmark, not a test: it
// reports figures and targets and only fails if a loop cannot run).
//
// Three loops, one after the other, in the same run (the first two against the same rig process):
//   minimal  the reference: a bare libmodbus client, clock_nanosleep to absolute 1 ms deadlines,
//            one modbus_write_and_read_registers (FC23) of the same blocks per tick;
//   app      the application's loop: LiveRun (1 kHz, absolute deadlines) ticking an
//            ExperimentRunner on the harmonic experiment through ModbusBackend, with the
//            SafetySupervisor in the tick path - exactly what `ehss-cli run --backend` does;
//   app+twin the app loop with the shadow twin (RunnerConfig::twin.enabled, `run --twin`).
// Each reports wake-up lateness p50/p99/p99.9/max, round-trip time, overruns (a tick ending after
// the next deadline) and skipped ticks. The app loops also report their tick time, measured
// around the backend (LiveRun does not time its ticks): from the start of the lane's read to its
// sample reaching the sinks, and the loop's own compute, that minus the time spent inside the
// backend's read() and write() (write() holds the FC23 transaction; read() returns what it
// fetched): supervisor, reference, controller, twin, sample. The app+twin loop gets a rig of its
// own (when the bench starts the rig), so it starts from rest as the app loop does, without an
// approach. The tick time is mostly the round trip, whose median moves by tens of microseconds
// from run to run (load, the phase against the rig's own 1 kHz loop), so what the twin adds is
// taken from the compute: its mean with the twin minus without, in percent of the app loop's
// median tick (the measured medians are reported beside it). Targets: app p50 and p99
// (lateness and round trip) within 1.5x the minimal loop's, zero safety trips caused by stalls;
// the twin adds less than 20 % to the median tick, with no overrun.
//
// usage: bench_modbus_latency [--duration S] [--rig PATH | --url modbus://HOST:PORT] [--no-rt] [--json]
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <modbus.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <thread>
#include <utility>

#include <nlohmann/json.hpp>

#include "experiment/LiveRun.h"
#include "experiment/Sample.h"
#include "session/BackendFactory.h"
#include "rig/DurationHistogram.h"
#include "rig/ModbusBackend.h"
#include "rig/SafetySupervisor.h"

using namespace ehss;

extern char** environ;

namespace {

std::int64_t nowNs() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleepUntilNs(std::int64_t t) {
    timespec ts{static_cast<time_t>(t / 1'000'000'000), static_cast<long>(t % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

struct LoopFigures {
    rig::DurationHistogram::Stats lateness, roundTrip;
    rig::DurationHistogram::Stats tick, compute;  // the app loops only (see above)
    std::uint64_t ticks = 0, skipped = 0, overruns = 0, failures = 0, trips = 0, held = 0;
    std::string tripText;
    bool fifo = false;  // SCHED_FIFO granted
};

// The rig child: --listen 127.0.0.1:0, the port read from its first stdout line.
struct Rig {
    pid_t pid = -1;
    int port = 0;
    explicit Rig(const std::string& path) {
        int fds[2];
        if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
        posix_spawn_file_actions_addclose(&fa, fds[0]);
        const char* argv[] = {path.c_str(), "--listen", "127.0.0.1:0", nullptr};
        if (posix_spawn(&pid, path.c_str(), &fa, nullptr, const_cast<char**>(argv), environ) != 0) {
            throw std::runtime_error("cannot start " + path);
        }
        posix_spawn_file_actions_destroy(&fa);
        close(fds[1]);
        std::string line;
        char c;
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (std::chrono::steady_clock::now() < until && read(fds[0], &c, 1) == 1 && c != '\n') line += c;
        const auto p = line.find("127.0.0.1:");
        if (p == std::string::npos) throw std::runtime_error("rig did not announce its port: " + line);
        port = std::atoi(line.c_str() + p + 10);
        // Keep draining the rig's stdout so it never blocks on a full pipe.
        std::thread([fd = fds[0]] {
            char buf[512];
            while (read(fd, buf, sizeof buf) > 0) {
            }
            close(fd);
        }).detach();
    }
    ~Rig() {
        if (pid > 0) {
            kill(pid, SIGTERM);
            waitpid(pid, nullptr, 0);
        }
    }
};

// The app loop's tick time: the backend, wrapped, stamps the start of each read (the tick's
// first backend call) and sums the time inside read() and write(); a sink, called when the tick
// hands its sample out, records the tick and the tick without that backend time. One lane, and
// every call on the loop thread, so plain members suffice.
class TickTimer final : public rig::Backend, public experiment::SampleSink {
public:
    explicit TickTimer(std::unique_ptr<rig::Backend> inner) : inner_(std::move(inner)) {}
    std::string name() const override { return inner_->name(); }
    bool isSimulated() const override { return inner_->isSimulated(); }
    rig::BackendState state() const override { return inner_->state(); }
    void activate() override { inner_->activate(); }
    void deactivate() override { inner_->deactivate(); }
    rig::IoStatus read(double t_s, model::Measurement& out) noexcept override {
        tickStart_ns_ = nowNs();
        const rig::IoStatus st = inner_->read(t_s, out);
        io_ns_ = nowNs() - tickStart_ns_;
        return st;
    }
    rig::IoStatus write(const model::ActuatorCommands& cmd) noexcept override {
        const std::int64_t t0 = nowNs();
        const rig::IoStatus st = inner_->write(cmd);
        io_ns_ += nowNs() - t0;
        return st;
    }
    const char* lastError() const noexcept override { return inner_->lastError(); }
    void setParameters(const model::ParameterSet& p) noexcept override { inner_->setParameters(p); }
    bool linkStats(rig::LinkStats& out) const noexcept override { return inner_->linkStats(out); }

    void onSample(const experiment::Sample&) noexcept override {
        const std::int64_t tick = nowNs() - tickStart_ns_;
        tick_.record(tick);
        compute_.record(tick - io_ns_);
    }
    const rig::DurationHistogram& tick() const { return tick_; }
    const rig::DurationHistogram& compute() const { return compute_; }

private:
    std::unique_ptr<rig::Backend> inner_;
    std::int64_t tickStart_ns_ = 0, io_ns_ = 0;
    rig::DurationHistogram tick_, compute_;
};

LoopFigures runAppLoop(const std::string& url, double duration_s, bool rt, bool twin) {
    experiment::RunnerConfig cfg;
    cfg.twin.enabled = twin;
    cfg.experiment = experiment::makeBuiltinExperiment("harmonic");
    cfg.experiment.duration_s = duration_s;
    cfg.supplies = {model::SupplyKind::LoadSensing};
    session::BackendRequest bo;
    bo.url = session::BackendUrl::parse(url);
    bo.supplies = cfg.supplies;
    bo.params = cfg.experiment.applyTo(cfg.params);
    auto backends = session::makeBackends(bo);
    auto* modbus = dynamic_cast<rig::ModbusBackend*>(backends.front().get());
    auto timed = std::make_unique<TickTimer>(std::move(backends.front()));
    TickTimer* timer = timed.get();
    backends.front() = std::move(timed);
    rig::SafetySupervisor supervisor(session::safetyLimitsFor(bo));
    auto runner = std::make_unique<experiment::ExperimentRunner>(cfg, std::move(backends));
    runner->setTickGuard(&supervisor);
    runner->addSink(timer);
    experiment::LiveRunConfig lc;
    lc.realtimePriority = rt;
    lc.lockMemory = rt;
    experiment::LiveRun live(std::move(runner), lc);
    live.start();
    while (!live.waitEnded(0.05)) {
        experiment::Sample s;
        while (live.samples().pop(s)) {
        }
    }
    live.join();
    const auto st = live.status();
    const auto ms = modbus->stats();
    LoopFigures f;
    f.lateness = {st.lateness.count, st.lateness.p50_s, st.lateness.p99_s, st.lateness.p999_s, st.lateness.max_s, 0.0};
    f.roundTrip = ms.roundTrip;
    f.tick = timer->tick().stats();
    f.compute = timer->compute().stats();
    f.ticks = st.ticksDone;
    f.skipped = st.ticksSkipped;
    f.overruns = st.overruns;
    f.failures = ms.failures;
    f.trips = supervisor.tripCount();
    f.held = supervisor.heldTicks();
    if (supervisor.tripped()) f.tripText = supervisor.tripInfo().describe();
    f.fifo = st.fifoGranted;
    return f;
}

LoopFigures runMinimalLoop(int port, double duration_s, bool rt) {
    LoopFigures f;
    std::thread th([&] {
        if (rt) {
            sched_param sp{};
            sp.sched_priority = 80;
            f.fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
        }
        modbus_t* ctx = modbus_new_tcp("127.0.0.1", port);
        modbus_set_response_timeout(ctx, 0, 20000);
        if (modbus_connect(ctx) == -1) {
            std::fprintf(stderr, "minimal loop: connect failed: %s\n", modbus_strerror(errno));
            modbus_free(ctx);
            return;
        }
        rig::DurationHistogram late, rtt;
        std::uint16_t out[3] = {0, 0, 0}, in[6];
        const std::int64_t period = 1'000'000;
        const auto total = static_cast<std::uint64_t>(duration_s * 1000.0);
        const std::int64_t anchor = nowNs() + period;
        for (std::uint64_t k = 0; k < total;) {
            const std::int64_t deadline = anchor + static_cast<std::int64_t>(k) * period;
            sleepUntilNs(deadline);
            const std::int64_t t0 = nowNs();
            late.record(t0 - deadline);
            const std::uint64_t behind = t0 > deadline ? static_cast<std::uint64_t>((t0 - deadline) / period) : 0;
            if (behind > 0) {  // no burst catch-up: skip what has passed
                f.skipped += std::min(behind, total - k);
                k += behind;
                if (k >= total) break;
            }
            out[2] = static_cast<std::uint16_t>(out[2] + 1);  // heartbeat
            if (modbus_write_and_read_registers(ctx, 16, 3, out, 0, 6, in) == 6) {
                rtt.record(nowNs() - t0);
            } else {
                ++f.failures;
                modbus_flush(ctx);
            }
            ++k;
            ++f.ticks;
            if (nowNs() > anchor + static_cast<std::int64_t>(k) * period) ++f.overruns;
        }
        modbus_close(ctx);
        modbus_free(ctx);
        f.lateness = late.stats();
        f.roundTrip = rtt.stats();
    });
    th.join();
    return f;
}

nlohmann::json toJson(const LoopFigures& f) {
    auto h = [](const rig::DurationHistogram::Stats& s) {
        return nlohmann::json{{"p50_s", s.p50_s}, {"p99_s", s.p99_s}, {"p999_s", s.p999_s}, {"max_s", s.max_s}};
    };
    auto hm = [&](const rig::DurationHistogram::Stats& s) {
        nlohmann::json j = h(s);
        j["mean_s"] = s.mean_s;
        return j;
    };
    nlohmann::json j{{"lateness", h(f.lateness)}, {"round_trip", h(f.roundTrip)}, {"ticks", f.ticks},
            {"skipped", f.skipped},      {"overruns", f.overruns},        {"failed_transactions", f.failures},
            {"safety_trips", f.trips},   {"held_ticks", f.held},          {"trip", f.tripText},
            {"sched_fifo", f.fifo}};
    if (f.tick.count > 0) {
        j["tick_time"] = hm(f.tick);
        j["tick_compute"] = hm(f.compute);
    }
    return j;
}

void printRow(const char* name, const LoopFigures& f) {
    std::printf("%-8s %8.3f %8.3f %8.3f %8.3f | %8.3f %8.3f %8.3f %8.3f | %7llu %7llu %6llu %6llu %5llu\n", name,
                f.lateness.p50_s * 1e3, f.lateness.p99_s * 1e3, f.lateness.p999_s * 1e3, f.lateness.max_s * 1e3,
                f.roundTrip.p50_s * 1e3, f.roundTrip.p99_s * 1e3, f.roundTrip.p999_s * 1e3, f.roundTrip.max_s * 1e3,
                static_cast<unsigned long long>(f.ticks), static_cast<unsigned long long>(f.skipped),
                static_cast<unsigned long long>(f.overruns), static_cast<unsigned long long>(f.failures),
                static_cast<unsigned long long>(f.trips));
}

}  // namespace

int main(int argc, char** argv) {
    double duration = 60.0;
    std::string rigPath = EHSS_BINARY_DIR "/app/virtual-rig/ehss-virtual-rig";
    std::string url;
    bool rt = true, json = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--duration" && i + 1 < argc) {
            duration = std::atof(argv[++i]);
            if (!(duration >= 0.5 && duration <= 3600)) {
                std::fprintf(stderr, "--duration = %s s is out of range; allowed [0.5, 3600] s\n", argv[i]);
                return 2;
            }
        } else if (a == "--rig" && i + 1 < argc) {
            rigPath = argv[++i];
        } else if (a == "--url" && i + 1 < argc) {
            url = argv[++i];
        } else if (a == "--no-rt") {
            rt = false;
        } else if (a == "--json") {
            json = true;
        } else {
            std::fprintf(stderr,
                         "usage: bench_modbus_latency [--duration S (default 60)] [--rig PATH | --url "
                         "modbus://HOST:PORT] [--no-rt] [--json]\n");
            return a == "--help" ? 0 : 2;
        }
    }
    try {
        std::unique_ptr<Rig> rig;
        int port = 0;
        if (url.empty()) {
            rig = std::make_unique<Rig>(rigPath);
            port = rig->port;
            url = "modbus://127.0.0.1:" + std::to_string(port);
        } else {
            port = session::BackendUrl::parse(url).port;
        }
        std::fprintf(stderr, "bench: %s, %.1f s per loop, real-time %s\n", url.c_str(), duration, rt ? "requested" : "off");
        const LoopFigures minimal = runMinimalLoop(port, duration, rt);
        const LoopFigures app = runAppLoop(url, duration, rt, false);
        std::string twinUrl = url;
        if (rig) {  // a fresh rig: at rest, as the app loop found its own
            rig.reset();
            rig = std::make_unique<Rig>(rigPath);
            twinUrl = "modbus://127.0.0.1:" + std::to_string(rig->port);
        }
        const LoopFigures twin = runAppLoop(twinUrl, duration, rt, true);
        const auto ratio = [](double a, double b) { return b > 0 ? a / b : std::nan(""); };
        const double rLate50 = ratio(app.lateness.p50_s, minimal.lateness.p50_s);
        const double rLate99 = ratio(app.lateness.p99_s, minimal.lateness.p99_s);
        const double rRtt50 = ratio(app.roundTrip.p50_s, minimal.roundTrip.p50_s);
        const double rRtt99 = ratio(app.roundTrip.p99_s, minimal.roundTrip.p99_s);
        const bool met = rLate50 <= 1.5 && rLate99 <= 1.5 && rRtt50 <= 1.5 && rRtt99 <= 1.5 && app.trips == 0;
        // What the twin adds: its compute per tick (means: the p50 bins are 1 us wide), in
        // percent of the app loop's median tick; and the measured medians, for comparison.
        const auto change = [&](double withTwin, double without) { return 100.0 * (ratio(withTwin, without) - 1.0); };
        const double addedCompute_s = twin.compute.mean_s - app.compute.mean_s;
        const double addedOfTick = 100.0 * ratio(addedCompute_s, app.tick.p50_s);
        const double tickChange50 = change(twin.tick.p50_s, app.tick.p50_s);
        const double computeChangeMean = change(twin.compute.mean_s, app.compute.mean_s);
        const bool twinMet = addedOfTick < 20.0 && twin.overruns == 0;
        if (json) {
            nlohmann::json j{{"url", url}, {"duration_s", duration}, {"app", toJson(app)}, {"minimal", toJson(minimal)},
                             {"app_twin", toJson(twin)},
                             {"twin_added", {{"compute_mean_s", addedCompute_s},
                                             {"percent_of_app_median_tick", addedOfTick},
                                             {"median_tick_change_percent", tickChange50},
                                             {"mean_compute_change_percent", computeChangeMean}}},
                             {"twin_target_met", twinMet},
                             {"ratio_app_to_minimal", {{"lateness_p50", rLate50}, {"lateness_p99", rLate99},
                                                       {"round_trip_p50", rRtt50}, {"round_trip_p99", rRtt99}}},
                             {"targets_met", met}};
            std::printf("%s\n", j.dump(2).c_str());
        } else {
            std::printf("1 kHz Modbus loop against %s, %.1f s each\n", url.c_str(), duration);
            std::printf("%-8s %35s | %35s | %7s %7s %6s %6s %5s\n", "", "wake-up lateness ms p50/p99/p99.9/max",
                        "round trip ms p50/p99/p99.9/max", "ticks", "skipped", "overrun", "failed", "trips");
            printRow("minimal", minimal);
            printRow("app", app);
            printRow("app+twin", twin);
            std::printf("app / minimal: lateness p50 %.2fx p99 %.2fx, round trip p50 %.2fx p99 %.2fx (target <= 1.5x)\n",
                        rLate50, rLate99, rRtt50, rRtt99);
            std::printf("safety trips in the app loop: %llu (held-over failed transactions: %llu)%s%s\n",
                        static_cast<unsigned long long>(app.trips), static_cast<unsigned long long>(app.held),
                        app.tripText.empty() ? "" : " - ", app.tripText.c_str());
            std::printf("SCHED_FIFO: minimal %s, app %s\n", minimal.fifo ? "granted" : "not granted",
                        app.fifo ? "granted" : "not granted");
            std::printf("targets %s\n", met ? "met" : "NOT met");
            std::printf("%-8s %31s | %31s\n", "", "tick time us p50/p99/max/mean", "compute us p50/p99/max/mean");
            for (const auto& [name, f] : {std::pair<const char*, const LoopFigures&>{"app", app}, {"app+twin", twin}}) {
                std::printf("%-8s %7.1f %7.1f %7.1f %7.1f | %7.1f %7.1f %7.1f %7.1f\n", name, f.tick.p50_s * 1e6,
                            f.tick.p99_s * 1e6, f.tick.max_s * 1e6, f.tick.mean_s * 1e6, f.compute.p50_s * 1e6,
                            f.compute.p99_s * 1e6, f.compute.max_s * 1e6, f.compute.mean_s * 1e6);
            }
            std::printf("twin adds %.2f us of compute per tick (mean %.2f -> %.2f us, %+.0f %%) = %.1f %% of the app's "
                        "median tick of %.1f us (measured median ticks %.1f -> %.1f us, %+.1f %%: the round trip's spread)\n",
                        addedCompute_s * 1e6, app.compute.mean_s * 1e6, twin.compute.mean_s * 1e6, computeChangeMean,
                        addedOfTick, app.tick.p50_s * 1e6, app.tick.p50_s * 1e6, twin.tick.p50_s * 1e6, tickChange50);
            std::printf("overruns: app %llu, app+twin %llu; twin target (< 20 %% added to the median tick, no overrun) %s\n",
                        static_cast<unsigned long long>(app.overruns), static_cast<unsigned long long>(twin.overruns),
                        twinMet ? "met" : "NOT met");
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_modbus_latency: %s\n", e.what());
        return 1;
    }
}
