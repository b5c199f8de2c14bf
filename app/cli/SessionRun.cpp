#include "SessionRun.h"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "experiment/RunReport.h"

namespace ehss::cli {

namespace {

std::atomic<bool> gInterrupted{false};
void onInterrupt(int) { gInterrupted.store(true); }

// SIGINT / SIGTERM stop a rig's run cleanly (safe output, report) while installed.
class InterruptScope {
public:
    InterruptScope() {
        gInterrupted.store(false);
        oldInt_ = std::signal(SIGINT, onInterrupt);
        oldTerm_ = std::signal(SIGTERM, onInterrupt);
    }
    ~InterruptScope() {
        std::signal(SIGINT, oldInt_);
        std::signal(SIGTERM, oldTerm_);
    }
    InterruptScope(const InterruptScope&) = delete;
    InterruptScope& operator=(const InterruptScope&) = delete;

private:
    void (*oldInt_)(int) = nullptr;
    void (*oldTerm_)(int) = nullptr;
};

void printHardwareTable(const session::Session& s) {
    const nlohmann::json hw = s.resultJson()["hardware"];
    const auto u64 = [](const nlohmann::json& v) { return static_cast<unsigned long long>(v.get<std::uint64_t>()); };
    std::printf("hardware %s: %llu ticks, %llu skipped, %llu overruns, lateness p99 %.3f ms max %.3f ms\n",
                s.url().text.c_str(), u64(hw["ticks_done"]), u64(hw["ticks_skipped"]), u64(hw["overruns"]),
                hw["lateness_s"]["p99"].get<double>() * 1e3, hw["lateness_s"]["max"].get<double>() * 1e3);
    if (hw.contains("modbus")) {
        const auto& m = hw["modbus"];
        std::printf("modbus: %llu transactions, %llu failed, %llu late samples re-read, round trip p50 %.3f ms "
                    "p99 %.3f ms max %.3f ms\n",
                    u64(m["transactions"]), u64(m["failures"]), u64(m["sample_rereads"]),
                    m["round_trip_s"]["p50"].get<double>() * 1e3, m["round_trip_s"]["p99"].get<double>() * 1e3,
                    m["round_trip_s"]["max"].get<double>() * 1e3);
    }
    const auto& safety = hw["safety"];
    std::printf("safety: %s\n", safety["tripped"].get<bool>() ? safety["detail"].get<std::string>().c_str() : "no trip");
    if (hw.contains("recording") && s.recordError().empty()) {
        std::printf("recorded %llu rows to %s (%llu samples dropped by the loop's ring)\n",
                    static_cast<unsigned long long>(s.recordedRows()), s.request().recordPath.c_str(),
                    u64(hw["recording"]["samples_dropped_by_loop_ring"]));
    }
}

}  // namespace

int runSession(const session::RunRequest& request, bool json) {
    session::Session s(request);  // bad input throws here (exit 2), before any rig I/O
    if (s.hardware()) {
        // The run state machine's events as they happen (stderr: stdout stays the report):
        // wall time, the experiment clock, what happened.
        s.machine().setListener([](const session::RunStateEvent& e) {
            std::fprintf(stderr, "ehss-cli: %s  %s  %s: %s\n", e.wallTime.substr(11).c_str(),
                         session::formatRunClock(e.clock).c_str(), e.kind.c_str(), e.text.c_str());
        });
    }
    {
        InterruptScope scope;
        try {
            s.runToEnd(&gInterrupted);
        } catch (const std::exception& e) {
            if (!s.hardware()) throw;
            if (json) std::cout << s.activationFailedJson(e.what()).dump(2) << '\n';  // exactly one object
            std::fprintf(stderr, "ehss-cli: run failed: activation failed: %s\n", e.what());
            return 1;
        }
    }
    const experiment::RunResult& res = s.result();
    if (json) {
        std::cout << s.resultJson().dump(2) << '\n';
    } else {
        std::fputs(experiment::formatTable(res, &s.request().runner.experiment).c_str(), stdout);
        if (s.hardware()) printHardwareTable(s);
    }
    // A failed recording (full disk, I/O error) fails the run: exit 1, the report still printed.
    if (!s.recordError().empty()) {
        std::fprintf(stderr, "ehss-cli: recording %s failed: %s\n", request.recordPath.c_str(),
                     s.recordError().c_str());
        return 1;
    }
    if (!res.ok) {
        std::fprintf(stderr, "ehss-cli: run failed: %s\n", res.error.c_str());
        return 1;
    }
    return 0;
}

}  // namespace ehss::cli
