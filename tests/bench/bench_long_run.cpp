// Long-run memory benchmark of the GUI: the real MainWindow and LoopBridge (offscreen) run the
// harmonic reference for a long simulated time as fast as possible (speed 0), all three
// lanes at 1 kHz, the charts redrawn every batch as in the application. Every `--every`
// seconds of run time it prints the process's VmRSS and VmHWM and the samples the store
// keeps; at the end it times a redraw of the whole run and of zoomed windows (into the
// decimated past and into the full-resolution window), and checks that the store is
// bounded (SampleStore::maxKeptPerLane). Not a unit test: figures for the report.
//
//   bench_long_run [--duration S] [--every S] [--lanes 1|3]
//   --duration  simulated run time, default 28800 (8 h; at most 86400)
//   --every     RSS report interval in run time, default 1800 (30 min)
//   --lanes     3: fixed, VSPC and load sensing in lockstep (default); 1: load sensing only
//               (the lane of a hardware run, three times faster to simulate)
// The store runs with its default limits (SampleStore::Limits: a 2-minute window).
// Exit 1 if the run failed or a lane holds more than its bound.
#include <QApplication>
#include <QElapsedTimer>
#include <QSettings>
#include <QTemporaryDir>
#include <QTest>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ChartsPanel.h"
#include "ProcMemory.h"
#include "LoopBridge.h"
#include "MainWindow.h"

namespace {

double timedRedraw_ms(ehss::ui::ChartsPanel* charts) {
    QElapsedTimer t;
    t.start();
    charts->redraw();
    QCoreApplication::sendPostedEvents();
    return static_cast<double>(t.nsecsElapsed()) * 1e-6;
}

bool parse(const char* text, double lo, double hi, double& out) {
    char* end = nullptr;
    out = std::strtod(text, &end);
    return end != text && *end == '\0' && out >= lo && out <= hi;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace ehss;
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    double duration = 28800.0, every = 1800.0, lanes = 3.0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        bool ok = i + 1 < argc;
        if (ok && a == "--duration") ok = parse(argv[++i], 1.0, 86400.0, duration);
        else if (ok && a == "--every") ok = parse(argv[++i], 1.0, 86400.0, every);
        else if (ok && a == "--lanes") ok = parse(argv[++i], 1.0, 3.0, lanes) && (lanes == 1.0 || lanes == 3.0);
        else ok = false;
        if (!ok) {
            std::fprintf(stderr,
                         "usage: bench_long_run [--duration S (1..86400 s)] [--every S (1..86400 s)] [--lanes 1|3]\n");
            return 2;
        }
    }
    QTemporaryDir dir;
    QSettings settings(dir.filePath("bench.ini"), QSettings::IniFormat);
    ui::MainWindow w(&settings);
    w.resize(1280, 800);
    w.show();
    QTest::qWait(50);
    session::Setup s = w.currentSetup();
    s.experiment = {{"reference", {{"type", "builtin"}, {"id", "harmonic"}}}, {"duration_s", duration}};
    s.speed = 0.0;  // as fast as possible
    if (lanes == 1.0) s.supplies = {model::SupplyKind::LoadSensing};
    s.events.clear();
    if (!w.applySetup(s, "bench")) return 1;
    w.charts()->setViewMode(ui::ChartsPanel::ViewMode::Rolling);
    double rss = 0.0, hwm = 0.0;
    bench::processMemory_MB(rss, hwm);
    std::printf("before the run: VmRSS %.1f MB, VmHWM %.1f MB\n", rss, hwm);
    std::printf("%10s %10s %10s %10s %14s %12s\n", "run_t_s", "wall_s", "VmRSS_MB", "VmHWM_MB", "kept_samples",
                "history/lane");
    QElapsedTimer wall;
    wall.start();
    if (!w.startRun()) return 1;
    double next = every;
    const auto report = [&](double t) {
        bench::processMemory_MB(rss, hwm);
        const session::SampleStore& st = w.store();
        std::printf("%10.0f %10.1f %10.1f %10.1f %14zu %12zu\n", t, static_cast<double>(wall.elapsed()) * 1e-3, rss,
                    hwm, st.keptSamples(), st.laneCount() ? st.historyCount(0) : 0);
        std::fflush(stdout);
    };
    while (!w.bridge()->result()) {
        QTest::qWait(20);
        const double t = w.store().endTime_s();
        if (t >= next) {
            report(t);
            while (next <= t) next += every;
        }
    }
    report(w.store().endTime_s());
    const auto st = w.bridge()->status();
    const session::SampleStore& store = w.store();
    bool bounded = true;
    for (int l = 0; l < store.laneCount(); ++l) bounded = bounded && store.lane(l).size() <= store.maxKeptPerLane();
    std::printf("run: %.0f s simulated in %.1f s wall, %llu samples appended, %zu kept (bound %zu per lane), "
                "dropped by the ring %llu\n",
                st.simTime_s, static_cast<double>(wall.elapsed()) * 1e-3,
                static_cast<unsigned long long>(store.totalSamples()), store.keptSamples(), store.maxKeptPerLane(),
                static_cast<unsigned long long>(st.samplesDropped));
    // Responsiveness at the end: the whole run, an hour-long and a minute-long window in the
    // decimated past, and the last 20 s at full resolution (each the second of two redraws:
    // the first after a change of range rebuilds the decimator's columns).
    ui::ChartsPanel* charts = w.charts();
    charts->setViewMode(ui::ChartsPanel::ViewMode::WholeRun);
    timedRedraw_ms(charts);
    const double whole = timedRedraw_ms(charts);
    const auto zoom = [&](double lo, double hi) {
        charts->plot(0)->setXRange(lo, hi);
        charts->setViewMode(ui::ChartsPanel::ViewMode::Manual);
        const double first = timedRedraw_ms(charts);
        const double second = timedRedraw_ms(charts);
        std::printf("redraw [%.0f, %.0f] s: %.1f ms (first after the zoom %.1f ms), %d points on the position chart\n",
                    lo, hi, second, first, charts->pointCount(ui::ChartsPanel::kPosition, 0));
    };
    std::printf("redraw whole run: %.1f ms, %d points on the position chart\n", whole,
                charts->pointCount(ui::ChartsPanel::kPosition, 0));
    const double end = store.endTime_s();
    zoom(0.25 * end, 0.25 * end + 3600.0);
    zoom(0.5 * end, 0.5 * end + 60.0);
    zoom(end - 20.0, end);
    bench::processMemory_MB(rss, hwm);
    std::printf("{\"duration_s\": %.0f, \"rss_MB\": %.1f, \"hwm_MB\": %.1f, \"kept\": %zu, \"redraw_whole_ms\": %.1f, "
                "\"bounded\": %s}\n",
                duration, rss, hwm, store.keptSamples(), whole, bounded ? "true" : "false");
    w.setDiscardOnClose(true);
    w.close();
    return bounded ? 0 : 1;
}
