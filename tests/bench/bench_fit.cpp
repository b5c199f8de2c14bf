// Rig calibration benchmark: 4 parameters (bulk modulus, flow gain, Coulomb friction, load)
// fitted locally (BOBYQA) to one 15 s harmonic recording of a simulated load-sensing lane whose
// parameters differ from the nominal by 20-30 %. Prints, for 1 and for every core's worth of
// jobs: wall time, cost evaluations, window simulations per second, how the wall time splits
// between the simulations and the optimiser, and the simulated ticks per second of one thread.
//   build/<dir>/tests/bench/bench_fit [--jobs N]
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>

#include <unistd.h>

#include "calibrate/Calibration.h"
#include "experiment/Experiment.h"
#include "experiment/ExperimentRunner.h"
#include "io/Recorder.h"

using namespace ehss;

int main(int argc, char** argv) {
    int maxJobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--jobs") == 0 && i + 1 < argc) maxJobs = std::max(1, std::atoi(argv[++i]));
        else {
            std::fprintf(stderr, "usage: bench_fit [--jobs N]\n");
            return 2;
        }
    }
    const auto dir = std::filesystem::temp_directory_path() / ("ehss-bench-fit-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "harmonic.mat").string();
    experiment::RunnerConfig cfg;
    cfg.experiment = experiment::makeBuiltinExperiment("harmonic");
    cfg.params = cfg.experiment.applyTo(model::ParameterSet{});
    cfg.experiment.overrides.clear();
    cfg.params.set("plant.bulk_modulus", 0.75e9);
    cfg.params.set("valve.flow_gain", 1.1e-6);
    cfg.params.set("plant.coulomb_friction", 65.0);
    cfg.params.set("plant.load_force", 800.0);
    cfg.supplies = {model::SupplyKind::LoadSensing};
    const io::RecordingInfo info = io::recordingInfo(cfg, cfg.params, "reference");
    {
        io::Recorder rec(path, info);
        experiment::runSimulation(cfg, sim::IntegratorConfig{}, {&rec});
        rec.close();
    }
    const auto recording = calibrate::loadFitRecording(path);
    const std::size_t ticks = recording.lanes[0].t.size();
    std::printf("bench_fit: 4 parameters, local (BOBYQA), %zu-row harmonic recording (%.1f s), windows of 0.5 s, RK4\n",
                ticks, recording.duration_s);
    std::printf("%5s %8s %6s %8s %10s %10s %10s %12s %s\n", "jobs", "wall_s", "evals", "sims", "sims/s", "sim_thr_s",
                "optim_s", "ticks/s/thr", "fitted (truth 7.5e8, 1.1e-6, 65, 800)");
    for (int jobs = 1; jobs <= maxJobs; jobs = jobs == maxJobs ? maxJobs + 1 : std::min(maxJobs, jobs * 2)) {
        calibrate::FitOptions o;
        o.jobs = jobs;
        for (const char* k : {"plant.bulk_modulus", "valve.flow_gain", "plant.coulomb_friction", "plant.load_force"}) {
            o.parameters.push_back(calibrate::parseFitParameter(k, o.base));
        }
        const auto r = calibrate::fit({recording}, o);
        // Every simulation of the fit (evaluations, the final point, the Jacobian) covers the
        // recording's ticks once per windowCount simulations.
        const double ticksPerThreadSecond = static_cast<double>(ticks) * static_cast<double>(r.simulations) /
                                            static_cast<double>(r.windowCount) / std::max(r.simulation_s, 1e-9);
        std::printf("%5d %8.2f %6zu %8zu %10.0f %10.2f %10.3f %12.0f %.5g %.5g %.5g %.5g%s\n", jobs, r.wall_s,
                    r.evaluations, r.simulations, static_cast<double>(r.simulations) / r.wall_s, r.simulation_s,
                    r.optimizer_s, ticksPerThreadSecond, r.parameters[0].value, r.parameters[1].value,
                    r.parameters[2].value, r.parameters[3].value, r.converged ? "" : " (not converged)");
    }
    std::filesystem::remove_all(dir);
    return 0;
}
