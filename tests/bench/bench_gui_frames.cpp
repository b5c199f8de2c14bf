// GUI frame benchmark: the main window at 1280x800 with every chart visible, streaming a
// harmonic run from the live loop (1 kHz, three lanes). Reports per run: GUI frame time
// (drain + decimate + redraw + paint of one batch) median / p99 / max, frames per second, GUI-thread CPU time,
// and samples produced by the loop vs drawn into the store (none may be lost), plus the
// loop's wake-up lateness, skipped ticks and overruns. Exit 1 if a sample was lost.
//
//   bench_gui_frames [--runs "SPEEDxSECONDS,..."] [--paint dirty|whole]
//   --runs    default "10x60,1x10"
//   --paint   what each frame paints, inside the measured time: "dirty" (default) delivers the
//             pending update request at once, so exactly the regions the application repaints
//             (charts, bars, status) are painted, as the event loop would right after; "whole"
//             repaints the entire window every frame (toolbar, panels and all: an upper bound)
// (offscreen platform unless QT_QPA_PLATFORM is set)
#include <QAbstractScrollArea>
#include <QApplication>
#include <QElapsedTimer>
#include <QSettings>
#include <QTemporaryDir>
#include <QTest>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "ChartsPanel.h"
#include "LoopBridge.h"
#include "MainWindow.h"

namespace {

double threadCpu_s() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const auto i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), p * static_cast<double>(v.size() - 1) + 0.5));
    return v[i];
}

// Counts paint events of one chart viewport, and frames in which it painted.
struct PaintCounter : QObject {
    int paints = 0;
    long frames = 0, framesWithChartPaint = 0;
    bool eventFilter(QObject*, QEvent* e) override {
        if (e->type() == QEvent::Paint) ++paints;
        return false;
    }
};

struct RunSpec {
    double speed;
    double seconds;
};

