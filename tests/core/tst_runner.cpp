// The experiment runner on simulated backends: tracking, energy ordering, determinism,
// integrator agreement, parameter snapshots, solver failures and experiment files.
#include <QTemporaryDir>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "experiment/ExperimentRunner.h"
#include "experiment/RunReport.h"
#include "model/EmbeddedFiles.h"
#include "rig/SimulatedBackend.h"

using namespace ehss;
using experiment::RunnerConfig;
using model::SupplyKind;

namespace {

sim::IntegratorConfig rk4(int substeps = 5) {
    sim::IntegratorConfig c;
    c.kind = sim::IntegratorKind::Rk4;
    c.rk4Substeps = substeps;
    return c;
}

sim::IntegratorConfig cvode() {
    sim::IntegratorConfig c;
    c.kind = sim::IntegratorKind::Cvode;
    c.relTol = 1e-6;
    c.absTolFactor = 1e-6;
    return c;
}

RunnerConfig configFor(const std::string& id, control::ControllerKind k = control::ControllerKind::Absmc) {
    RunnerConfig c;
    c.experiment = experiment::makeBuiltinExperiment(id);
    c.controller = k;
    return c;
}

struct Counter : experiment::SampleSink {
    std::uint64_t samples = 0;
    std::uint64_t appliedTick = ~0ull;
    std::uint64_t appliedVersion = 0;
    void onSample(const experiment::Sample&) noexcept override { ++samples; }
    void onParametersApplied(std::uint64_t tick, double, std::uint64_t version) noexcept override {
        appliedTick = tick;
        appliedVersion = version;
    }
};

// A simulated plant whose read at one chosen tick waits 5 ms, as a hardware read does when its
// reply is slow: it integrates to t + 5 ms and stamps the measurement with that time.
class SlowReadBackend final : public rig::Backend {
public:
    SlowReadBackend(const rig::SimulatedBackendConfig& c, std::uint64_t slowRead) : sim_(c), slowRead_(slowRead) {}
    std::string name() const override { return "slow read"; }
    bool isSimulated() const override { return true; }
    rig::BackendState state() const override { return sim_.state(); }
    void activate() override { sim_.activate(); }
    void deactivate() override { sim_.deactivate(); }
    rig::IoStatus read(double t_s, model::Measurement& out) noexcept override {
        return sim_.read(reads_++ == slowRead_ ? t_s + kWait_s : t_s, out);
    }
    rig::IoStatus write(const model::ActuatorCommands& cmd) noexcept override { return sim_.write(cmd); }
    const char* lastError() const noexcept override { return sim_.lastError(); }
    static constexpr double kWait_s = 5e-3;

private:
    rig::SimulatedBackend sim_;
    std::uint64_t slowRead_;
    std::uint64_t reads_ = 0;
};

struct Recorder : experiment::SampleSink {
    std::vector<experiment::Sample> samples;
    void onSample(const experiment::Sample& s) noexcept override { samples.push_back(s); }
};

}  // namespace

class TestRunner : public QObject {
    Q_OBJECT
private slots:
    void suppliesOrderedByEnergy_data() {
        QTest::addColumn<QString>("id");
        for (const auto& id : experiment::builtinExperimentIds()) QTest::newRow(id.c_str()) << QString::fromStdString(id);
    }
    void suppliesOrderedByEnergy() {
        QFETCH(QString, id);
        const auto r = experiment::runSimulation(configFor(id.toStdString()), rk4());
        QVERIFY2(r.ok, r.error.c_str());
        const double ef = r.lane(SupplyKind::Fixed)->energy_J;
        const double ev = r.lane(SupplyKind::Vspc)->energy_J;
        const double el = r.lane(SupplyKind::LoadSensing)->energy_J;
        QVERIFY2(ef > ev && ev > el && el > 0, qPrintable(QString("%1 %2 %3").arg(ef).arg(ev).arg(el)));
        // the fixed pump delivers p_fix * Q_fix for the whole run
        const auto params = configFor(id.toStdString()).experiment.applyTo({});
        QVERIFY(std::abs(ef - params.get("supply.p_fix") * params.get("supply.q_fix") * r.duration_s) < 1e-6 * ef);
        QCOMPARE(r.paperFixed_J, ef);
    }

