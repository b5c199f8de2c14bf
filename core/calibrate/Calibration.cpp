#include "calibrate/Calibration.h"

#include <nlopt.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

#include "experiment/Experiment.h"
#include "experiment/WorkerPool.h"
#include "model/HydraulicSystem.h"
#include "model/JsonFile.h"
#include "model/Number.h"
#include "model/PhysicalLoadSensingPump.h"
#include "model/PlantProfile.h"
#include "model/SensorModel.h"

namespace ehss::calibrate {

namespace {

struct SignalInfo {
    std::string_view name, column, unit;
    double scale;
};
constexpr std::array<SignalInfo, kFitSignalCount> kInfo{{
    {"x", "x_m", "m", 1e-3},
    {"v", "v_m_s", "m/s", 1e-2},
    {"p1", "p1_Pa", "Pa", 1e5},
    {"p2", "p2_Pa", "Pa", 1e5},
    {"ps", "ps_Pa", "Pa", 1e5},
}};

constexpr double kInf = std::numeric_limits<double>::infinity();
// A window whose simulation fails (solver failure, a state that is not finite) costs this per
// compared value: far above any fit, finite so that the optimiser steps back.
constexpr double kFailedResidual = 1e4;
// Rows a window has at least; a shorter tail joins the window before it.
constexpr std::size_t kMinWindowRows = 20;

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// One window: rows [begin, end] of a lane; the state at begin is measured, begin+1..end compared.
struct Window {
    std::size_t recording = 0, lane = 0, begin = 0, end = 0;
    std::size_t residualOffset = 0;  // into the residual vector: compared signals x rows
};

std::vector<Window> makeWindows(const std::vector<FitRecording>& recs, double window_s) {
    std::vector<Window> out;
    for (std::size_t r = 0; r < recs.size(); ++r) {
        const double ts = recs[r].info.sampleTime_s;
        const auto rows = static_cast<std::size_t>(std::max(1.0, std::round(window_s / ts)));
        for (std::size_t l = 0; l < recs[r].lanes.size(); ++l) {
            const std::size_t n = recs[r].lanes[l].t.size();
            for (std::size_t b = 0; b + 1 < n; b += rows) {
                std::size_t e = std::min(b + rows, n - 1);
                if (n - 1 - e < kMinWindowRows) e = n - 1;
                out.push_back({r, l, b, e, 0});
                if (e == n - 1) break;
            }
        }
    }
    return out;
}

// What one window's simulation gives.
struct WindowOut {
    double cost = 0.0;                             // sum of weight * (residual / scale)^2, compared signals
    std::array<double, kFitSignalCount> sq{};      // sum of residual^2 (SI), every signal
    std::size_t rows = 0;
    bool failed = false;
    double seconds = 0.0;
};

double spoolWarmup(const FitLane& lane, std::size_t begin, double ts, double tau, model::ValveActuator& valve) {
    // The spool follows the commands with its lag: run the first-order filter (exact for a
    // zero-order hold) over the commands before the window, 10 time constants at least.
    const std::size_t back = static_cast<std::size_t>(std::ceil(10.0 * tau / ts)) + 50;
    const std::size_t from = begin > back ? begin - back : 0;
    const double g = tau > 0.0 ? 1.0 - std::exp(-ts / tau) : 1.0;
    double s = 0.0;
    for (std::size_t k = from; k < begin; ++k) {
        const double u = valve.active() ? valve.apply(lane.valve_V[k]) : lane.valve_V[k];
        s += g * (u - s);
    }
    return s;
}

// The delay from a row's measurement to its command acting on the plant. Automatic (NaN): one
// sample time on a hardware lane, whose Modbus cycle sends a tick's command with the next tick's
// read (function 23, ModbusBackend::cycle), none on a simulated lane.
double commandDelay(const FitOptions& o, const FitLane& lane, double ts) {
    if (std::isnan(o.commandDelay_s)) return lane.hardware ? ts : 0.0;
    return o.commandDelay_s;
}

// Simulates rows [w.begin, w.end] of the lane at params. residuals (may be null): the compared
// signals' normalised residuals, signal-major (for the Jacobian); trace (may be null): the model
// values of every signal at rows begin+1..end.
void simulateWindow(const FitLane& lane, const Window& w, const model::ParameterSet& params, double ts,
                    const FitOptions& o, WindowOut& out, double* residuals,
                    std::array<std::vector<double>, kFitSignalCount>* trace) {
    const auto t0 = Clock::now();
    out = WindowOut{};
    const std::size_t rows = w.end - w.begin;
    out.rows = rows;
    auto fail = [&](std::size_t fromRow) {
        out.failed = true;
        for (std::size_t k = fromRow; k < rows; ++k) {
            for (std::size_t si = 0; si < o.compared.size(); ++si) {
                const auto s = static_cast<std::size_t>(o.compared[si]);
                out.cost += o.weights[s] * kFailedResidual * kFailedResidual;
                if (residuals) residuals[si * rows + k] = std::sqrt(o.weights[s]) * kFailedResidual;
            }
            for (std::size_t s = 0; s < kFitSignalCount; ++s) {
                const double r = kFailedResidual * kInfo[s].scale;
                out.sq[s] += r * r;
                if (trace) (*trace)[s].push_back(std::numeric_limits<double>::quiet_NaN());
            }
        }
        out.seconds = secondsSince(t0);
    };
    std::unique_ptr<model::HydraulicSystem> sys;
    try {
        sys = std::make_unique<model::HydraulicSystem>(model::truePlantParams(params),
                                                       model::makeSupply(lane.supply, model::SupplyParams::fromSet(params)),
                                                       model::PlantOptions::fromSet(params));
    } catch (const std::exception&) {
        fail(0);
        return;
    }
    model::ValveActuator valve;
    valve.set(params.get("profile.valve_deadband"), params.get("profile.valve_hysteresis"));
    valve.reset();
    const auto& m = lane.measured;
    const std::size_t b = w.begin;
    std::vector<double> x0(static_cast<std::size_t>(sys->stateSize()));
    std::vector<double> q0(static_cast<std::size_t>(sys->quadratureSize()), 0.0);
    sys->restState(std::clamp(m[0][b], 0.0, sys->plantParams().stroke), std::max(m[4][b], 0.0), x0);
    x0[model::kV] = m[1][b];
    x0[model::kP1] = std::max(m[2][b], 0.0);
    x0[model::kP2] = std::max(m[3][b], 0.0);
    // The command of row j acts from t_j + delay: j is the one acting now (-1: none yet, the
    // valve closed at the run's PRV command).
    const double delay = commandDelay(o, lane, ts);
    const double eps = 1e-9 * ts;
    long j = static_cast<long>(b);
    while (j >= 0 && lane.t[static_cast<std::size_t>(j)] + delay > lane.t[b] + eps) --j;
    const double spool = spoolWarmup(lane, j < 0 ? 0 : static_cast<std::size_t>(j), ts,
                                     sys->options().spoolTimeConstant_s, valve);
    if (sys->hasSpoolState()) x0[static_cast<std::size_t>(sys->spoolIndex())] = spool;
    auto apply = [&](long idx) {
        const auto i = static_cast<std::size_t>(std::max(idx, 0L));
        const double cmd = idx < 0 ? 0.0 : lane.valve_V[i];
        const double u = valve.active() ? valve.apply(cmd) : cmd;
        sys->setInputs(std::isfinite(u) ? u : 0.0, std::isfinite(lane.prv_V[i]) ? lane.prv_V[i] : 0.0);
    };
    apply(j);
    sim::IntegratorConfig ic = o.integrator;
    ic.nominalInterval_s = ts;
    auto integ = sim::makeIntegrator(ic);
    integ->initialize(*sys, lane.t[b], x0, q0);
    const std::size_t n = lane.t.size();
    for (std::size_t k = 0; k < rows; ++k) {
        const std::size_t row = b + k;
        const double tEnd = lane.t[row + 1];
        bool ok = true;
        // The commands that start acting inside this tick, each from its own time.
        while (ok && static_cast<std::size_t>(j + 1) < n &&
               lane.t[static_cast<std::size_t>(j + 1)] + delay < tEnd - eps) {
            const double at = lane.t[static_cast<std::size_t>(j + 1)] + delay;
            if (at > integ->time()) ok = integ->advanceTo(at).ok;
            apply(++j);
            integ->notifyInputJump();
        }
        if (!ok || !integ->advanceTo(tEnd).ok) {
            fail(k);
            return;
        }
        const auto x = integ->state();
        const std::array<double, kFitSignalCount> model{x[model::kX], x[model::kV], x[model::kP1], x[model::kP2],
                                                        sys->supplyPressure(x)};
        if (!std::all_of(model.begin(), model.end(), [](double v) { return std::isfinite(v); })) {
            fail(k);
            return;
        }
        for (std::size_t s = 0; s < kFitSignalCount; ++s) {
            const double r = model[s] - m[s][row + 1];
            out.sq[s] += r * r;
            if (trace) (*trace)[s].push_back(model[s]);
        }
        for (std::size_t si = 0; si < o.compared.size(); ++si) {
            const auto s = static_cast<std::size_t>(o.compared[si]);
            const double rn = std::sqrt(o.weights[s]) * (model[s] - m[s][row + 1]) / kInfo[s].scale;
            out.cost += rn * rn;
            if (residuals) residuals[si * rows + k] = rn;
        }
    }
    out.seconds = secondsSince(t0);
}

// Maps scaled coordinates z in [0, 1] to values and back.
double toValue(const FitParameter& p, double z) {
    return p.logScale ? p.lo * std::pow(p.hi / p.lo, z) : p.lo + z * (p.hi - p.lo);
}
double toScaled(const FitParameter& p, double v) {
    return p.logScale ? std::log(v / p.lo) / std::log(p.hi / p.lo) : (v - p.lo) / (p.hi - p.lo);
}
double dValue_dZ(const FitParameter& p, double v) { return p.logScale ? v * std::log(p.hi / p.lo) : p.hi - p.lo; }

// One evaluation of every window at one point.
struct Evaluation {
    double cost = kInf;  // mean of the normalised squared residuals
    std::vector<WindowOut> windows;
    bool failed = false;  // a window failed, or the parameters were refused (cross-field rules)
};

class Problem {
public:
    Problem(const std::vector<FitRecording>& recs, const FitOptions& o)
        : recs_(recs), o_(o), windows_(makeWindows(recs, o.window_s)) {
        jobs_ = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        for (auto& w : windows_) {
            w.residualOffset = residualCount_;
            residualCount_ += (w.end - w.begin) * o.compared.size();
        }
    }
    std::size_t residualCount() const { return residualCount_; }
    std::size_t windowCount() const { return windows_.size(); }
    const std::vector<Window>& windows() const { return windows_; }
    std::size_t simulations() const { return simulations_; }
    double simulationSeconds() const { return simulationSeconds_; }
    double evaluationWall() const { return evaluationWall_; }

