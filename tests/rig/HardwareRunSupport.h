#pragma once
// A hardware run as ehss-cli and the GUI do it, for the rig tests: the Modbus backend of a
// register map, the safety supervisor in the tick path, a LiveRun at 1x on the true clock that
// holds the rig while paused.
#include <functional>
#include <memory>
#include <string>

#include "experiment/LiveRun.h"
#include "rig/ModbusBackend.h"
#include "rig/SafetySupervisor.h"
#include "session/BackendFactory.h"

namespace ehss::rigtest {

inline experiment::RunnerConfig harmonic(double duration_s) {
    experiment::RunnerConfig cfg;
    cfg.experiment = experiment::makeBuiltinExperiment("harmonic");
    cfg.experiment.duration_s = duration_s;
    cfg.supplies = {model::SupplyKind::LoadSensing};
    return cfg;
}

inline experiment::LiveRunConfig hardwareLoop() {
    experiment::LiveRunConfig c;
    c.holdWhilePaused = true;
    return c;
}

struct HardwareRun {
    rig::SafetySupervisor supervisor;
    rig::ModbusBackend* modbus = nullptr;
    std::unique_ptr<experiment::LiveRun> live;

    // Starts the run (connects, activates, approaches); throws what LiveRun::start() throws.
    // wrap: the guard installed instead of the supervisor (a test's wrapper that forwards to
    // the supervisor it is given and outlives the run).
    using GuardWrap = std::function<rig::TickGuard*(rig::SafetySupervisor&)>;
    // registerMapFile: the rig's map (empty: the built-in one).
    HardwareRun(const std::string& url, const experiment::RunnerConfig& cfg,
                const experiment::LiveRunConfig& loop = hardwareLoop(), const GuardWrap& wrap = {},
                const std::string& registerMapFile = {})
        : supervisor(limitsFor(url, cfg, registerMapFile)) {
        auto backends = session::makeBackends(request(url, cfg, registerMapFile));
        modbus = dynamic_cast<rig::ModbusBackend*>(backends.front().get());
        auto runner = std::make_unique<experiment::ExperimentRunner>(cfg, std::move(backends));
        runner->setTickGuard(wrap ? wrap(supervisor) : &supervisor);
        live = std::make_unique<experiment::LiveRun>(std::move(runner), loop);
        live->start();
    }
    static session::BackendRequest request(const std::string& url, const experiment::RunnerConfig& cfg,
                                           const std::string& registerMapFile = {}) {
        session::BackendRequest o;
        o.url = session::BackendUrl::parse(url);
        o.rig.registerMapFile = registerMapFile;
        o.supplies = cfg.supplies;
        o.params = cfg.experiment.applyTo(cfg.params);
        return o;
    }
    static rig::SafetyLimits limitsFor(const std::string& url, const experiment::RunnerConfig& cfg,
                                       const std::string& registerMapFile = {}) {
        return session::safetyLimitsFor(request(url, cfg, registerMapFile));
    }
};

}  // namespace ehss::rigtest
