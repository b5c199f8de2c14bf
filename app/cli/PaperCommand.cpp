// ehss-cli paper: the paper's experiments (MODEL.md section 8) under the reference and the
// non-ideal profile, each reported figure beside the simulated ones, with the reason wherever
// they differ. Nothing is tuned to the paper: defaults only.
#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "Commands.h"
#include "experiment/RunReport.h"
#include "experiment/WorkerPool.h"
#include "model/PlantProfile.h"

namespace ehss::cli {

namespace {

using model::SupplyKind;

// Counts, for the load-sensing lane, ticks with p_sd below p_m and how many of them keep
// p_s within 0.5 bar of p_m (multistep: "the pump pressure remains at 14 bar").
class MarginHoldSink final : public experiment::SampleSink {
public:
    explicit MarginHoldSink(double pm) : pm_(pm) {}
    void onSample(const experiment::Sample& s) noexcept override {
        if (s.supply != static_cast<int>(SupplyKind::LoadSensing) || !(s.psd_Pa < pm_)) return;
        ++below_;
        if (std::abs(s.ps_Pa - pm_) < 0.5e5) ++held_;
    }
    double fraction() const { return below_ ? static_cast<double>(held_) / below_ : NAN; }

private:
    double pm_;
    long below_ = 0, held_ = 0;
};

struct Case {
    std::string experiment;
    control::ControllerKind controller;
    model::PlantProfile profile;
    experiment::RunResult result;
    double holdFraction = NAN;
};

void runCase(Case& c, const sim::IntegratorConfig& integ) {
    experiment::RunnerConfig cfg;
    cfg.experiment = experiment::makeBuiltinExperiment(c.experiment);
    cfg.controller = c.controller;
    model::ParameterSet p = cfg.experiment.applyTo(model::ParameterSet{});
    model::applyProfile(p, c.profile);
    cfg.params = p;
    cfg.experiment.overrides.clear();
    MarginHoldSink sink(p.get("supply.p_margin"));
    c.result = experiment::runSimulation(cfg, integ, {&sink});
    c.holdFraction = sink.fraction();
}

struct Row {
    std::string figure, unit;
    double paper = NAN, reference = NAN, nonideal = NAN;
    std::string paperText;  // qualitative claims
    std::string reason;     // shown when the simulation differs
    double tolerance = 0.15;  // relative difference counted as "agrees"
};

double energy(const experiment::RunResult& r, SupplyKind k) {
    const auto* l = r.lane(k);
    return l ? l->energy_J : NAN;
}

}  // namespace

int runPaper(Args& args) {
    bool json = false;
    int jobs = 2;
    while (!args.empty()) {
        const std::string opt = args.take();
        if (opt == "--help") {
            std::puts("usage: ehss-cli paper [--json] [--jobs N]\n"
                      "  runs harmonic (ABSMC, SMC, PID), harmonic-alpha-0.7 and multistep under the reference\n"
                      "  and the non-ideal profile and prints each figure the paper reports beside them");
            return 0;
        } else if (opt == "--json") {
            json = true;
        } else if (opt == "--jobs") {
            jobs = parseInt(opt, args.value(opt), 1, 64);
        } else {
            throw UsageError("paper: unknown option '" + opt + "'");
        }
    }
    using C = control::ControllerKind;
    using P = model::PlantProfile;
    std::vector<Case> cases;
    for (P prof : {P::Reference, P::Nonideal}) {
        cases.push_back({"harmonic", C::Absmc, prof, {}, NAN});
        cases.push_back({"harmonic", C::Smc, prof, {}, NAN});
        cases.push_back({"harmonic", C::Pid, prof, {}, NAN});
        cases.push_back({"harmonic-alpha-0.7", C::Absmc, prof, {}, NAN});
        cases.push_back({"multistep", C::Absmc, prof, {}, NAN});
    }
    const sim::IntegratorConfig integ = defaultIntegrator();
    experiment::WorkerPoolOptions pool;
    pool.jobs = jobs;
    const auto outcomes = experiment::runJobs(cases.size(), [&](std::size_t i) { runCase(cases[i], integ); }, pool);
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const Case& c = cases[i];
        if (outcomes[i].state == experiment::JobState::Failed) throw std::runtime_error(c.experiment + ": " + outcomes[i].error);
        if (!c.result.ok) throw std::runtime_error(c.experiment + ": " + c.result.error);
    }
    auto get = [&](const std::string& e, C ctl, P prof) -> const Case& {
        for (const auto& c : cases) {
            if (c.experiment == e && c.controller == ctl && c.profile == prof) return c;
        }
        throw std::logic_error("paper: missing case");
    };
    auto both = [&](const std::string& e, C ctl, auto f) {
        return std::pair<double, double>{f(get(e, ctl, P::Reference)), f(get(e, ctl, P::Nonideal))};
    };
    const auto h = experiment::makeBuiltinExperiment("harmonic").paper.value();
    const auto m = experiment::makeBuiltinExperiment("multistep").paper.value();
    std::vector<Row> rows;
    auto add = [&](Row r, std::pair<double, double> v) {
        r.reference = v.first;
        r.nonideal = v.second;
        rows.push_back(std::move(r));
    };
    auto lsLane = [](const Case& c) { return c.result.lane(SupplyKind::LoadSensing); };
    const std::string energyReason =
        "the paper's supply pressure stays far above what the stated model needs: its VSPC energy "
        "means a mean p_s of about 37 bar, while with the stated load (F_L = 1000 N) p_sd is mostly "
        "below the 14 bar floor/margin, so the simulated p_s sits near 14 bar";
    add({"harmonic: supply energy fixed", "kJ", h.fixed_J / 1e3, NAN, NAN, "", "", 0.02},
        both("harmonic", C::Absmc, [&](const Case& c) { return energy(c.result, SupplyKind::Fixed) / 1e3; }));
    rows.back().reason = "fixed energy is p_fix Q_fix T by definition";
    add({"harmonic: supply energy fixed+VSPC", "kJ", h.vspc_J / 1e3, NAN, NAN, "", energyReason},
        both("harmonic", C::Absmc, [&](const Case& c) { return energy(c.result, SupplyKind::Vspc) / 1e3; }));
    add({"harmonic: supply energy load-sensing", "kJ", h.loadSensing_J / 1e3, NAN, NAN, "", energyReason},
        both("harmonic", C::Absmc, [&](const Case& c) { return energy(c.result, SupplyKind::LoadSensing) / 1e3; }));
    add({"harmonic: load-sensing saving vs fixed", "%", 62.5, NAN, NAN, "", "follows from the energies above"},
        both("harmonic", C::Absmc, [&](const Case& c) { return 100 * experiment::savingVsFixed(c.result, SupplyKind::LoadSensing); }));
    add({"harmonic: load-sensing saving vs VSPC", "%", 49.0, NAN, NAN, "",
         "both simulated supplies sit near 14 bar, so the saving is the overflow of Q_fix the pump does not deliver"},
        both("harmonic", C::Absmc, [&](const Case& c) {
            return 100 * experiment::saving(energy(c.result, SupplyKind::LoadSensing), energy(c.result, SupplyKind::Vspc));
        }));
    add({"harmonic: max pressure margin (load-sensing)", "bar", h.maxMargin_Pa / 1e5, NAN, NAN, "",
         "the margin is p_s - p1 with p_s >= 14 bar; the rig's margin depends on its unstated load and pump dynamics"},
        both("harmonic", C::Absmc, [&](const Case& c) { return lsLane(c)->metrics.maxMargin_Pa / 1e5; }));
    const std::string trackReason =
        "the reference plant is the controller's own model (no noise, no deadband, exact velocity), "
        "so errors are far below the rig's; the non-ideal profile adds the model mismatch of MODEL.md "
        "section 7 but still no sensor noise, deadband or the rig's unstated load";
    add({"harmonic: ABSMC max |e| (load-sensing)", "mm", h.absmcMaxError_m * 1e3, NAN, NAN, "", trackReason},
        both("harmonic", C::Absmc, [&](const Case& c) { return lsLane(c)->metrics.maxAbsError_m * 1e3; }));
    add({"harmonic: ABSMC mean |e| (load-sensing)", "mm", h.absmcMeanError_m * 1e3, NAN, NAN, "", trackReason},
        both("harmonic", C::Absmc, [&](const Case& c) { return lsLane(c)->metrics.meanAbsError_m() * 1e3; }));
    const std::string smcReason =
        "the paper gives no SMC design; MODEL.md section 4 fixes a flow-matching SMC that, on the model it "
        "inverts and with exact or filtered signals, tracks almost exactly (" + trackReason + ")";
    add({"harmonic: SMC mean |e| (load-sensing)", "mm", h.smcMeanError_m * 1e3, NAN, NAN, "", smcReason},
        both("harmonic", C::Smc, [&](const Case& c) { return lsLane(c)->metrics.meanAbsError_m() * 1e3; }));
    add({"harmonic: SMC max |e| at the reference peaks", "mm", h.smcPeakError_m * 1e3, NAN, NAN, "", smcReason},
        both("harmonic", C::Smc, [&](const Case& c) { return lsLane(c)->metrics.maxAbsError_m * 1e3; }));
    add({"harmonic: PID mean |e| / ABSMC mean |e|", "1", NAN, NAN, NAN, "> 1 (PID worse)",
         "a ratio above 1 agrees; on the non-ideal plant ABSMC's model-based terms (filtered velocity, 5 % low "
         "flow gain, 4 ms spool lag) cost it more than the model-free PID loses"},
        {lsLane(get("harmonic", C::Pid, P::Reference))->metrics.meanAbsError_m() /
             lsLane(get("harmonic", C::Absmc, P::Reference))->metrics.meanAbsError_m(),
         lsLane(get("harmonic", C::Pid, P::Nonideal))->metrics.meanAbsError_m() /
             lsLane(get("harmonic", C::Absmc, P::Nonideal))->metrics.meanAbsError_m()});
    add({"alpha 0.7 vs 0.86: ABSMC mean |e| ratio", "1", NAN, NAN, NAN, "< 1 (slightly smaller error)",
         "a ratio below 1 agrees; in the reference model the valve keeps authority in reserve at both alphas"},
        {lsLane(get("harmonic-alpha-0.7", C::Absmc, P::Reference))->metrics.meanAbsError_m() /
             lsLane(get("harmonic", C::Absmc, P::Reference))->metrics.meanAbsError_m(),
         lsLane(get("harmonic-alpha-0.7", C::Absmc, P::Nonideal))->metrics.meanAbsError_m() /
             lsLane(get("harmonic", C::Absmc, P::Nonideal))->metrics.meanAbsError_m()});
    add({"alpha 0.7 vs 0.86: load-sensing energy ratio", "1", NAN, NAN, NAN, "> 1 (more energy)",
         "a ratio above 1 agrees; p_sd is mostly below the 14 bar margin, so alpha changes little"},
        {energy(get("harmonic-alpha-0.7", C::Absmc, P::Reference).result, SupplyKind::LoadSensing) /
             energy(get("harmonic", C::Absmc, P::Reference).result, SupplyKind::LoadSensing),
         energy(get("harmonic-alpha-0.7", C::Absmc, P::Nonideal).result, SupplyKind::LoadSensing) /
             energy(get("harmonic", C::Absmc, P::Nonideal).result, SupplyKind::LoadSensing)});
    add({"multistep: supply energy fixed", "kJ", m.fixed_J / 1e3, NAN, NAN, "", "p_fix Q_fix T by definition", 0.02},
        both("multistep", C::Absmc, [&](const Case& c) { return energy(c.result, SupplyKind::Fixed) / 1e3; }));
    add({"multistep: VSPC saving vs fixed", "%", 100 * m.savingVsFixed_vspc, NAN, NAN, "",
         "the simulated VSPC holds the 14 bar floor between moves: 1 - 14/45 = 69 % is its ceiling"},
        both("multistep", C::Absmc, [&](const Case& c) { return 100 * experiment::savingVsFixed(c.result, SupplyKind::Vspc); }));
    add({"multistep: load-sensing saving vs fixed", "%", 100 * m.savingVsFixed_loadSensing, NAN, NAN, "",
         "the pump delivers only what the valve draws; the rig also lost energy at rest to leakage and ripple"},
        both("multistep", C::Absmc, [&](const Case& c) { return 100 * experiment::savingVsFixed(c.result, SupplyKind::LoadSensing); }));
    add({"multistep: max pressure margin (load-sensing)", "bar", m.maxMargin_Pa / 1e5, NAN, NAN, "",
         "the margin is p_s - p1 with p_s >= p_m = 14 bar; the rig's 10 bar came with a load and pump "
         "dynamics the paper does not state"},
        both("multistep", C::Absmc, [&](const Case& c) { return lsLane(c)->metrics.maxMargin_Pa / 1e5; }));
    add({"multistep: p_s within 0.5 bar of 14 bar while p_sd < p_m", "%", 100.0, NAN, NAN, "",
         "p_s rises above p_m while the cylinder decelerates (the lag of the pump after p_sd falls)"},
        both("multistep", C::Absmc, [&](const Case& c) { return 100 * c.holdFraction; }));