    model::ParameterSet paramsAt(const std::vector<double>& values) const {
        model::ParameterSet p = o_.base;
        for (std::size_t i = 0; i < values.size(); ++i) p.set(o_.parameters[i].key, values[i]);
        return p;
    }

    // residuals (may be null): resized to residualCount() and filled.
    Evaluation evaluate(const model::ParameterSet& params, std::vector<double>* residuals) {
        const auto t0 = Clock::now();
        Evaluation e;
        e.windows.resize(windows_.size());
        try {
            params.validate();
        } catch (const std::exception&) {
            e.failed = true;
            e.cost = kFailedResidual * kFailedResidual;
            if (residuals) residuals->assign(residualCount_, kFailedResidual);
            return e;
        }
        if (residuals) residuals->assign(residualCount_, 0.0);
        experiment::WorkerPoolOptions po;
        po.jobs = jobs_;
        const auto outcomes = experiment::runJobs(
            windows_.size(),
            [&](std::size_t i) {
                const Window& w = windows_[i];
                simulateWindow(recs_[w.recording].lanes[w.lane], w, params, recs_[w.recording].info.sampleTime_s, o_,
                               e.windows[i], residuals ? residuals->data() + w.residualOffset : nullptr, nullptr);
            },
            po);
        double sum = 0.0;
        for (std::size_t i = 0; i < windows_.size(); ++i) {
            if (outcomes[i].state != experiment::JobState::Done) throw std::runtime_error(outcomes[i].error);
            sum += e.windows[i].cost;  // in window order: the same sum whatever the number of jobs
            e.failed = e.failed || e.windows[i].failed;
            simulationSeconds_ += e.windows[i].seconds;
        }
        simulations_ += windows_.size();
        e.cost = residualCount_ ? sum / static_cast<double>(residualCount_) : 0.0;
        evaluationWall_ += secondsSince(t0);
        return e;
    }