    // On the reference plant (plant = controller model) ABSMC tracks the harmonic within
    // a millimetre everywhere; the paper's rig measured 1.2 mm max (noise, deadband).
    void absmcTracksHarmonic() {
        const auto r = experiment::runSimulation(configFor("harmonic"), rk4());
        QVERIFY(r.ok);
        for (const auto& l : r.lanes) {
            QVERIFY2(l.metrics.maxAbsError_m < 1e-3, qPrintable(QString::number(l.metrics.maxAbsError_m)));
            QVERIFY(l.metrics.meanAbsError_m() < 0.2e-3);
            QCOMPARE(l.metrics.samples, r.ticks);
        }
        QCOMPARE(r.ticks, std::uint64_t(15000));
        // paper-style VSPC energy from the load-sensing run's ps trace is close to the VSPC
        // lane's own energy: both supplies follow the same p_sd, the LS one never below p_m.
        const double ev = r.lane(SupplyKind::Vspc)->energy_J;
        QVERIFY(std::abs(r.paperVspc_J - ev) < 0.02 * ev);
    }

    void controllersAllTrack_data() {
        QTest::addColumn<int>("kind");
        QTest::newRow("smc") << int(control::ControllerKind::Smc);
        QTest::newRow("pid") << int(control::ControllerKind::Pid);
    }
    void controllersAllTrack() {
        QFETCH(int, kind);
        const auto r = experiment::runSimulation(configFor("harmonic", control::ControllerKind(kind)), rk4());
        QVERIFY(r.ok);
        for (const auto& l : r.lanes) QVERIFY(l.metrics.maxAbsError_m < 2e-3);
    }

    void lateMeasurementIsWorkedAtItsOwnTime() {
        // The tick at 1.000 s gets a measurement of 1.005 s: the sample, the reference and the
        // controller's step all take 1.005 s, so the late reply is no tracking error.
        auto cfg = configFor("harmonic");
        cfg.supplies = {SupplyKind::LoadSensing};
        cfg.experiment.duration_s = 1.1;
        rig::SimulatedBackendConfig bc;
        bc.params = cfg.experiment.applyTo(cfg.params);
        bc.integrator = rk4();
        bc.initialPosition_m = cfg.experiment.reference->evaluate(0.0).position_m;
        std::vector<std::unique_ptr<rig::Backend>> backends;
        const std::uint64_t slowTick = 1000;
        backends.push_back(std::make_unique<SlowReadBackend>(bc, slowTick + 1));  // start() reads once
        experiment::ExperimentRunner runner(cfg, std::move(backends));
        Recorder rec;
        runner.addSink(&rec);
        runner.start();
        experiment::TickStatus st = experiment::TickStatus::Running;
        // As a live loop does after a long tick: the clock goes on from the late time.
        auto tickAt = [&](std::uint64_t k) {
            return runner.tickTime(k) + (k > slowTick ? SlowReadBackend::kWait_s : 0.0);
        };
        for (std::uint64_t k = 0; st == experiment::TickStatus::Running; ++k) st = runner.tick(tickAt(k));
        const auto res = runner.finish();
        QVERIFY(res.ok);
        QVERIFY(rec.samples.size() > slowTick + 1);
        const experiment::Sample& late = rec.samples[slowTick];
        QCOMPARE(late.tick, slowTick);
        QCOMPARE(late.t_s, runner.tickTime(slowTick) + SlowReadBackend::kWait_s);
        QCOMPARE(late.xd_m, cfg.experiment.reference->evaluate(late.t_s).position_m);
        // Tracking at the late tick is as good as the tick before (~0.01 mm), where working it at
        // the wake-up time would show the reference's 5 ms of travel (~0.9 mm) as an error.
        const double eLate = std::fabs(late.xd_m - late.x_m);
        const double eBefore = std::fabs(rec.samples[slowTick - 1].xd_m - rec.samples[slowTick - 1].x_m);
        const double travel = std::fabs(cfg.experiment.reference->evaluate(late.t_s).position_m -
                                        cfg.experiment.reference->evaluate(runner.tickTime(slowTick)).position_m);
        qInfo("error at the late tick %.4f mm (tick before %.4f mm); 5 ms of reference travel %.4f mm", eLate * 1e3,
              eBefore * 1e3, travel * 1e3);
        QVERIFY(eLate < eBefore + 0.2 * travel);
        // The next tick works at its own time again.
        QCOMPARE(rec.samples[slowTick + 1].t_s, tickAt(slowTick + 1));
    }

    void deterministic() {
        const auto a = experiment::runSimulation(configFor("multistep"), rk4());
        const auto b = experiment::runSimulation(configFor("multistep"), rk4());
        for (std::size_t i = 0; i < a.lanes.size(); ++i) {
            QCOMPARE(a.lanes[i].energy_J, b.lanes[i].energy_J);  // bit-identical
            QCOMPARE(a.lanes[i].metrics.sumSqError_m2, b.lanes[i].metrics.sumSqError_m2);
            QCOMPARE(a.lanes[i].metrics.maxMargin_Pa, b.lanes[i].metrics.maxMargin_Pa);
        }
    }