bool runOne(ehss::ui::MainWindow& w, const RunSpec& spec) {
    using namespace ehss;
    session::Setup s = w.currentSetup();
    s.experiment = {{"reference", {{"type", "builtin"}, {"id", "harmonic"}}}, {"duration_s", spec.seconds}};
    s.speed = spec.speed;
    s.events.clear();
    w.resetRun();
    if (!w.applySetup(s, "bench")) return false;
    w.charts()->setViewMode(ui::ChartsPanel::ViewMode::Rolling);
    QElapsedTimer wall;
    const double cpu0 = threadCpu_s();
    wall.start();
    if (!w.startRun()) return false;
    while (!w.bridge()->result()) QTest::qWait(5);
    const double wall_s = static_cast<double>(wall.nsecsElapsed()) * 1e-9;
    const double cpu_s = threadCpu_s() - cpu0;
    const auto st = w.bridge()->status();
    const auto& ft = w.bridge()->frameTimes();
    const std::uint64_t produced = st.samplesPushed + st.samplesDropped;
    const std::uint64_t drawn = w.store().totalSamples();
    std::printf("\n== %gx, %g s simulated, 1 kHz x %d lanes, window %dx%d ==\n", spec.speed, spec.seconds,
                w.store().laneCount(), w.width(), w.height());
    std::printf("wall time              %8.2f s   (real-time factor %.2f)\n", wall_s, st.simTime_s / wall_s);
    std::printf("GUI frames             %8zu     (%.1f frames/s)\n", ft.size(), static_cast<double>(ft.size()) / wall_s);
    std::printf("frame time median      %8.2f ms\n", percentile(ft, 0.5) * 1e3);
    std::printf("frame time p99         %8.2f ms\n", percentile(ft, 0.99) * 1e3);
    std::printf("frame time max         %8.2f ms\n", percentile(ft, 1.0) * 1e3);
    std::printf("GUI-thread CPU         %8.2f s    (%.0f %% of wall)\n", cpu_s, 100.0 * cpu_s / wall_s);
    std::printf("samples produced       %8llu\n", static_cast<unsigned long long>(produced));
    std::printf("samples in store       %8llu     (dropped by ring %llu)\n", static_cast<unsigned long long>(drawn),
                static_cast<unsigned long long>(st.samplesDropped));
    std::printf("ticks done+skipped     %8llu + %llu = %llu expected, overruns %llu\n",
                static_cast<unsigned long long>(st.ticksDone), static_cast<unsigned long long>(st.ticksSkipped),
                static_cast<unsigned long long>(st.ticksExpected), static_cast<unsigned long long>(st.overruns));
    std::printf("wake-up lateness       p50 %.0f us  p99 %.0f us  p99.9 %.0f us  max %.0f us\n", st.lateness.p50_s * 1e6,
                st.lateness.p99_s * 1e6, st.lateness.p999_s * 1e6, st.lateness.max_s * 1e6);
    std::printf("{\"speed\": %g, \"sim_s\": %g, \"wall_s\": %.3f, \"frames\": %zu, \"fps\": %.2f, \"frame_median_ms\": %.3f, "
                "\"frame_p99_ms\": %.3f, \"gui_cpu_s\": %.3f, \"produced\": %llu, \"stored\": %llu, \"dropped\": %llu, "
                "\"skipped\": %llu, \"late_p99_us\": %.1f}\n",
                spec.speed, spec.seconds, wall_s, ft.size(), static_cast<double>(ft.size()) / wall_s,
                percentile(ft, 0.5) * 1e3, percentile(ft, 0.99) * 1e3, cpu_s, static_cast<unsigned long long>(produced),
                static_cast<unsigned long long>(drawn), static_cast<unsigned long long>(st.samplesDropped),
                static_cast<unsigned long long>(st.ticksSkipped), st.lateness.p99_s * 1e6);
    std::fflush(stdout);
    return produced == drawn && st.samplesDropped == 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    std::string runs = "10x60,1x10";
    std::string paint = "dirty";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if ((a == "--runs" || a == "--paint") && i + 1 < argc) {
            (a == "--runs" ? runs : paint) = argv[++i];
        } else {
            std::fprintf(stderr, "usage: bench_gui_frames [--runs \"SPEEDxSECONDS,...\"] [--paint dirty|whole]\n");
            return 2;
        }
    }
    if (paint != "dirty" && paint != "whole") {
        std::fprintf(stderr, "bench_gui_frames: --paint '%s' must be dirty or whole\n", paint.c_str());
        return 2;
    }
    std::vector<RunSpec> specs;
    for (std::size_t pos = 0; pos < runs.size();) {
        const std::size_t comma = std::min(runs.find(',', pos), runs.size());
        const std::string item = runs.substr(pos, comma - pos);
        const std::size_t x = item.find('x');
        if (x == std::string::npos) {
            std::fprintf(stderr, "bench_gui_frames: --runs item '%s' must be SPEEDxSECONDS\n", item.c_str());
            return 2;
        }
        const std::string sp = item.substr(0, x), sec = item.substr(x + 1);
        char* end1 = nullptr;
        char* end2 = nullptr;
        const double speed = std::strtod(sp.c_str(), &end1), seconds = std::strtod(sec.c_str(), &end2);
        if (sp.empty() || sec.empty() || *end1 != '\0' || *end2 != '\0' || !(speed >= 0.1 && speed <= 10.0) ||
            !(seconds > 0.0 && seconds <= 3600.0)) {
            std::fprintf(stderr,
                         "bench_gui_frames: --runs item '%s': speed must be 0.1..10 (x real time) and "
                         "seconds 0..3600 (s of simulated time)\n",
                         item.c_str());
            return 2;
        }
        specs.push_back({speed, seconds});
        pos = comma + 1;
    }
    QTemporaryDir dir;
    QSettings settings(dir.filePath("bench.ini"), QSettings::IniFormat);
    ehss::ui::MainWindow w(&settings);
    w.resize(1280, 800);
    w.show();
    // Paint inside the measured frame (the app paints right after, from the event loop), so
    // the frame time is drain + decimate + hand-over + paint.
    const bool whole = paint == "whole";
    std::printf("painting %s per frame\n", whole ? "the whole window" : "the dirty regions");
    // Dirty: deliver the posted events (the chart scenes turn their changes into viewport
    // updates from a queued call) and then the window's update request, which paints exactly
    // the dirty regions. A paint counter on the position chart proves the paint is inside.
    PaintCounter counter;
    if (auto* view = w.findChild<QAbstractScrollArea*>("chart-position")) view->viewport()->installEventFilter(&counter);
    QObject::connect(w.bridge(), &ehss::ui::LoopBridge::batchArrived, &w, [&w, whole, &counter] {
        const int before = counter.paints;
        if (whole) {
            w.repaint();
        } else {
            QCoreApplication::sendPostedEvents();
            QEvent request(QEvent::UpdateRequest);
            QCoreApplication::sendEvent(&w, &request);
        }
        if (counter.paints > before) ++counter.framesWithChartPaint;
        ++counter.frames;
    });
    QTest::qWait(50);
    bool ok = true;
    for (const auto& s : specs) ok = runOne(w, s) && ok;
    std::printf("position chart painted inside %ld of %ld frames\n", counter.framesWithChartPaint, counter.frames);
    w.setDiscardOnClose(true);
    w.close();
    if (!ok) std::fprintf(stderr, "bench_gui_frames: samples were lost\n");
    return ok ? 0 : 1;
}