    // RMS per signal (SI) of each recording lane.
    std::vector<LaneResidual> laneResiduals(const Evaluation& e) const {
        std::vector<LaneResidual> out;
        for (std::size_t r = 0; r < recs_.size(); ++r) {
            for (std::size_t l = 0; l < recs_[r].lanes.size(); ++l) {
                LaneResidual lr;
                lr.recording = recs_[r].path;
                lr.supply = recs_[r].lanes[l].supply;
                std::array<double, kFitSignalCount> sq{};
                std::size_t rows = 0;
                for (std::size_t i = 0; i < windows_.size(); ++i) {
                    if (windows_[i].recording != r || windows_[i].lane != l) continue;
                    for (std::size_t s = 0; s < kFitSignalCount; ++s) sq[s] += e.windows[i].sq[s];
                    rows += e.windows[i].rows;
                }
                for (std::size_t s = 0; s < kFitSignalCount; ++s) {
                    lr.after[s] = rows ? std::sqrt(sq[s] / static_cast<double>(rows)) : 0.0;
                }
                out.push_back(lr);
            }
        }
        return out;
    }

private:
    const std::vector<FitRecording>& recs_;
    const FitOptions& o_;
    std::vector<Window> windows_;
    std::size_t residualCount_ = 0;
    int jobs_ = 1;
    std::size_t simulations_ = 0;
    double simulationSeconds_ = 0.0;
    double evaluationWall_ = 0.0;
};

// Windows of one lane whose start lies within this span form one cluster of the sandwich estimate.
constexpr double kClusterSpan_s = 2.0;

// The start time of the cluster window i belongs to: the first window of its lane not more than
// kClusterSpan_s before it, counting clusters from the lane's first window.
double clusterStart(const std::vector<Window>& ws, std::size_t i, const std::vector<FitRecording>& recs) {
    std::size_t first = i;
    while (first > 0 && ws[first - 1].recording == ws[i].recording && ws[first - 1].lane == ws[i].lane) --first;
    const auto& t = recs[ws[i].recording].lanes[ws[i].lane].t;
    double start = t[ws[first].begin];
    for (std::size_t k = first; k <= i; ++k) {
        if (t[ws[k].begin] - start >= kClusterSpan_s - 1e-9) start = t[ws[k].begin];
    }
    return start;
}

// Student's t 97.5 % quantile for dof degrees of freedom.
double studentT975(std::size_t dof) {
    static constexpr std::array<double, 30> kT{12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                               2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                               2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
    if (dof == 0) return kT[0];
    if (dof <= kT.size()) return kT[dof - 1];
    return 1.96 + 2.4 / static_cast<double>(dof);  // within 0.002 of the exact quantile beyond 30
}

const char* nloptResultText(nlopt::result r) {
    switch (r) {
        case nlopt::SUCCESS: return "converged";
        case nlopt::STOPVAL_REACHED: return "reached the stop value";
        case nlopt::FTOL_REACHED: return "converged (cost change below tolerance)";
        case nlopt::XTOL_REACHED: return "converged (parameter change below tolerance)";
        case nlopt::MAXEVAL_REACHED: return "reached the evaluation limit before converging";
        case nlopt::MAXTIME_REACHED: return "reached the time limit before converging";
        case nlopt::FAILURE: return "the optimiser failed";
        case nlopt::INVALID_ARGS: return "the optimiser refused its arguments";
        case nlopt::OUT_OF_MEMORY: return "the optimiser ran out of memory";
        case nlopt::ROUNDOFF_LIMITED: return "stopped by round-off (the cost is flat at this precision)";
        case nlopt::FORCED_STOP: return "stopped";
        default: return "unknown";
    }
}

bool convergedResult(nlopt::result r) {
    return r == nlopt::SUCCESS || r == nlopt::FTOL_REACHED || r == nlopt::XTOL_REACHED ||
           r == nlopt::STOPVAL_REACHED || r == nlopt::ROUNDOFF_LIMITED;
}

}  // namespace

std::string_view fitSignalName(FitSignal s) { return kInfo[static_cast<std::size_t>(s)].name; }
std::string_view fitSignalColumn(FitSignal s) { return kInfo[static_cast<std::size_t>(s)].column; }
std::string_view fitSignalUnit(FitSignal s) { return kInfo[static_cast<std::size_t>(s)].unit; }
double fitSignalScale(FitSignal s) { return kInfo[static_cast<std::size_t>(s)].scale; }

std::vector<FitSignal> parseFitSignals(std::string_view list) {
    std::vector<FitSignal> out;
    std::size_t pos = 0;
    while (pos <= list.size()) {
        const auto comma = list.find(',', pos);
        const std::string_view item = list.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos);
        bool found = false;
        for (std::size_t s = 0; s < kFitSignalCount; ++s) {
            if (item == kInfo[s].name) {
                const auto sig = static_cast<FitSignal>(s);
                if (std::find(out.begin(), out.end(), sig) != out.end()) {
                    throw std::invalid_argument("--signals: '" + std::string(item) + "' is listed twice");
                }
                out.push_back(sig);
                found = true;
            }
        }
        if (!found) {
            throw std::invalid_argument("--signals: unknown signal '" + model::quoteCapped(item) +
                                        "' (allowed: x, v, p1, p2, ps, comma-separated)");
        }
        if (comma == std::string_view::npos) break;
        pos = comma + 1;
    }
    return out;
}

void checkFitParameter(FitParameter& p) {
    const auto& spec = model::ParameterRegistry::instance().spec(p.key);  // throws for an unknown key
    if (spec.integer || !spec.choices.empty()) {
        throw std::invalid_argument("--fit " + p.key + ": a switch or count (" + spec.rangeText() +
                                    ") cannot be fitted; only continuous parameters can");
    }
    auto inRange = [&](double v, const char* which) {
        if (!std::isfinite(v) || v < spec.min || v > spec.max) {
            throw std::invalid_argument("--fit " + p.key + ": " + which + " bound " + model::formatValue(v) + " " +
                                        spec.unit + " is outside the parameter's range " + spec.rangeText());
        }
    };
    inRange(p.lo, "lower");
    inRange(p.hi, "upper");
    if (!(p.lo < p.hi)) {
        throw std::invalid_argument("--fit " + p.key + ": lower bound " + model::formatValue(p.lo) + " " + spec.unit +
                                    " must be below the upper bound " + model::formatValue(p.hi) + " " + spec.unit);
    }
    p.logScale = p.lo > 0.0 && p.hi / p.lo > 100.0;
}

FitParameter parseFitParameter(std::string_view text, const model::ParameterSet& nominal) {
    FitParameter p;
    const auto eq = text.find('=');
    p.key = std::string(text.substr(0, eq));
    const auto& spec = model::ParameterRegistry::instance().spec(p.key);
    if (eq == std::string_view::npos) {
        const double v = nominal.get(p.key);
        if (v > 0.0) {
            p.lo = std::max(spec.min, v / 3.0);
            p.hi = std::min(spec.max, v * 3.0);
        } else if (v < 0.0) {
            p.lo = std::max(spec.min, v * 3.0);
            p.hi = std::min(spec.max, v / 3.0);
        } else {
            p.lo = spec.min;
            p.hi = spec.max;
        }
    } else {
        const std::string_view bounds = text.substr(eq + 1);
        const auto colon = bounds.find(':');
        if (colon == std::string_view::npos) {
            throw std::invalid_argument("--fit " + p.key + "=" + model::quoteCapped(bounds) +
                                        ": expected LO:HI in " + spec.unit + " (range " + spec.rangeText() + ")");
        }
        p.lo = model::parseNumber(bounds.substr(0, colon), "--fit " + p.key + " lower bound", spec.unit);
        p.hi = model::parseNumber(bounds.substr(colon + 1), "--fit " + p.key + " upper bound", spec.unit);
    }
    checkFitParameter(p);
    return p;
}

FitRecording loadFitRecording(const std::string& path, const std::vector<model::SupplyKind>& lanes, double window_s) {
    FitRecording rec;
    rec.path = path;
    std::vector<FitLane> all;  // every lane of the recording, in its order
    std::vector<double> rowTime;  // experiment time t_s of each row
    double firstExperiment = kInf, lastExperiment = -kInf;
    const io::RecordingReader r = io::readRecordingSamples(path, [&](std::span<const experiment::Sample> samples) {
        if (all.empty()) all.resize(samples.size());
        rowTime.push_back(samples[0].t_s);
        if ((samples[0].flags & experiment::kSampleNotExperiment) == 0) {
            firstExperiment = std::min(firstExperiment, samples[0].t_s);
            lastExperiment = std::max(lastExperiment, samples[0].t_s);
        }
        for (std::size_t i = 0; i < samples.size(); ++i) {
            FitLane& l = all[i];
            const auto& s = samples[i];
            const std::array<double, kFitSignalCount> v{s.x_m, s.v_m_s, s.p1_Pa, s.p2_Pa, s.ps_Pa};
            for (std::size_t k = 0; k < kFitSignalCount; ++k) l.measured[k].push_back(v[k]);
            l.valve_V.push_back(s.u_V);
            l.prv_V.push_back(s.urv_V);
            l.flags.push_back(s.flags);
        }
    });
    rec.info = r.info;
    if (r.header.contains("run") && r.header["run"].is_object()) {
        const auto& run = r.header["run"];
        if (run.contains("backend") && run["backend"].is_string()) rec.backend = run["backend"].get<std::string>();
    }
    // ehss-cli's rig recordings name the rig in their profile ("hardware modbus://HOST:PORT").
    if (rec.backend.empty() && r.info.profile.rfind("hardware ", 0) == 0) rec.backend = r.info.profile.substr(9);
    const auto& sup = r.info.supplies;
    for (const auto want : lanes) {
        if (std::find(sup.begin(), sup.end(), want) == sup.end()) {
            std::string have;
            for (const auto k : sup) have += std::string(have.empty() ? "" : ", ") + model::supplyName(k);
            throw std::invalid_argument(path + ": has no '" + model::supplyName(want) + "' lane (its lanes: " + have + ")");
        }
    }
    all.resize(sup.size());
    // The model's time: the experiment time where it advances, one sample time per row where it
    // stands (the hold at the end); rows a rig run skipped stay a gap the model integrates over.
    const double ts = r.info.sampleTime_s;
    std::vector<double> times(rowTime.size());
    for (std::size_t k = 0; k < rowTime.size(); ++k) {
        times[k] = k == 0 || rowTime[k] > times[k - 1] + 0.5 * ts ? rowTime[k] : times[k - 1] + ts;
    }
    for (std::size_t i = 0; i < sup.size(); ++i) {
        if (!lanes.empty() && std::find(lanes.begin(), lanes.end(), sup[i]) == lanes.end()) continue;
        FitLane l = std::move(all[i]);
        l.supply = sup[i];
        l.hardware = !rec.backend.empty() && rec.backend != "sim";
        l.t = times;
        rec.lanes.push_back(std::move(l));
    }
    rec.complete = r.complete;
    const std::size_t rows = rec.lanes.empty() ? 0 : rec.lanes[0].t.size();
    rec.duration_s = rows ? rec.lanes[0].t.back() - rec.lanes[0].t.front() + ts : 0.0;
    if (rows < 2 * static_cast<std::size_t>(std::max(1.0, std::round(window_s / ts)))) {
        throw std::invalid_argument(path + ": " + std::to_string(rows) + " rows (" + model::formatValue(rec.duration_s) +
                                    " s) are fewer than two fit windows of " + model::formatValue(window_s) + " s");
    }
    // A complete recording whose experiment rows do not add up to the length its header claims
    // is not the run it says it is (cut, concatenated or edited).
    const double claimed = rec.info.experimentDuration_s;
    // The experiment's span (dropped rows of a rig run leave it whole).
    const double held = lastExperiment >= firstExperiment ? lastExperiment - firstExperiment + ts : 0.0;
    if (rec.complete && claimed > 0.0 && std::abs(held - claimed) > 2.0 * ts + 1e-9) {
        throw std::invalid_argument(path + ": its experiment rows last " + model::formatValue(held) +
                                    " s, but its header claims an experiment of " + model::formatValue(claimed) +
                                    " s (experiment_duration_s)");
    }
    for (const auto& l : rec.lanes) {
        for (std::size_t k = 0; k < kFitSignalCount; ++k) {
            const auto& v = l.measured[k];
            if (std::any_of(v.begin(), v.end(), [](double d) { return !std::isfinite(d); })) {
                throw std::invalid_argument(path + ": lane '" + model::supplyName(l.supply) + "' signal '" +
                                            std::string(kInfo[k].column) + "' has values that are not finite; a fit needs " +
                                            "x, v, p1, p2, ps, u_V and u_rv_V on every row");
            }
        }
    }
    return rec;
}

FitResult fit(const std::vector<FitRecording>& recordings, const FitOptions& options, const std::atomic<bool>* stop,
              const std::function<void(const FitProgress&)>& progress, const std::vector<FitRecording>& validation) {
    const auto wall0 = Clock::now();
    if (recordings.empty()) throw std::invalid_argument("fit: no recording given");
    if (options.compared.empty()) throw std::invalid_argument("fit: no signal to compare (--signals)");
    if (!(options.window_s >= 0.01 && options.window_s <= 60.0)) {
        throw std::invalid_argument("--window = " + model::formatValue(options.window_s) +
                                    " s is out of range; allowed [0.01, 60] s");
    }
    for (std::size_t s = 0; s < kFitSignalCount; ++s) {
        if (!(options.weights[s] >= 0.0 && options.weights[s] <= 1e6)) {
            throw std::invalid_argument("--weights " + std::string(kInfo[s].name) + " = " +
                                        model::formatValue(options.weights[s]) + " is out of range; allowed [0, 1e6]");
        }
    }
    FitOptions o = options;
    for (auto& p : o.parameters) checkFitParameter(p);
    for (std::size_t i = 0; i < o.parameters.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
            if (o.parameters[i].key == o.parameters[j].key) {
                throw std::invalid_argument("--fit " + o.parameters[i].key + " is given twice");
            }
        }
        const double start = o.base.get(o.parameters[i].key);
        if (start < o.parameters[i].lo || start > o.parameters[i].hi) {
            throw std::invalid_argument("--fit " + o.parameters[i].key + ": the start value " + model::formatValue(start) +
                                        " is outside the bounds [" + model::formatValue(o.parameters[i].lo) + ", " +
                                        model::formatValue(o.parameters[i].hi) + "]");
        }
    }
    const std::size_t np = o.parameters.size();
    Problem problem(recordings, o);
    FitResult res;
    res.residualCount = problem.residualCount();
    res.windowCount = problem.windowCount();