    void rk4AndCvodeAgree() {
        const auto a = experiment::runSimulation(configFor("harmonic"), rk4(10));
        const auto b = experiment::runSimulation(configFor("harmonic"), cvode());
        QVERIFY(a.ok && b.ok);
        for (const auto& la : a.lanes) {
            const auto* lb = b.lane(la.supply);
            // energies: 0.5 % (bench shows < 1e-3 between modes)
            QVERIFY2(std::abs(la.energy_J - lb->energy_J) < 5e-3 * lb->energy_J,
                     qPrintable(QString("%1 vs %2").arg(la.energy_J).arg(lb->energy_J)));
            // mean error: 5 %; the max error is a brief spike at the flow reversals and more
            // sensitive, 15 %
            QVERIFY(std::abs(la.metrics.meanAbsError_m() - lb->metrics.meanAbsError_m()) <
                    0.05 * lb->metrics.meanAbsError_m());
            QVERIFY(std::abs(la.metrics.maxAbsError_m - lb->metrics.maxAbsError_m) <
                    0.15 * lb->metrics.maxAbsError_m);
        }
    }

    void parameterSnapshotAppliesAtNextTick() {
        auto cfg = configFor("harmonic");
        cfg.supplies = {SupplyKind::LoadSensing};
        const auto params = cfg.experiment.applyTo({});
        std::vector<std::unique_ptr<rig::Backend>> backends;
        rig::SimulatedBackendConfig bc;
        bc.params = params;
        bc.supply = SupplyKind::LoadSensing;
        bc.integrator = rk4();
        bc.initialPosition_m = cfg.experiment.reference->evaluate(0).position_m;
        backends.push_back(std::make_unique<rig::SimulatedBackend>(bc));
        experiment::ExperimentRunner runner(cfg, std::move(backends));
        Counter counter;
        runner.addSink(&counter);
        runner.start();
        for (int k = 0; k < 100; ++k) runner.tick(runner.tickTime(k));
        auto next = runner.activeParameters();
        next.set("vspc.alpha", 0.5);
        runner.submitParameters(next);
        QCOMPARE(runner.appliedParameterVersion(), std::uint64_t(0));
        runner.tick(runner.tickTime(100));
        QCOMPARE(runner.appliedParameterVersion(), std::uint64_t(1));
        QCOMPARE(counter.appliedTick, std::uint64_t(100));
        QCOMPARE(runner.activeParameters().get("vspc.alpha"), 0.5);
        QCOMPARE(counter.samples, std::uint64_t(101));
    }

    // A solver that gives up (here CVODE allowed one internal step per call) must end the run
    // with an error that says where, not hang or crash, and keep what was recorded.
    void solverFailureEndsRunWithLocation() {
        auto ic = cvode();
        ic.maxStepsPerCall = 1;
        const auto r = experiment::runSimulation(configFor("harmonic"), ic);
        QVERIFY(!r.ok);
        QVERIFY2(QString::fromStdString(r.error).contains("t = "), r.error.c_str());
        QVERIFY2(QString::fromStdString(r.error).contains("CV_TOO_MUCH_WORK"), r.error.c_str());
        QVERIFY(r.ticks < 15000);
        const auto j = experiment::toJson(r);
        QCOMPARE(j["ok"].get<bool>(), false);
    }

    void jsonReportHasTheDocumentedKeys() {
        auto cfg = configFor("harmonic");
        const auto r = experiment::runSimulation(cfg, rk4());
        const auto j = experiment::toJson(r, &cfg.experiment);
        for (const char* k : {"experiment", "controller", "alpha", "duration_s", "wall_time_s", "supplies",
                              "paper_style", "saving_vs_fixed", "solver"}) {
            QVERIFY2(j.contains(k), k);
        }
        for (const char* s : {"fixed", "vspc", "load_sensing"}) {
            for (const char* k : {"energy_J", "max_abs_error_m", "mean_abs_error_m", "rms_error_m",
                                  "max_pressure_margin_Pa", "peak_pump_flow_m3_per_s"}) {
                QVERIFY2(j["supplies"][s].contains(k), k);
            }
        }
        QVERIFY(j["saving_vs_fixed"]["load_sensing"].get<double>() > j["saving_vs_fixed"]["vspc"].get<double>());
        QVERIFY(j["solver"]["rhs_evals"].get<long>() > 0);
        QCOMPARE(j["alpha"].get<double>(), 0.86);
    }