    auto agrees = [](const Row& r, double v) {
        if (!std::isfinite(v)) return false;
        if (!r.paperText.empty()) {
            return r.paperText[0] == '>' ? v > 1.0 : v < 1.0;
        }
        return std::abs(v - r.paper) <= r.tolerance * std::abs(r.paper);
    };
    if (json) {
        nlohmann::json j;
        j["note"] = "paper figures (MODEL.md section 8) beside simulated ones; defaults only, nothing tuned";
        for (const auto& r : rows) {
            nlohmann::json o{{"figure", r.figure}, {"unit", r.unit}};
            o["paper"] = r.paperText.empty() ? nlohmann::json(r.paper) : nlohmann::json(r.paperText);
            o["reference"] = r.reference;
            o["nonideal"] = r.nonideal;
            o["agrees_reference"] = agrees(r, r.reference);
            o["agrees_nonideal"] = agrees(r, r.nonideal);
            if (!agrees(r, r.reference) || !agrees(r, r.nonideal)) o["reason"] = r.reason;
            j["figures"].push_back(o);
        }
        std::cout << j.dump(2) << '\n';
        return 0;
    }
    std::printf("%-52s %-5s %10s %10s %10s\n", "figure", "unit", "paper", "reference", "nonideal");
    for (const auto& r : rows) {
        char paper[32];
        if (r.paperText.empty()) std::snprintf(paper, sizeof paper, "%.2f", r.paper);
        else std::snprintf(paper, sizeof paper, "%s", r.paperText.substr(0, 3).c_str());
        const bool ok = agrees(r, r.reference) && agrees(r, r.nonideal);
        std::printf("%-52s %-5s %10s %10.3f %10.3f%s\n", r.figure.c_str(), r.unit.c_str(), paper, r.reference,
                    r.nonideal, ok ? "" : "  *");
        if (!ok) std::printf("    * %s\n", r.reason.c_str());
    }
    std::puts("(* differs by more than 15 % or contradicts the paper's claim; defaults only, nothing tuned)");
    return 0;
}

}  // namespace ehss::cli