    std::vector<double> startValues(np), best(np);
    for (std::size_t i = 0; i < np; ++i) startValues[i] = o.base.get(o.parameters[i].key);
    const Evaluation before = problem.evaluate(o.base, nullptr);
    res.costBefore = before.cost;
    res.residuals = problem.laneResiduals(before);
    for (auto& lr : res.residuals) lr.before = lr.after;
    best = startValues;
    double bestCost = before.cost;
    res.evaluations = 1;
    res.costHistory.push_back(bestCost);

    nlopt::result nres = nlopt::SUCCESS;
    std::string phase;
    bool stopped = false;
    auto objective = [&](const std::vector<double>& z) -> double {
        if (stop && stop->load()) {
            stopped = true;
            throw nlopt::forced_stop();
        }
        std::vector<double> v(np);
        for (std::size_t i = 0; i < np; ++i) v[i] = toValue(o.parameters[i], std::clamp(z[i], 0.0, 1.0));
        const Evaluation e = problem.evaluate(problem.paramsAt(v), nullptr);
        ++res.evaluations;
        if (e.cost < bestCost) {
            bestCost = e.cost;
            best = v;
        }
        res.costHistory.push_back(bestCost);
        if (progress) progress({res.evaluations, e.cost, bestCost, phase.c_str()});
        return e.cost;
    };
    using Objective = decltype(objective);
    auto thunk = [](const std::vector<double>& z, std::vector<double>& /*grad*/, void* data) {
        return (*static_cast<Objective*>(data))(z);
    };
    auto runOpt = [&](nlopt::algorithm alg, int maxEval, const std::vector<double>& from) {
        nlopt::opt opt(alg, static_cast<unsigned>(np));
        opt.set_lower_bounds(std::vector<double>(np, 0.0));
        opt.set_upper_bounds(std::vector<double>(np, 1.0));
        opt.set_min_objective(thunk, &objective);
        opt.set_xtol_rel(o.xtolRel);
        opt.set_ftol_rel(1e-9);
        opt.set_maxeval(maxEval);
        if (alg == nlopt::GN_CRS2_LM) opt.set_population(static_cast<unsigned>(10 * (np + 1)));
        else opt.set_initial_step(std::vector<double>(np, 0.05));
        std::vector<double> z(np);
        for (std::size_t i = 0; i < np; ++i) z[i] = std::clamp(toScaled(o.parameters[i], from[i]), 0.0, 1.0);
        double f = 0.0;
        res.algorithm += std::string(res.algorithm.empty() ? "" : " + ") + opt.get_algorithm_name();
        try {
            nres = opt.optimize(z, f);
        } catch (const nlopt::forced_stop&) {
            nres = nlopt::FORCED_STOP;
        } catch (const nlopt::roundoff_limited&) {
            nres = nlopt::ROUNDOFF_LIMITED;
        } catch (const std::runtime_error& e) {
            if (stopped) nres = nlopt::FORCED_STOP;
            else throw;
        }
    };
    if (np > 0) {
        const int local = static_cast<int>(100 * np + 100);
        const int budget = o.maxEvaluations > 0 ? o.maxEvaluations
                                                : (o.method == FitMethod::Global ? static_cast<int>(400 * np) + local : local);
        if (o.method == FitMethod::Global) {
            phase = "global";
            runOpt(nlopt::GN_CRS2_LM, std::max(1, budget - local), startValues);
        }
        if (!stopped) {
            phase = "local";
            const int left = std::max(10, budget - static_cast<int>(res.evaluations));
            runOpt(nlopt::LN_BOBYQA, left, best);
        }
    }
    res.interrupted = stopped;
    res.converged = np == 0 || (!stopped && convergedResult(nres));
    res.reason = np == 0 ? "no parameter to fit: the model evaluated" : stopped ? "stopped before converging: the best point so far"
                                                                      : nloptResultText(nres);