    // The built-ins are the shipped files, compiled in byte for byte (no copy in code).
    void builtinsAreTheShippedFiles() {
        const auto names = model::embeddedFileNames();
        QVERIFY(!model::embeddedFile("register-maps/virtual-rig.json").empty());
        for (const auto& id : experiment::builtinExperimentIds()) {
            const std::string name = "experiments/" + id + ".json";
            QVERIFY2(std::find(names.begin(), names.end(), name) != names.end(), name.c_str());
            QCOMPARE(experiment::makeBuiltinExperiment(id).id, id);
        }
        for (const auto& name : names) {
            std::ifstream in(std::string(EHSS_SOURCE_DIR) + "/resources/" + std::string(name), std::ios::binary);
            QVERIFY2(in, std::string(name).c_str());
            std::ostringstream text;
            text << in.rdbuf();
            QVERIFY2(text.str() == model::embeddedFile(name), std::string(name).c_str());
        }
        QVERIFY(model::embeddedFile("experiments/none.json").empty());
        // The paper's figures stay with the built-ins that reproduce a figure.
        QVERIFY(experiment::makeBuiltinExperiment("harmonic").paper.has_value());
        QVERIFY(!experiment::makeBuiltinExperiment("alpha-study").paper.has_value());
    }

    // The one saving rule: 1 - E / E_ref; NaN without a positive, finite reference.
    void savingRule_data() {
        QTest::addColumn<double>("energy");
        QTest::addColumn<double>("reference");
        QTest::addColumn<double>("expected");  // NaN: no saving defined
        const double nan = std::nan("");
        QTest::newRow("a quarter saved") << 15.0 << 20.0 << 0.25;
        QTest::newRow("more used") << 30.0 << 20.0 << -0.5;
        QTest::newRow("nothing used") << 0.0 << 20.0 << 1.0;
        QTest::newRow("zero reference") << 5.0 << 0.0 << nan;
        QTest::newRow("negative reference") << 5.0 << -1.0 << nan;
        QTest::newRow("nan energy") << nan << 20.0 << nan;
        QTest::newRow("infinite reference") << 5.0 << std::numeric_limits<double>::infinity() << nan;
    }
    void savingRule() {
        QFETCH(double, energy);
        QFETCH(double, reference);
        QFETCH(double, expected);
        const double s = experiment::saving(energy, reference);
        if (std::isnan(expected)) QVERIFY2(std::isnan(s), std::to_string(s).c_str());
        else QCOMPARE(s, expected);
    }

    void experimentFiles_data() {
        QTest::addColumn<QString>("json");
        QTest::addColumn<QString>("error");
        QTest::newRow("ok ramp") << R"({"reference": {"type": "ramp", "start_m": 0.05, "end_m": 0.3}, "parameters": {"vspc.alpha": 0.8}})" << "";
        QTest::newRow("unknown key") << R"({"reference": {"type": "harmonic"}, "colour": 1})" << "unknown key 'colour'";
        QTest::newRow("no reference") << R"({"duration_s": 3})" << "'reference' object is required";
        QTest::newRow("bad type") << R"({"reference": {"type": "sawtooth"}})" << "unknown type 'sawtooth'";
        QTest::newRow("bad move") << R"({"reference": {"type": "steps", "moves": [[1, 1]]}})" << "moves[0] must be [start_s, duration_s, target_m]";
        QTest::newRow("bad duration") << R"({"reference": {"type": "harmonic"}, "duration_s": -1})" << "duration_s = -1 s: must be > 0";
        QTest::newRow("bad parameter") << R"({"reference": {"type": "harmonic"}, "parameters": {"vspc.alpha": 3}})" << "'vspc.alpha' = 3 is out of range";
        QTest::newRow("missing csv") << R"({"reference": {"type": "csv", "file": "nope.csv"}})" << "nope.csv";
    }
    void experimentFiles() {
        QFETCH(QString, json);
        QFETCH(QString, error);
        try {
            const auto e = experiment::experimentFromJson(nlohmann::json::parse(json.toStdString()), "x.json", "/nonexistent");
            QVERIFY2(error.isEmpty(), "expected an error");
            QVERIFY(e.duration_s > 0);
            QCOMPARE(e.applyTo({}).get("vspc.alpha"), 0.8);
        } catch (const std::invalid_argument& ex) {
            QVERIFY2(!error.isEmpty() && QString(ex.what()).contains(error), ex.what());
        }
    }
};

QTEST_GUILESS_MAIN(TestRunner)
#include "tst_runner.moc"
