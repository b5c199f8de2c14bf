#include "calibrate/FitWindows.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "experiment/Sample.h"
#include "model/HydraulicSystem.h"
#include "model/PhysicalLoadSensingPump.h"
#include "model/PlantProfile.h"
#include "model/SensorModel.h"

namespace ehss::calibrate {

namespace detail {

namespace {

// Rows a window has at least; a shorter tail joins the window before it.
constexpr std::size_t kMinWindowRows = 20;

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

}  // namespace

std::vector<Window> makeWindows(const std::vector<FitRecording>& recs, double window_s) {
    std::vector<Window> out;
    for (std::size_t r = 0; r < recs.size(); ++r) {
        const double ts = recs[r].info.sampleTime_s;
        const auto rows = static_cast<std::size_t>(std::max(1.0, std::round(window_s / ts)));
        for (std::size_t l = 0; l < recs[r].lanes.size(); ++l) {
            const FitLane& lane = recs[r].lanes[l];
            const std::size_t n = lane.t.size();
            auto tripped = [&](std::size_t k) {
                return k < lane.flags.size() && (lane.flags[k] & experiment::kSampleTripped) != 0;
            };
            // Each run [first, last] of rows without a trip.
            for (std::size_t first = 0; first < n;) {
                while (first < n && tripped(first)) ++first;
                if (first >= n) break;
                std::size_t last = first;
                while (last + 1 < n && !tripped(last + 1)) ++last;
                const bool whole = first == 0 && last == n - 1;
                if (whole || last - first >= kMinWindowRows) {
                    for (std::size_t b = first; b < last; b += rows) {
                        std::size_t e = std::min(b + rows, last);
                        if (last - e < kMinWindowRows) e = last;
                        out.push_back({r, l, b, e, 0});
                        if (e == last) break;
                    }
                }
                first = last + 1;
            }
        }
    }
    return out;
}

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
                const double r = kFailedResidual * fitSignalScale(static_cast<FitSignal>(s));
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
    const double delay = fitCommandDelay(o, lane, ts);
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
            const double rn = std::sqrt(o.weights[s]) * (model[s] - m[s][row + 1]) / fitSignalScale(static_cast<FitSignal>(s));
            out.cost += rn * rn;
            if (residuals) residuals[si * rows + k] = rn;
        }
    }
    out.seconds = secondsSince(t0);
}

}  // namespace detail

LaneTrace simulateLane(const FitLane& lane, const model::ParameterSet& params, const FitOptions& options) {
    FitRecording one;
    one.lanes.push_back(lane);
    one.info.sampleTime_s = lane.t.size() > 1 ? lane.t[1] - lane.t[0] : 1e-3;
    const auto windows = detail::makeWindows({one}, options.window_s);
    LaneTrace tr;
    for (const auto& w : windows) {
        detail::WindowOut out;
        detail::simulateWindow(lane, w, params, one.info.sampleTime_s, options, out, nullptr, &tr.model);
        for (std::size_t k = w.begin + 1; k <= w.end; ++k) {
            tr.t.push_back(lane.t[k]);
            for (std::size_t s = 0; s < kFitSignalCount; ++s) tr.measured[s].push_back(lane.measured[s][k]);
        }
    }
    return tr;
}

}  // namespace ehss::calibrate
