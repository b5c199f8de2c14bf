#include "HardwareRun.h"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "CliArgs.h"
#include "experiment/LiveRun.h"
#include "experiment/RunReport.h"
#include "io/Recorder.h"
#include "rig/BackendFactory.h"
#include "rig/ModbusBackend.h"
#include "rig/SafetySupervisor.h"

namespace ehss::cli {

namespace {

std::atomic<bool> gInterrupted{false};
void onInterrupt(int) { gInterrupted.store(true); }


// The supplies a hardware run did not drive get the same keys as in a simulated run, with
// paper-style energies from the driven lane's ps trace (MODEL.md section 2) and no tracking
// figures (null): E_fixed = p_fix Q_fix T, E_vspc = Q_fix integral(ps dt).
void addPaperStyleSupplies(nlohmann::json& j, const experiment::RunResult& r) {
    const double ef = r.paperFixed_J;
    for (const auto kind : {model::SupplyKind::Fixed, model::SupplyKind::Vspc, model::SupplyKind::LoadSensing}) {
        const char* name = model::supplyName(kind);
        if (j["supplies"].contains(name)) continue;
        if (kind == model::SupplyKind::LoadSensing) continue;  // needs its own pump: not derivable
        nlohmann::json s;
        s["backend"] = "paper-style from the driven lane's ps trace";
        s["energy_J"] = kind == model::SupplyKind::Fixed ? r.paperFixed_J : r.paperVspc_J;
        s["energy_exact"] = false;
        s["paper_style"] = true;
        for (const char* k : {"max_abs_error_m", "mean_abs_error_m", "rms_error_m", "max_pressure_margin_Pa",
                              "peak_pump_flow_m3_per_s", "valve_saturation_fraction"}) {
            s[k] = nullptr;
        }
        s["solver"] = {{"steps", 0}, {"rhs_evals", 0}, {"jac_evals", 0}};
        j["supplies"][name] = s;
    }
    if (ef > 0.0) {
        j["saving_vs_fixed"]["vspc"] = 1.0 - r.paperVspc_J / ef;
        if (const auto* ls = r.lane(model::SupplyKind::LoadSensing)) {
            j["saving_vs_fixed"]["load_sensing"] = 1.0 - ls->energy_J / ef;
            if (r.paperVspc_J > 0.0) j["saving_load_sensing_vs_vspc"] = 1.0 - ls->energy_J / r.paperVspc_J;
        }
    }
}

}  // namespace

int runHardware(experiment::RunnerConfig cfg, const HardwareRunOptions& hw, bool json) {
    if (cfg.supplies.size() != 1) {
        if (hw.supplyGiven) {
            throw UsageError("run: a hardware run drives one supply; give --supply fixed|vspc|load_sensing");
        }
        cfg.supplies = {model::SupplyKind::LoadSensing};
    }
    rig::BackendOptions bo;
    bo.supplies = cfg.supplies;
    bo.params = cfg.experiment.applyTo(cfg.params);
    bo.registerMapFile = hw.registerMapFile;
    bo.replyTimeout_s = hw.replyTimeout_s;
    bo.unitId = hw.unitId;
    auto backends = rig::makeBackends(hw.url, bo);
    const rig::SafetyLimits limits = rig::safetyLimitsFor(hw.url, bo);
    auto* modbus = dynamic_cast<rig::ModbusBackend*>(backends.front().get());
    rig::SafetySupervisor supervisor(limits);
    auto runner = std::make_unique<experiment::ExperimentRunner>(cfg, std::move(backends));
    runner->setTickGuard(&supervisor);
    experiment::LiveRunConfig lc;
    lc.speed = 1.0;
    lc.realtimePriority = hw.realtime;
    lc.lockMemory = hw.realtime;
    // The recorder is fed from this thread, from the live run's sample ring (the 1 kHz loop
    // never touches the file); opened before the rig is enabled, so a bad path costs nothing.
    std::unique_ptr<io::Recorder> recorder;
    if (!hw.recordPath.empty()) {
        io::RecordingInfo info;
        info.experiment = cfg.experiment.id;
        info.controller = control::controllerName(cfg.controller);
        info.profile = "hardware " + hw.url;
        info.sampleTime_s = bo.params.get("control.sample_time");
        info.supplies = cfg.supplies;
        info.params = bo.params;
        recorder = std::make_unique<io::Recorder>(hw.recordPath, info);
    }
    experiment::LiveRun live(std::move(runner), lc);
    gInterrupted.store(false);
    auto oldInt = std::signal(SIGINT, onInterrupt);
    auto oldTerm = std::signal(SIGTERM, onInterrupt);
    try {
        live.start();  // connects and activates; throws with host, port and cause
    } catch (const std::exception& e) {
        std::signal(SIGINT, oldInt);
        std::signal(SIGTERM, oldTerm);
        if (json) {  // --json promises exactly one object, also when the rig never started
            nlohmann::json j;
            j["ok"] = false;
            j["error"] = std::string("activation failed: ") + e.what();
            j["experiment"] = cfg.experiment.id;
            j["backend"] = hw.url;
            j["hardware"] = {{"url", hw.url}, {"activated", false}};
            std::cout << j.dump(2) << '\n';
        }
        std::fprintf(stderr, "ehss-cli: run failed: activation failed: %s\n", e.what());
        return 1;
    }
    bool interrupted = false;
    while (!live.waitEnded(0.02)) {
        if (supervisor.tripped() || gInterrupted.load()) {
            interrupted = interrupted || gInterrupted.load();
            live.stop();
        }
        // Drain the ring into the recording (or nowhere): nobody else consumes it.
        experiment::Sample s;
        while (live.samples().pop(s)) {
            if (recorder) recorder->onSample(s);
        }
    }
    live.join();
    {
        experiment::Sample s;  // what the loop pushed after the last drain
        while (live.samples().pop(s)) {
            if (recorder) recorder->onSample(s);
        }
    }
    const std::string recordError = recorder ? recorder->closeReportingError() : std::string();
    std::signal(SIGINT, oldInt);
    std::signal(SIGTERM, oldTerm);
    experiment::RunResult res = live.result();
    const experiment::LiveStatus st = live.status();
    res.wallTime_s = st.wallRunning_s;
    const rig::TripInfo trip = supervisor.tripInfo();
    if (supervisor.tripped()) {
        res.ok = false;
        res.error = "safety trip: " + trip.describe();
    } else if (interrupted) {
        res.ok = false;
        res.error = "interrupted by the operator";
    }
    nlohmann::json hwj;
    hwj["url"] = hw.url;
    hwj["supply"] = model::supplyName(cfg.supplies.front());
    hwj["approach_s"] = st.approach_s;  // the move to x_d(0) before the experiment clock started
    hwj["ticks_done"] = st.ticksDone;
    hwj["ticks_skipped"] = st.ticksSkipped;
    hwj["overruns"] = st.overruns;
    hwj["lateness_s"] = {{"p50", st.lateness.p50_s}, {"p99", st.lateness.p99_s},
                         {"p999", st.lateness.p999_s}, {"max", st.lateness.max_s}};
    hwj["realtime"] = {{"fifo_granted", st.fifoGranted}, {"mlock_granted", st.mlockGranted}};
    hwj["safety"] = {{"tripped", supervisor.tripped()},
                     {"cause", rig::tripCauseName(trip.cause)},
                     {"detail", trip.describe()},
                     {"trips", supervisor.tripCount()},
                     {"held_ticks", supervisor.heldTicks()},
                     {"max_consecutive_failures", supervisor.maxConsecutiveFailures()}};
    if (recorder) {
        hwj["recording"] = {{"path", hw.recordPath},
                            {"rows", recorder->rowsWritten()},
                            {"samples_dropped_by_loop_ring", st.samplesDropped},
                            {"error", recordError.empty() ? nlohmann::json(nullptr) : nlohmann::json(recordError)}};
    }
    if (modbus) {
        const rig::ModbusStats ms = modbus->stats();
        hwj["modbus"] = {{"transactions", ms.transactions}, {"failures", ms.failures},
                         {"timeouts", ms.timeouts},         {"comm_errors", ms.commErrors},
                         {"bad_replies", ms.badReplies},    {"stale_replies", ms.staleReplies},
                         {"sample_rereads", ms.sampleRereads},
                         {"reconnects", ms.reconnects},     {"device_faults", ms.deviceFaults},
                         {"round_trip_s", {{"p50", ms.roundTrip.p50_s}, {"p99", ms.roundTrip.p99_s},
                                           {"p999", ms.roundTrip.p999_s}, {"max", ms.roundTrip.max_s},
                                           {"mean", ms.roundTrip.mean_s}}}};
    }
    if (json) {
        auto j = experiment::toJson(res, &cfg.experiment);
        addPaperStyleSupplies(j, res);
        j["integrator"] = nullptr;
        j["profile"] = "hardware";  // the plant is the rig's own, not a simulated profile
        j["backend"] = hw.url;
        j["hardware"] = hwj;
        std::cout << j.dump(2) << '\n';
    } else {
        std::fputs(experiment::formatTable(res, &cfg.experiment).c_str(), stdout);
        std::printf("hardware %s: %llu ticks, %llu skipped, %llu overruns, lateness p99 %.3f ms max %.3f ms\n",
                    hw.url.c_str(), static_cast<unsigned long long>(st.ticksDone),
                    static_cast<unsigned long long>(st.ticksSkipped), static_cast<unsigned long long>(st.overruns),
                    st.lateness.p99_s * 1e3, st.lateness.max_s * 1e3);
        if (modbus) {
            const auto ms = modbus->stats();
            std::printf("modbus: %llu transactions, %llu failed, %llu late samples re-read, round trip p50 %.3f ms "
                        "p99 %.3f ms max %.3f ms\n",
                        static_cast<unsigned long long>(ms.transactions),
                        static_cast<unsigned long long>(ms.failures),
                        static_cast<unsigned long long>(ms.sampleRereads), ms.roundTrip.p50_s * 1e3,
                        ms.roundTrip.p99_s * 1e3, ms.roundTrip.max_s * 1e3);
        }
        std::printf("safety: %s\n", supervisor.tripped() ? trip.describe().c_str() : "no trip");
        if (recorder && recordError.empty()) {
            std::printf("recorded %llu rows to %s (%llu samples dropped by the loop's ring)\n",
                        static_cast<unsigned long long>(recorder->rowsWritten()), hw.recordPath.c_str(),
                        static_cast<unsigned long long>(st.samplesDropped));
        }
    }
    if (!recordError.empty()) {
        std::fprintf(stderr, "ehss-cli: recording %s failed: %s\n", hw.recordPath.c_str(), recordError.c_str());
        return 1;
    }
    if (!res.ok) {
        std::fprintf(stderr, "ehss-cli: run failed: %s\n", res.error.c_str());
        return 1;
    }
    return 0;
}

}  // namespace ehss::cli