    // The best point: its residuals and the Jacobian of the normalised residuals there.
    res.fitted = problem.paramsAt(best);
    std::vector<double> r0;
    const Evaluation after = problem.evaluate(res.fitted, &r0);
    res.costAfter = after.cost;
    const auto afterRms = problem.laneResiduals(after);
    for (std::size_t i = 0; i < res.residuals.size(); ++i) res.residuals[i].after = afterRms[i].after;

    const std::size_t n = r0.size();
    Eigen::MatrixXd J(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(np));
    if (np > 0 && !stopped) {
        phase = "confidence";
        for (std::size_t j = 0; j < np; ++j) {
            const double z = toScaled(o.parameters[j], best[j]);
            const double h = z + 1e-3 <= 1.0 ? 1e-3 : -1e-3;
            std::vector<double> v = best;
            v[j] = toValue(o.parameters[j], z + h);
            std::vector<double> rj;
            problem.evaluate(problem.paramsAt(v), &rj);
            for (std::size_t i = 0; i < n; ++i) J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (rj[i] - r0[i]) / h;
            if (progress) progress({res.evaluations, res.costAfter, res.costAfter, phase.c_str()});
        }
    }
    // Residual variance, and the AR(1) inflation for residuals that are correlated in time.
    double ssr = 0.0, lag = 0.0, lagBase = 0.0;
    for (const auto& w : problem.windows()) {
        const std::size_t rows = w.end - w.begin;
        for (std::size_t si = 0; si < o.compared.size(); ++si) {
            const double* r = r0.data() + w.residualOffset + si * rows;
            for (std::size_t k = 0; k < rows; ++k) {
                ssr += r[k] * r[k];
                if (k > 0) {
                    lag += r[k] * r[k - 1];
                    lagBase += r[k - 1] * r[k - 1];
                }
            }
        }
    }
    const double rho = lagBase > 0.0 ? std::clamp(lag / lagBase, 0.0, 0.995) : 0.0;
    const double inflation = (1.0 + rho) / (1.0 - rho);
    const double s2 = n > np ? ssr / static_cast<double>(n - np) : 0.0;
    Eigen::MatrixXd covZ = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(np), static_cast<Eigen::Index>(np));
    std::vector<bool> determined(np, true);
    if (np > 0 && !stopped) {
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
        const auto& sv = svd.singularValues();
        const double smax = sv.size() ? sv(0) : 0.0;
        Eigen::MatrixXd ainv = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(np), static_cast<Eigen::Index>(np));
        for (Eigen::Index i = 0; i < sv.size(); ++i) {
            const auto vi = svd.matrixV().col(i);
            if (sv(i) > 1e-9 * smax && sv(i) > 0.0) {
                ainv += (vi * vi.transpose()) / (sv(i) * sv(i));
            } else {
                for (std::size_t j = 0; j < np; ++j) {
                    if (std::abs(vi(static_cast<Eigen::Index>(j))) > 0.1) determined[j] = false;
                }
            }
        }
        // The clustered (sandwich) estimate: residuals inside a cluster of windows spanning
        // kClusterSpan_s may be correlated in any way (start transients, a rig's timing drift,
        // jitter), clusters are taken as independent; with few clusters the interval uses
        // Student's t with C - P degrees of freedom instead of the normal 1.96.
        Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(np), static_cast<Eigen::Index>(np));
        const auto& ws = problem.windows();
        Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(np));
        std::size_t clusters = 0;
        for (std::size_t i = 0; i < ws.size(); ++i) {
            const auto& w = ws[i];
            const auto rows = static_cast<Eigen::Index>((w.end - w.begin) * o.compared.size());
            const auto off = static_cast<Eigen::Index>(w.residualOffset);
            const Eigen::Map<const Eigen::VectorXd> rw(r0.data() + w.residualOffset, rows);
            g += J.middleRows(off, rows).transpose() * rw;
            const bool last = i + 1 == ws.size() || ws[i + 1].recording != w.recording || ws[i + 1].lane != w.lane ||
                              recordings[w.recording].lanes[w.lane].t[ws[i + 1].begin] - clusterStart(ws, i, recordings) >=
                                  kClusterSpan_s - 1e-9;
            if (last) {
                meat += g * g.transpose();
                g.setZero();
                ++clusters;
            }
        }
        const double small = clusters > np ? static_cast<double>(clusters) / static_cast<double>(clusters - np) : 1.0;
        const double t = studentT975(clusters > np ? clusters - np : 1) / 1.96;
        const Eigen::MatrixXd sandwich = small * t * t * ainv * meat * ainv;
        const Eigen::MatrixXd ar1 = s2 * inflation * ainv;
        // The larger of the two per parameter: neither alone is trusted to be conservative.
        covZ = ar1;
        for (Eigen::Index i = 0; i < covZ.rows(); ++i) {
            if (sandwich(i, i) > covZ(i, i)) {
                covZ.row(i) = sandwich.row(i);
                covZ.col(i) = sandwich.col(i);
            }
        }
    }
    for (std::size_t j = 0; j < np; ++j) {
        const auto& spec = model::ParameterRegistry::instance().spec(o.parameters[j].key);
        FittedParameter fp;
        fp.key = o.parameters[j].key;
        fp.unit = spec.unit;
        fp.start = startValues[j];
        fp.value = best[j];
        fp.lo = o.parameters[j].lo;
        fp.hi = o.parameters[j].hi;
        const double z = toScaled(o.parameters[j], best[j]);
        fp.atBound = z < 1e-3 || z > 1.0 - 1e-3;
        if (stopped) {
            fp.stderr_ = kInf;
            fp.identifiable = false;
            fp.note = "no interval: the fit was stopped";
        } else if (!determined[j]) {
            fp.stderr_ = kInf;
            fp.identifiable = false;
            fp.note = "not identifiable: the residuals do not change with it (flat cost)";
        } else {
            const auto jj = static_cast<Eigen::Index>(j);
            fp.stderr_ = std::abs(dValue_dZ(o.parameters[j], best[j])) * std::sqrt(std::max(0.0, covZ(jj, jj)));
            if (2.0 * 1.96 * fp.stderr_ >= fp.hi - fp.lo) {
                fp.identifiable = false;
                fp.note = "not identifiable: its 95 % interval is wider than its bounds";
            }
        }
        fp.ci95Lo = std::isfinite(fp.stderr_) ? std::max(fp.lo, fp.value - 1.96 * fp.stderr_) : fp.lo;
        fp.ci95Hi = std::isfinite(fp.stderr_) ? std::min(fp.hi, fp.value + 1.96 * fp.stderr_) : fp.hi;
        if (fp.atBound && fp.note.empty()) fp.note = "ended on a bound: widen the bounds if it is physical";
        res.parameters.push_back(fp);
    }
    if (!validation.empty()) {
        Problem vp(validation, o);
        const Evaluation vb = vp.evaluate(o.base, nullptr);
        const Evaluation va = vp.evaluate(res.fitted, nullptr);
        res.validation = vp.laneResiduals(vb);
        const auto a = vp.laneResiduals(va);
        for (std::size_t i = 0; i < res.validation.size(); ++i) {
            res.validation[i].before = res.validation[i].after;
            res.validation[i].after = a[i].after;
        }
        res.simulations += vp.simulations();
    }
    res.simulations += problem.simulations();
    res.simulation_s = problem.simulationSeconds();
    res.wall_s = secondsSince(wall0);
    res.optimizer_s = std::max(0.0, res.wall_s - problem.evaluationWall());
    if (res.algorithm.empty()) res.algorithm = "none";
    return res;
}

