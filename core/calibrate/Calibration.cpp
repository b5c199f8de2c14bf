// The fit engine: the cost over the windows (FitWindows.h), the optimiser (NLopt) and the
// confidence intervals. Inputs (signals, parameters, recordings, the model) are in
// FitInputs.cpp, the reports in FitReport.cpp.
#include "calibrate/Calibration.h"
#include "calibrate/FitWindows.h"

#include <nlopt.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

#include "experiment/WorkerPool.h"
#include "model/Number.h"

namespace ehss::calibrate {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using detail::Clock;
using detail::kFailedResidual;
using detail::makeWindows;
using detail::secondsSince;
using detail::simulateWindow;
using detail::Window;
using detail::WindowOut;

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
        for (std::size_t i = 0; i < o_.parameters.size(); ++i) p.set(o_.parameters[i].key, values[i]);
        return p;
    }

    // residuals (may be null): resized to residualCount() and filled.
    // delay_s: the command delay of this evaluation (NaN: the options').
    Evaluation evaluate(const model::ParameterSet& params, std::vector<double>* residuals,
                        double delay_s = std::numeric_limits<double>::quiet_NaN()) {
        const auto t0 = Clock::now();
        FitOptions delayed;
        if (std::isfinite(delay_s)) {
            delayed = o_;
            delayed.commandDelay_s = delay_s;
        }
        const FitOptions& o = std::isfinite(delay_s) ? delayed : o_;
        Evaluation e;
        e.windows.resize(windows_.size());
        try {
            params.validate();
        } catch (const std::exception&) {
            e.failed = true;
            e.cost = kFailedResidual * kFailedResidual;
            for (auto& w : e.windows) w.failed = true;  // refused parameters: no window simulates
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
                simulateWindow(recs_[w.recording].lanes[w.lane], w, params, recs_[w.recording].info.sampleTime_s, o,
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
            throw std::invalid_argument("--weights " + std::string(fitSignalName(static_cast<FitSignal>(s))) + " = " +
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
    // The search's coordinates: the model's parameters, then the command delay when it is fitted.
    std::vector<FitParameter> coords = o.parameters;
    const double ts0 = recordings.front().info.sampleTime_s;
    double delayStart = recordings.front().lanes.empty() ? 0.0 : fitCommandDelay(o, recordings.front().lanes.front(), ts0);
    if (o.fitCommandDelay) {
        FitParameter d;
        d.key = kCommandDelayKey;
        d.lo = o.commandDelayLo_s;
        d.hi = std::isnan(o.commandDelayHi_s) ? 4.0 * ts0 : o.commandDelayHi_s;
        if (!(d.lo >= 0.0 && d.hi > d.lo && d.hi <= 0.1)) {
            throw std::invalid_argument("--command-delay fit:" + model::formatValue(d.lo * 1e3) + ":" +
                                        model::formatValue(d.hi * 1e3) + " ms: the bounds must satisfy 0 <= LO < HI <= 100 ms");
        }
        delayStart = std::clamp(delayStart, d.lo, d.hi);
        coords.push_back(d);
    }
    const std::size_t np = coords.size();
    const std::size_t nModel = o.parameters.size();
    Problem problem(recordings, o);
    // One evaluation at a point of the search (the model's values, then the delay if fitted).
    auto evaluateAt = [&](const std::vector<double>& v, std::vector<double>* residuals) {
        return problem.evaluate(problem.paramsAt(v), residuals,
                                o.fitCommandDelay ? v.back() : std::numeric_limits<double>::quiet_NaN());
    };
    FitResult res;
    res.residualCount = problem.residualCount();
    res.windowCount = problem.windowCount();

    std::vector<double> startValues(np), best(np);
    for (std::size_t i = 0; i < nModel; ++i) startValues[i] = o.base.get(o.parameters[i].key);
    if (o.fitCommandDelay) startValues.back() = delayStart;
    const Evaluation before = evaluateAt(startValues, nullptr);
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
    // An exception inside the objective: NLopt would report it as "nlopt failure"; its own
    // message is kept and rethrown once NLopt has returned.
    std::string objectiveError;
    auto objective = [&](const std::vector<double>& z) -> double {
        if (stop && stop->load()) {
            stopped = true;
            throw nlopt::forced_stop();
        }
        std::vector<double> v(np);
        for (std::size_t i = 0; i < np; ++i) v[i] = toValue(coords[i], std::clamp(z[i], 0.0, 1.0));
        Evaluation e;
        try {
            e = evaluateAt(v, nullptr);
        } catch (const std::exception& ex) {
            objectiveError = ex.what();
            throw nlopt::forced_stop();
        }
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
        for (std::size_t i = 0; i < np; ++i) z[i] = std::clamp(toScaled(coords[i], from[i]), 0.0, 1.0);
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
            else if (objectiveError.empty()) throw;
        }
        if (!objectiveError.empty()) {
            throw std::runtime_error("fit: evaluating the model (" + phase + " search) failed: " + objectiveError);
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
    const Evaluation after = evaluateAt(best, &r0);
    res.costAfter = after.cost;
    const auto afterRms = problem.laneResiduals(after);
    for (std::size_t i = 0; i < res.residuals.size(); ++i) res.residuals[i].after = afterRms[i].after;

    std::size_t n = r0.size();
    Eigen::MatrixXd J(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(np));
    // A window whose simulation fails at the fitted point or at a probe has residuals of
    // kFailedResidual there: its column would be huge and the interval would look identified
    // where the model breaks down. Such windows are left out of the intervals and reported.
    const auto& ws = problem.windows();
    std::vector<std::string> failedAt(ws.size());
    for (std::size_t i = 0; i < ws.size(); ++i) {
        if (after.windows[i].failed) failedAt[i] = "at the fitted values";
    }
    if (np > 0 && !stopped) {
        phase = "confidence";
        for (std::size_t j = 0; j < np; ++j) {
            const double z = toScaled(coords[j], best[j]);
            const double h = z + 1e-3 <= 1.0 ? 1e-3 : -1e-3;
            std::vector<double> v = best;
            v[j] = toValue(coords[j], z + h);
            std::vector<double> rj, rb;
            const Evaluation probe = evaluateAt(v, &rj);
            for (std::size_t i = 0; i < n; ++i) J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (rj[i] - r0[i]) / h;
            // Where the forward probe fails, the backward one (if inside the bounds) gives the column.
            const bool anyFailed = std::any_of(probe.windows.begin(), probe.windows.end(), [](const WindowOut& w) { return w.failed; });
            Evaluation back;
            if (anyFailed && z - h >= 0.0 && z - h <= 1.0) {
                std::vector<double> vb = best;
                vb[j] = toValue(coords[j], z - h);
                back = evaluateAt(vb, &rb);
            }
            for (std::size_t i = 0; i < ws.size() && anyFailed; ++i) {
                if (!probe.windows[i].failed) continue;
                if (!back.windows.empty() && !back.windows[i].failed) {
                    const std::size_t from = ws[i].residualOffset, to = from + (ws[i].end - ws[i].begin) * o.compared.size();
                    for (std::size_t k = from; k < to; ++k) {
                        J(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) = (rb[k] - r0[k]) / -h;
                    }
                } else if (failedAt[i].empty()) {
                    failedAt[i] = "with " + coords[j].key + " = " + model::formatValue(v[j]) + " (the interval's probe)";
                }
            }
            if (progress) progress({res.evaluations, res.costAfter, res.costAfter, phase.c_str()});
        }
    }
    std::size_t excluded = 0;
    for (std::size_t i = 0; i < ws.size(); ++i) {
        if (failedAt[i].empty()) continue;
        const auto& w = ws[i];
        const auto rows = static_cast<Eigen::Index>((w.end - w.begin) * o.compared.size());
        const auto off = static_cast<Eigen::Index>(w.residualOffset);
        J.middleRows(off, rows).setZero();
        std::fill(r0.begin() + off, r0.begin() + off + rows, 0.0);
        n -= static_cast<std::size_t>(rows);
        ++excluded;
        const auto& lane = recordings[w.recording].lanes[w.lane];
        res.warnings.push_back(recordings[w.recording].path + " (" + model::supplyTitle(lane.supply) + ") t = " +
                               model::formatValue(lane.t[w.begin]) + " - " + model::formatValue(lane.t[w.end - 1]) +
                               " s: the model's simulation failed " + failedAt[i] +
                               "; the window is left out of the intervals");
    }
    res.excludedWindows = excluded;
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
        FittedParameter fp;
        fp.key = coords[j].key;
        fp.unit = j < nModel ? model::ParameterRegistry::instance().spec(coords[j].key).unit : "s";
        fp.start = startValues[j];
        fp.value = best[j];
        fp.lo = coords[j].lo;
        fp.hi = coords[j].hi;
        const double z = toScaled(coords[j], best[j]);
        fp.atBound = z < 1e-3 || z > 1.0 - 1e-3;
        if (stopped) {
            fp.stderr_ = kInf;
            fp.identifiable = false;
            fp.note = "no interval: the fit was stopped";
        } else if (excluded == ws.size()) {
            fp.stderr_ = kInf;
            fp.identifiable = false;
            fp.note = "no interval: the model's simulation fails in every window";
        } else if (!determined[j]) {
            fp.stderr_ = kInf;
            fp.identifiable = false;
            fp.note = "not identifiable: the residuals do not change with it (flat cost)";
        } else {
            const auto jj = static_cast<Eigen::Index>(j);
            fp.stderr_ = std::abs(dValue_dZ(coords[j], best[j])) * std::sqrt(std::max(0.0, covZ(jj, jj)));
            if (2.0 * 1.96 * fp.stderr_ >= fp.hi - fp.lo) {
                fp.identifiable = false;
                fp.note = "not identifiable: its 95 % interval is wider than its bounds";
            }
        }
        fp.ci95Lo = std::isfinite(fp.stderr_) ? std::max(fp.lo, fp.value - 1.96 * fp.stderr_) : fp.lo;
        fp.ci95Hi = std::isfinite(fp.stderr_) ? std::min(fp.hi, fp.value + 1.96 * fp.stderr_) : fp.hi;
        if (fp.atBound && fp.note.empty()) fp.note = "ended on a bound: widen the bounds if it is physical";
        if (j < nModel) res.parameters.push_back(fp);
        else res.commandDelay = fp;
    }
    res.commandDelayFitted = o.fitCommandDelay;
    if (!o.fitCommandDelay) {
        res.commandDelay.key = kCommandDelayKey;
        res.commandDelay.unit = "s";
        res.commandDelay.start = res.commandDelay.value = res.commandDelay.ci95Lo = res.commandDelay.ci95Hi = delayStart;
        res.commandDelay.lo = res.commandDelay.hi = delayStart;
        res.commandDelay.note = std::isnan(o.commandDelay_s) ? "fixed: automatic (one sample time on a hardware lane)" : "fixed";
    }
    if (!validation.empty()) {
        Problem vp(validation, o);
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const Evaluation vb = vp.evaluate(o.base, nullptr, o.fitCommandDelay ? delayStart : nan);
        const Evaluation va = vp.evaluate(res.fitted, nullptr, o.fitCommandDelay ? res.commandDelay.value : nan);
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
    for (const auto* recs : {&recordings, &validation}) {
        for (const auto& rec : *recs) {
            for (auto& w : fitWarnings(rec)) res.warnings.push_back(std::move(w));
        }
    }
    return res;
}


}  // namespace ehss::calibrate