LaneTrace simulateLane(const FitLane& lane, const model::ParameterSet& params, const FitOptions& options) {
    FitRecording one;
    one.lanes.push_back(lane);
    one.info.sampleTime_s = lane.t.size() > 1 ? lane.t[1] - lane.t[0] : 1e-3;
    const auto windows = makeWindows({one}, options.window_s);
    LaneTrace tr;
    for (const auto& w : windows) {
        WindowOut out;
        simulateWindow(lane, w, params, one.info.sampleTime_s, options, out, nullptr, &tr.model);
        for (std::size_t k = w.begin + 1; k <= w.end; ++k) {
            tr.t.push_back(lane.t[k]);
            for (std::size_t s = 0; s < kFitSignalCount; ++s) tr.measured[s].push_back(lane.measured[s][k]);
        }
    }
    return tr;
}

namespace {

nlohmann::json numberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json residualsJson(const std::vector<LaneResidual>& rs, const FitOptions& o) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& r : rs) {
        nlohmann::json j{{"recording", r.recording}, {"lane", model::supplyName(r.supply)}};
        for (std::size_t s = 0; s < kFitSignalCount; ++s) {
            const bool compared = std::find(o.compared.begin(), o.compared.end(), static_cast<FitSignal>(s)) != o.compared.end();
            j["rms_before"][std::string(kInfo[s].name)] = numberOrNull(r.before[s]);
            j["rms_after"][std::string(kInfo[s].name)] = numberOrNull(r.after[s]);
            if (compared) j["compared"].push_back(std::string(kInfo[s].name));
        }
        out.push_back(j);
    }
    return out;
}

}  // namespace

nlohmann::json fitResultJson(const FitResult& r, const FitOptions& o, const std::vector<FitRecording>& recordings) {
    nlohmann::json j;
    j["formulation"] = "output error on windows re-initialised from the measured state";
    j["window_s"] = o.window_s;
    j["command_delay"] = std::isnan(o.commandDelay_s) ? nlohmann::json("auto: one sample time on hardware lanes, 0 on simulated")
                                                      : nlohmann::json(o.commandDelay_s);
    j["method"] = o.method == FitMethod::Global ? "global" : "local";
    j["algorithm"] = r.algorithm;
    for (const auto s : o.compared) {
        j["signals"].push_back(std::string(fitSignalName(s)));
        j["weights"][std::string(fitSignalName(s))] = o.weights[static_cast<std::size_t>(s)];
    }
    for (const auto& rec : recordings) {
        nlohmann::json rj{{"file", rec.path}, {"experiment", rec.info.experiment}, {"duration_s", rec.duration_s},
                          {"complete", rec.complete}, {"backend", rec.backend}};
        for (const auto& l : rec.lanes) {
            rj["lanes"].push_back(model::supplyName(l.supply));
            rj["command_delay_s"].push_back(commandDelay(o, l, rec.info.sampleTime_s));
        }
        j["recordings"].push_back(rj);
    }
    j["parameters"] = nlohmann::json::array();
    for (const auto& p : r.parameters) {
        j["parameters"].push_back({{"key", p.key}, {"unit", p.unit}, {"start", p.start}, {"value", p.value},
                                   {"lo", p.lo}, {"hi", p.hi}, {"stderr", numberOrNull(p.stderr_)},
                                   {"ci95", {p.ci95Lo, p.ci95Hi}}, {"identifiable", p.identifiable},
                                   {"at_bound", p.atBound}, {"note", p.note}});
    }
    j["cost_before"] = r.costBefore;
    j["cost_after"] = r.costAfter;
    j["residuals"] = residualsJson(r.residuals, o);
    if (!r.validation.empty()) j["validation"] = residualsJson(r.validation, o);
    j["converged"] = r.converged;
    j["interrupted"] = r.interrupted;
    j["reason"] = r.reason;
    j["evaluations"] = r.evaluations;
    j["simulations"] = r.simulations;
    j["residual_count"] = r.residualCount;
    j["windows"] = r.windowCount;
    j["wall_s"] = r.wall_s;
    j["simulation_thread_s"] = r.simulation_s;
    j["optimizer_s"] = r.optimizer_s;
    j["simulations_per_s"] = r.wall_s > 0.0 ? static_cast<double>(r.simulations) / r.wall_s : 0.0;
    return j;
}

nlohmann::json fittedParameterFile(const FitResult& r) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& p : r.parameters) j[p.key] = p.value;
    return j;
}

void setFitModel(FitOptions& options, const std::vector<FitRecording>& recordings,
                 const std::vector<std::string>& fitKeys, const std::string& paramsFile,
                 const std::vector<std::string>& sets, bool startNominal) {
    if (recordings.empty()) throw std::invalid_argument("fit: no recording given");
    model::ParameterSet base = recordings.front().info.params;
    if (!paramsFile.empty()) base.loadFile(paramsFile);
    for (const auto& s : sets) base.assign(s);
    const model::ParameterSet nominal;
    std::vector<FitParameter> parameters;
    for (const auto& k : fitKeys) {
        parameters.push_back(parseFitParameter(k, startNominal ? nominal : base));
        if (startNominal) base.set(parameters.back().key, nominal.get(parameters.back().key));
    }
    base.validate();
    options.base = std::move(base);
    options.parameters = std::move(parameters);
}

}  // namespace ehss::calibrate
