// The charts panel under the offscreen platform, fed by hand-made sample stores (no loop, no
// rig): run phases shaded (approach, tripped) on every chart and drawn behind the traces;
// a gap in the samples breaks the lines; the whole-run and rolling views include the approach
// at t < 0; the error chart plots e = x - x_d; round tick labels (the nice-ticks helper, and
// the labels the charts show); the overlay style is one no channel has, named by its label;
// chart export with both axis titles and a resolution factor. In the main window at its first
// size and at 1024x700 (the issue "The GUI tells the truth", items 8 and 9): every shown value
// axis labels 4 or more round ticks, nothing drawn is elided (legends included), the operator's
// choice of charts is kept, and an exported image stands alone (1200 px wide at 1x, a title
// naming experiment, run, supply, alpha and date, no elided text).
// EHSS_SHOT_DIR=<dir> saves the grabbed panels and exported images there (to look at them).
#include <QDir>
#include <QGraphicsTextItem>
#include <QGraphicsWidget>
#include <QGraphicsView>
#include <QFile>
#include <QToolButton>
#include <QMenuBar>
#include <QMouseEvent>
#include <QRegularExpression>
#include <QScrollArea>
#include <QTemporaryDir>
#include <QSettings>
#include <QtTest>

#include <cmath>
#include <functional>

#include "ChartsPanel.h"
#include "MainWindow.h"
#include "LoopBridge.h"
#include "tst_charts_ticks.h"
#include "session/SampleStore.h"
#include "plot/NiceTicks.h"
#include "plot/Plot.h"

using namespace ehss;
using ui::ChartsPanel;

namespace {

// Appends samples of every lane at 1 kHz for t in [t0, t1), x and the flags from f.
void fill(session::SampleStore& store, double t0, double t1, const std::function<void(experiment::Sample&)>& f) {
    for (std::int64_t k = std::llround(t0 * 1e3); k < std::llround(t1 * 1e3); ++k) {
        for (int lane = 0; lane < store.laneCount(); ++lane) {
            experiment::Sample s;
            s.lane = lane;
            s.supply = store.laneSupply(lane);
            s.t_s = static_cast<double>(k) * 1e-3;
            s.xd_m = 0.02 + 0.01 * std::sin(s.t_s);
            s.x_m = s.xd_m + 1e-3;  // 1 mm ahead: e = x - x_d = +1 mm
            s.p1_Pa = 40e5 + 10e5 * std::sin(s.t_s);
            s.ps_Pa = 60e5;
            s.pumpFlow_m3_s = 1e-4;
            f(s);
            store.append(s);
        }
    }
}
void plain(experiment::Sample&) {}

QColor pixelAt(const QImage& img, QPoint p) { return img.pixelColor(p.x(), p.y()); }

bool elided(const QString& text) { return text.contains("...") || text.contains(QChar(0x2026)); }

// The size ehss-lab opens at on a screen large enough for it (MainWindow::restoreSettings: the
// window's natural size; 1160x776 under Xvfb at 1280x800).
QSize firstSize(const ui::MainWindow& w) { return w.sizeHint(); }

// Whether an item of a chart's scene belongs to its legend (a graphics widget above it).
bool inLegend(const QGraphicsItem* item) {
    for (const QGraphicsItem* p = item->parentItem(); p; p = p->parentItem()) {
        if (p->isWidget() && QString(static_cast<const QGraphicsWidget*>(p)->metaObject()->className()).contains("Legend")) {
            return true;
        }
    }
    return false;
}

// Pixels of the image within 40 levels per channel of colour c.
int countColour(const QImage& img, QColor c) {
    int n = 0;
    for (int y = 0; y < img.height(); ++y) {
        for (int x = 0; x < img.width(); ++x) {
            const QColor p = img.pixelColor(x, y);
            n += std::abs(p.red() - c.red()) <= 40 && std::abs(p.green() - c.green()) <= 40 &&
                 std::abs(p.blue() - c.blue()) <= 40;
        }
    }
    return n;
}

}  // namespace

class TestCharts : public QObject {
    Q_OBJECT
    std::unique_ptr<ChartsPanel> panel_;
    session::SampleStore store_;

    ChartsPanel& panel() { return *panel_; }
    void settle() {
        QTest::qWait(30);  // layout of the charts
        panel().redraw();
        QCoreApplication::processEvents();
        panel().redraw();
    }
    QImage grab(const char* name) {
        settle();
        const QImage img = panel().grab().toImage();
        const QString dir = qEnvironmentVariable("EHSS_SHOT_DIR");
        if (!dir.isEmpty()) img.save(QDir(dir).filePath(QString("%1.png").arg(name)));
        return img;
    }
    // Where value (t, y) of a chart is in the grabbed panel.
    QPoint inPanel(int chart, QPointF value) {
        ui::Plot* p = panel().plot(chart);
        return p->mouseTarget()->mapTo(&panel(), p->mapToWidget(value));
    }

    // The pointer moved over value (t, y) of a plot (the read-out follows it).
    static void hover(ui::Plot* p, QPointF value) {
        QWidget* view = p->mouseTarget();
        const QPoint at = p->mapToWidget(value);
        QMouseEvent move(QEvent::MouseMove, QPointF(at), view->mapToGlobal(QPointF(at)), Qt::NoButton, Qt::NoButton,
                         Qt::NoModifier);
        QApplication::sendEvent(view, &move);
    }

private slots:
    void init() {
        store_.setLanes({0, 1, 2});
        panel_ = std::make_unique<ChartsPanel>();
        panel_->resize(1100, 760);
        panel_->show();
        QVERIFY(QTest::qWaitForWindowExposed(panel_.get()));
        panel_->setShownSupply(2);
        panel_->setDuration(6.0);
    }
    void cleanup() { panel_.reset(); }

    void niceTicks_data() {
        QTest::addColumn<double>("lo");
        QTest::addColumn<double>("hi");
        QTest::addColumn<int>("target");
        QTest::addColumn<double>("step");
        QTest::addColumn<QStringList>("labels");
        QTest::newRow("tens-not-10.21") << 8.649 << 31.0 << 2 << 10.0 << QStringList{"10", "20", "30"};
        QTest::newRow("zero-exact-in-tenths") << -0.35 << 0.35 << 7 << 0.1
                                              << QStringList{"-0.3", "-0.2", "-0.1", "0.0", "0.1", "0.2", "0.3"};
        QTest::newRow("approach-time-axis") << -2.3 << 9.7 << 6 << 2.0 << QStringList{"-2", "0", "2", "4", "6", "8"};
        QTest::newRow("fives") << 0.0 << 20.0 << 4 << 5.0 << QStringList{"0", "5", "10", "15", "20"};
        QTest::newRow("thousandths") << 0.0012 << 0.0061 << 5 << 0.001
                                     << QStringList{"0.002", "0.003", "0.004", "0.005", "0.006"};
        QTest::newRow("twenties-negative") << -95.0 << -21.0 << 4 << 20.0 << QStringList{"-80", "-60", "-40"};
        QTest::newRow("large") << 0.0 << 15000.0 << 3 << 5000.0 << QStringList{"0", "5000", "10000", "15000"};
        QTest::newRow("swapped-range") << 1.0 << 0.0 << 5 << 0.2
                                       << QStringList{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"};
        QTest::newRow("one-multiple-refined") << 1.5 << 2.9 << 1 << 0.5 << QStringList{"1.5", "2.0", "2.5"};
        QTest::newRow("empty-range") << 1.0 << 1.0 << 5 << 0.0 << QStringList{};
        QTest::newRow("not-finite") << 0.0 << qInf() << 5 << 0.0 << QStringList{};
    }
    void niceTicks() {
        QFETCH(double, lo);
        QFETCH(double, hi);
        QFETCH(int, target);
        QFETCH(double, step);
        QFETCH(QStringList, labels);
        const ui::NiceTicks t = ui::niceTicks(lo, hi, target);
        QCOMPARE(t.step, step);
        QCOMPARE(t.labels, labels);
        QCOMPARE(t.values.size(), t.labels.size());
        for (double v : t.values) {
            QVERIFY(v >= std::min(lo, hi) && v <= std::max(lo, hi));
            if (std::abs(v) < step / 2) QVERIFY(v == 0.0 && !std::signbit(v));  // exact, positive zero
        }
        // niceRange widens to ticks of the same step: the axis starts and ends on a label.
        double a = lo, b = hi;
        ui::niceRange(a, b, target);
        if (step > 0) {
            QVERIFY(a <= std::min(lo, hi) && b >= std::max(lo, hi));
            QCOMPARE(std::remainder(a, step) == 0.0 || std::abs(std::remainder(a, step)) < 1e-12 * step, true);
        }
    }
    void niceLabelNeverNegativeZero() {
        QCOMPARE(ui::niceLabel(-2.7755575615628914e-17, 1), QString("0.0"));
        QCOMPARE(ui::niceLabel(-0.0, 0), QString("0"));
        QCOMPARE(ui::niceLabel(-0.04, 1), QString("0.0"));
        QCOMPARE(ui::niceLabel(-0.06, 1), QString("-0.1"));
    }

    // Approach (t < 0) and a trip, on the shown lane: one band each, on every chart, drawn
    // light blue and light red behind the traces; outside them the plot area stays white.
    void runPhasesShaded() {
        fill(store_, -2.0, 0.0, [](experiment::Sample& s) { s.flags = experiment::kSampleApproach; });
        fill(store_, 0.0, 6.0, [](experiment::Sample& s) {
            if (s.t_s >= 3.0 && s.t_s < 4.0) s.flags = experiment::kSampleTripped;
        });
        panel().setStore(&store_);
        panel().setViewMode(ChartsPanel::ViewMode::WholeRun);
        const QImage img = grab("charts-phases");
        const QList<ui::PlotBand> bands = panel().bands();
        QCOMPARE(bands.size(), 2);
        QCOMPARE(bands[0].label, QString("approach"));
        QCOMPARE(bands[0].x0, -2.0);
        QCOMPARE(bands[0].x1, 0.0);
        QCOMPARE(bands[1].label, QString("tripped"));
        QCOMPARE(bands[1].x0, 3.0);
        QCOMPARE(bands[1].x1, 4.0);
        for (int c = 0; c < ChartsPanel::kChartCount; ++c) {
            ui::Plot* p = panel().plot(c);
            QCOMPARE(p->bands(), bands);
            if (!p->widget()->isVisible()) continue;  // the residual chart: a run with a twin only
            // Just under the top of the plot area (autoscale leaves it free of data), right of
            // the band labels and off the grid lines.
            const double y = p->yMax() - 0.05 * (p->yMax() - p->yMin());
            const QColor approach = pixelAt(img, inPanel(c, {-0.5, y}));
            const QColor tripped = pixelAt(img, inPanel(c, {3.75, y}));
            const QColor clear = pixelAt(img, inPanel(c, {1.7, y}));
            QVERIFY2(approach.blue() > approach.red() + 20 && approach.red() < 245,
                     qPrintable(QString("chart %1 approach %2").arg(c).arg(approach.name())));
            QVERIFY2(tripped.red() > tripped.blue() + 20 && tripped.blue() < 245,
                     qPrintable(QString("chart %1 tripped %2").arg(c).arg(tripped.name())));
            QVERIFY2(clear.red() > 245 && clear.green() > 245 && clear.blue() > 245,
                     qPrintable(QString("chart %1 outside %2").arg(c).arg(clear.name())));
        }
        // The read-out names the phase under the pointer.
        ui::Plot* err = panel().plot(ChartsPanel::kError);
        hover(err, {3.5, 1.0});
        QTRY_VERIFY(err->cursorText().contains("tripped"));
    }

    // Bands follow the store incrementally: a trip that is still going grows with the samples.
    void openTripBandGrows() {
        fill(store_, 0.0, 2.0, plain);
        fill(store_, 2.0, 2.5, [](experiment::Sample& s) { s.flags = experiment::kSampleTripped; });
        panel().setStore(&store_);
        panel().redraw();
        QCOMPARE(panel().bands().size(), 1);
        QVERIFY(std::abs(panel().bands()[0].x1 - 2.499) < 1e-9);
        fill(store_, 2.5, 3.0, [](experiment::Sample& s) { s.flags = experiment::kSampleTripped; });
        panel().redraw();
        QVERIFY(std::abs(panel().bands()[0].x1 - 2.999) < 1e-9);
        fill(store_, 3.0, 4.0, plain);
        panel().redraw();
        QCOMPARE(panel().bands()[0].x1, 3.0);
        // A cleared store (a new run) has none.
        store_.clear();
        panel().redraw();
        QVERIFY(panel().bands().isEmpty());
        for (int c = 0; c < ChartsPanel::kChartCount; ++c) QVERIFY(panel().plot(c)->bands().isEmpty());
    }

    // A communication loss (no samples for 1.5 s) breaks every line of the lane: two pieces,
    // none bridging the gap; a hold (t frozen, samples still coming) is no gap.
    void gapsBreakTheLines_data() {
        QTest::addColumn<double>("holeFrom");
        QTest::addColumn<double>("holeTo");
        QTest::addColumn<int>("pieces");
        QTest::newRow("comm-loss-1.5s") << 2.0 << 3.5 << 2;
        QTest::newRow("comm-loss-20ms") << 2.0 << 2.02 << 2;
        QTest::newRow("no-loss") << 9.0 << 9.0 << 1;
    }
    void gapsBreakTheLines() {
        QFETCH(double, holeFrom);
        QFETCH(double, holeTo);
        QFETCH(int, pieces);
        fill(store_, 0.0, holeFrom, plain);
        // A hold before the gap: 300 samples at the same t.
        for (int k = 0; k < 300; ++k) {
            for (int lane = 0; lane < 3; ++lane) {
                experiment::Sample s = *store_.last(lane);
                s.flags = experiment::kSampleHold;
                store_.append(s);
            }
        }
        fill(store_, holeTo, 6.0, plain);
        panel().setStore(&store_);
        panel().setViewMode(ChartsPanel::ViewMode::WholeRun);
        grab(pieces == 1 ? "charts-no-gap" : "charts-gap");
        for (int c = 0; c < ChartsPanel::kChartCount; ++c) {
            ui::Plot* p = panel().plot(c);
            for (int t = 0; t < p->traceCount(); ++t) {
                if (p->pointCount(t) == 0) continue;  // the overlay traces (no overlay)
                QCOMPARE(p->segmentCount(t), pieces);
            }
        }
        // In the rolling view too (the gap inside the window).
        panel().setViewMode(ChartsPanel::ViewMode::Rolling);
        settle();
        QCOMPARE(panel().plot(ChartsPanel::kPressure)->segmentCount(0), pieces);
    }

    // The approach (t < 0) is in view: the whole run starts at its first sample, the rolling
    // window while it lasts too; a run without approach starts at 0 as before.
    void viewsIncludeTheApproach() {
        fill(store_, -3.25, -1.0, [](experiment::Sample& s) { s.flags = experiment::kSampleApproach; });
        panel().setStore(&store_);
        panel().setViewMode(ChartsPanel::ViewMode::Rolling);
        ui::Plot* p = panel().plot(ChartsPanel::kPosition);
        QCOMPARE(p->xMin(), -3.25);
        QCOMPARE(p->xMax(), -3.25 + 20.0);
        panel().setWindow(1.0);
        QCOMPARE(p->xMax(), store_.last(2)->t_s);  // follows the live edge at t < 0
        fill(store_, -1.0, 0.0, [](experiment::Sample& s) { s.flags = experiment::kSampleApproach; });
        fill(store_, 0.0, 2.0, plain);
        panel().setViewMode(ChartsPanel::ViewMode::WholeRun);
        QCOMPARE(p->xMin(), -3.25);
        QCOMPARE(p->xMax(), 6.0);
        QVERIFY(p->pointCount(1) > 0);
        settle();
        const QStringList t = p->tickLabels(Qt::Horizontal);
        QVERIFY2(t.contains("0") && niceStepOf(t) > 0, qPrintable(t.join(' ')));
        store_.clear();
        store_.setLanes({0, 1, 2});
        fill(store_, 0.0, 1.0, plain);
        panel().redraw();
        QCOMPARE(p->xMin(), 0.0);
    }

    // e = x - x_d: x runs 1 mm above x_d, so the error chart and its read-out show +1 mm.
    void errorIsXMinusXd() {
        fill(store_, 0.0, 4.0, plain);
        panel().setStore(&store_);
        panel().setViewMode(ChartsPanel::ViewMode::WholeRun);
        settle();
        ui::Plot* err = panel().plot(ChartsPanel::kError);
        QVERIFY2(err->yMin() > 0.0 && err->yMax() > 1.0, qPrintable(QString("%1 .. %2").arg(err->yMin()).arg(err->yMax())));
        hover(err, {2.0, 1.0});
        QTRY_VERIFY2(err->cursorText().contains("e = 1 mm"), qPrintable(err->cursorText()));
    }

    // Equal values whose difference rounds to 5.6e-14 mm read out as 0, not "5.5511e-14".
    void readOutWritesZero() {
        fill(store_, 0.0, 2.0, [](experiment::Sample& s) {
            s.x_m = 0.1 + 0.2;
            s.xd_m = 0.3;
        });
        QVERIFY(ui::displayGetter(experiment::SignalId::TrackingError)(*store_.last(2)) != 0.0);  // the case in point
        panel().setStore(&store_);
        panel().setViewMode(ChartsPanel::ViewMode::WholeRun);
        settle();
        ui::Plot* err = panel().plot(ChartsPanel::kError);
        hover(err, {1.0, 0.0});
        QTRY_VERIFY2(err->cursorText().contains("e = 0 mm"), qPrintable(err->cursorText()));
        QVERIFY(!err->cursorText().contains("e-"));
    }

    // Every axis of every chart is labelled with round numbers of a 1-2-5 step: positions of
    // 8.6 .. 31 mm give 10, 15, 20 ... (never 8.649), the time axis 0, 1, 2 ...
    void tickLabelsAreRound_data() {
        QTest::addColumn<QSize>("size");
        QTest::newRow("1100x760") << QSize(1100, 760);
        QTest::newRow("1024x700-window") << QSize(900, 560);
    }
    void tickLabelsAreRound() {
        QFETCH(QSize, size);
        panel().resize(size);
        fill(store_, 0.0, 6.0, [](experiment::Sample& s) {
            s.x_m = (8.649 + (31.0 - 8.649) * s.t_s / 6.0) * 1e-3;
            s.xd_m = s.x_m;
            s.p1_Pa = 3.7e5 * s.t_s - 2e5;  // crosses zero: "0", not "-2.776e-17" or "-0.0"
        });
        panel().setStore(&store_);
        panel().setViewMode(ChartsPanel::ViewMode::WholeRun);
        grab(size.width() > 1000 ? "charts-ticks-large" : "charts-ticks-small");
        for (int c = 0; c < ChartsPanel::kChartCount; ++c) {
            if (!panel().plot(c)->widget()->isVisible()) continue;  // the residual chart (no twin)
            for (Qt::Orientation o : {Qt::Horizontal, Qt::Vertical}) {
                const QStringList labels = panel().plot(c)->tickLabels(o);
                QVERIFY2(labels.size() >= 2 && niceStepOf(labels) > 0,
                         qPrintable(QString("chart %1: %2").arg(c).arg(labels.join(" | "))));
            }
        }
        const QStringList p = panel().plot(ChartsPanel::kPressure)->tickLabels(Qt::Vertical);
        QVERIFY2(p.contains("0"), qPrintable(p.join(' ')));
        const QStringList x = panel().plot(ChartsPanel::kPosition)->tickLabels(Qt::Vertical);
        QVERIFY2(!x.contains("8.649") && x.contains("20"), qPrintable(x.join(' ')));
    }

    // Round ticks that fit whatever the data: the range is widened just enough that 4 to `most`
    // ticks of one 1-2-5 step fall in it (the data keep half the height at worst).
    void fitRangeGivesFourRoundTicks() {
        std::uint32_t seed = 12345;
        auto uniform = [&seed](double a, double b) {
            seed = seed * 1664525u + 1013904223u;
            return a + (b - a) * (seed >> 8) / double(1u << 24);
        };
        for (int most = 4; most <= 8; ++most) {
            double worst = 1.0;
            for (int k = 0; k < 4000; ++k) {
                const double a = uniform(-200.0, 200.0);
                const double b = a + std::pow(10.0, uniform(-3.0, 3.0));
                double lo = a, hi = b;
                ui::fitRange(lo, hi, 4, most);
                const ui::NiceTicks t = ui::boundedTicks(lo, hi, 4, most);
                const QString what = QString("data %1 .. %2, most %3 -> %4 .. %5: %6")
                                         .arg(a).arg(b).arg(most).arg(lo).arg(hi).arg(t.labels.join(' '));
                QVERIFY2(lo <= a && hi >= b, qPrintable(what));
                QVERIFY2(t.values.size() >= 4 && t.values.size() <= most && niceStepOf(t.labels) > 0, qPrintable(what));
                worst = std::min(worst, (b - a) / (hi - lo));
            }
            QVERIFY2(worst >= 0.5, qPrintable(QString("most %1: the data fill %2 of the axis").arg(most).arg(worst)));
        }
        // A fixed (zoomed) range: the coarsest step with 4 .. most ticks, else the finest with
        // at most `most` (none has 4 in [0, 1] with at most 5: 0, 0.5, 1).
        QCOMPARE(ui::boundedTicks(0.0, 1.0, 4, 6).labels, (QStringList{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"}));
        QCOMPARE(ui::boundedTicks(0.0, 1.0, 4, 5).labels, (QStringList{"0.0", "0.5", "1.0"}));
        QCOMPARE(ui::boundedTicks(-3.0, 17.0, 4, 8).labels, (QStringList{"0", "5", "10", "15"}));
        QCOMPARE(ui::boundedTicks(0.0, 1.0, 4, 0).values.size(), qsizetype{0});
        // A taller axis: the count nearest the target (about one per 60 px).
        QCOMPARE(ui::boundedTicks(0.0, 18.0, 4, 10, 10).labels, (QStringList{"0", "2", "4", "6", "8", "10", "12", "14", "16", "18"}));
        QCOMPARE(ui::boundedTicks(0.0, 18.0, 4, 10, 5).labels, (QStringList{"0", "5", "10", "15"}));
    }

    // What Qt Charts draws, not only the categories asked for, in the main window at the size it
    // opens at and at 1024x700 (and two more): every chart shown labels its value axis with 4
    // or more round ticks, and no text it draws is elided, legends included (each legend entry
    // in full, in the header row above the plot). Before a run, after one, and with an overlay
    // (longer legend entries).
    void valueAxesReadable_data() {
        QTest::addColumn<QSize>("size");
        QTest::newRow("first-size") << QSize();
        QTest::newRow("1024x700") << QSize(1024, 700);
        QTest::newRow("1066x774") << QSize(1066, 774);
        QTest::newRow("1280x800") << QSize(1280, 800);
    }
    void valueAxesReadable() {
        QFETCH(QSize, size);
        QTemporaryDir dir;
        QSettings settings(dir.filePath("settings.ini"), QSettings::IniFormat);
        ui::MainWindow w(&settings);
        w.setDiscardOnClose(true);
        if (!size.isValid()) size = firstSize(w);
        qInfo("window %dx%d", size.width(), size.height());
        w.resize(size);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QCOMPARE(w.size(), size);
        for (int pass = 0; pass < 3; ++pass) {  // the empty charts, a whole run, a run with an overlay
            if (pass > 0) {
                w.setSpeed(0.0);
                QVERIFY(w.startRun());
                QTRY_VERIFY_WITH_TIMEOUT(w.bridge()->result() != nullptr && !w.bridge()->isActive(), 30000);
            }
            if (pass == 2) QVERIFY(w.overlayRun(w.runs().at(0).id));
            QTest::qWait(20);
            w.redrawNow();
            QCoreApplication::processEvents();
            QCOMPARE(w.size(), size);  // the panel's bar (the overlay named in it) fits
            int shown = 0;
            for (int c = 0; c < ChartsPanel::kChartCount; ++c) {
                ui::Plot* p = w.charts()->plot(c);
                QCOMPARE(p->widget()->isVisible(), w.charts()->isChartShown(c));
                if (!w.charts()->isChartShown(c)) continue;  // the residual chart (no twin)
                ++shown;
                const QString where = QString("pass %1, chart %2 (%3x%4)").arg(pass).arg(c).arg(p->widget()->width()).arg(p->widget()->height());
                const QStringList ticks = p->tickLabels(Qt::Vertical);
                QVERIFY2(ticks.size() >= 4 && niceStepOf(ticks) > 0, qPrintable(where + ": " + ticks.join(" | ")));
                auto* view = qobject_cast<QGraphicsView*>(p->widget());
                QVERIFY(view && view->scene());
                QStringList legend;
                int labels = 0;
                const int plotTop = p->mapToWidget({p->xMin(), p->yMax()}).y();
                for (QGraphicsItem* item : view->scene()->items()) {
                    auto* text = dynamic_cast<QGraphicsTextItem*>(item);
                    if (!text || !text->isVisible()) continue;
                    const QString t = text->toPlainText();
                    QVERIFY2(!elided(t), qPrintable(QString("%1: '%2'").arg(where, t)));
                    if (inLegend(text)) {
                        legend.append(t);
                        const int bottom = view->mapFromScene(text->sceneBoundingRect().bottomLeft()).y();
                        QVERIFY2(bottom <= plotTop + 4, qPrintable(QString("%1: legend '%2' at %3, plot from %4").arg(where, t).arg(bottom).arg(plotTop)));
                    } else {
                        ++labels;
                    }
                }
                QVERIFY(labels >= 5);  // 4 value labels and a time label at least
                for (int t = 0; t < p->traceCount(); ++t) {
                    const ui::TraceStyle st = p->traceStyle(t);
                    if (!st.inLegend || p->pointCount(t) == 0) continue;  // hidden: overlay, twin
                    QVERIFY2(legend.contains(st.name), qPrintable(QString("%1: '%2' not in the legend %3").arg(where, st.name, legend.join(", "))));
                }
            }
            QCOMPARE(shown, ChartsPanel::kChartCount - 1);
        }
        // Two charts in view at once without scrolling at the first size.
        auto* scroll = w.findChild<QScrollArea*>("chartScroll");
        QVERIFY(scroll);
        const int rowHeight = w.charts()->plot(ChartsPanel::kPosition)->widget()->minimumHeight();
        qInfo("chart area %dx%d, %d column(s), chart minimum height %d", scroll->viewport()->width(),
              scroll->viewport()->height(), w.charts()->columns(), rowHeight);
        if (size == firstSize(w)) QVERIFY(scroll->viewport()->height() >= 2 * rowHeight);
        const QString shots = qEnvironmentVariable("EHSS_SHOT_DIR");
        if (!shots.isEmpty()) w.grab().save(QDir(shots).filePath(QString("window-%1x%2.png").arg(size.width()).arg(size.height())));
    }

    // The operator chooses the charts shown (View > Charts, or the panel's Charts button); the
    // others make room, and the choice is in the settings for the next window. The last chart
    // cannot be unticked. A chart not shown is exported all the same, with its data.
    void chartChoicePersists() {
        QTemporaryDir dir;
        QSettings settings(dir.filePath("settings.ini"), QSettings::IniFormat);
        auto w = std::make_unique<ui::MainWindow>(&settings);
        w->setDiscardOnClose(true);
        w->resize(1024, 700);
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        ChartsPanel* charts = w->charts();
        QCOMPARE(charts->shownCharts(), ChartsPanel::defaultShownCharts());
        // The same menu in the View menu and behind the panel's button.
        QMenu* menu = charts->chartMenu();
        bool inViewMenu = false;
        for (QAction* a : w->menuBar()->actions()) {
            if (a->menu()) {
                for (QAction* b : a->menu()->actions()) inViewMenu = inViewMenu || b->menu() == menu;
            }
        }
        QVERIFY(inViewMenu);
        QCOMPARE(w->findChild<QToolButton*>("chartButton")->menu(), menu);
        const int errorHeight = charts->plot(ChartsPanel::kError)->widget()->height();
        for (const char* name : {"showChart-position", "showChart-commands", "showChart-pump-flow"}) {
            QAction* a = menu->findChild<QAction*>(name);
            QVERIFY2(a && a->isChecked() && a->isEnabled(), name);
            a->trigger();
        }
        QCOMPARE(charts->shownCharts(), (QStringList{"tracking-error", "pressures", "twin-residuals"}));
        QVERIFY(!charts->plot(ChartsPanel::kPosition)->widget()->isVisible());
        QVERIFY(!charts->plot(ChartsPanel::kFlow)->widget()->isVisible());
        QCOMPARE(settings.value("charts/shown").toStringList(), charts->shownCharts());
        // The two left share the height: taller than before, both in view.
        QTRY_VERIFY(charts->plot(ChartsPanel::kError)->widget()->height() > errorHeight);
        auto* scroll = w->findChild<QScrollArea*>("chartScroll");
        QVERIFY(charts->plot(ChartsPanel::kError)->widget()->height() + charts->plot(ChartsPanel::kPressure)->widget()->height() <=
                scroll->viewport()->height());
        menu->findChild<QAction*>("showChart-tracking-error")->trigger();
        QVERIFY(!menu->findChild<QAction*>("showChart-pressures")->isEnabled());  // the last one
        QCOMPARE(charts->shownCharts(), (QStringList{"pressures", "twin-residuals"}));
        // A chart not shown: exported with its data (u_d in blue) after a run.
        w->setSpeed(0.0);
        QVERIFY(w->startRun());
        QTRY_VERIFY_WITH_TIMEOUT(w->bridge()->result() != nullptr && !w->bridge()->isActive(), 30000);
        const QString png = dir.filePath("commands.png");
        QVERIFY(w->exportChart(ChartsPanel::kCommand, png));
        const QImage img(png);
        QVERIFY(img.width() >= ChartsPanel::kExportWidthPx);
        QVERIFY2(countColour(img, QColor(0x1f, 0x77, 0xb4)) > 500, "no u_d line in the exported commands chart");
        QCOMPARE(charts->pointCount(ChartsPanel::kCommand, 0), 0);  // and not drawn on screen
        // The next window (the next start) shows the same charts.
        w.reset();
        ui::MainWindow w2(&settings);
        w2.setDiscardOnClose(true);
        QCOMPARE(w2.charts()->shownCharts(), (QStringList{"pressures", "twin-residuals"}));
        QVERIFY(!w2.charts()->chartMenu()->findChild<QAction*>("showChart-position")->isChecked());
        // A damaged choice (no chart of ours) falls back to the defaults.
        w2.charts()->setShownCharts({"no-such-chart"});
        QCOMPARE(w2.charts()->shownCharts(), ChartsPanel::defaultShownCharts());
    }

    // An exported image stands alone: 1200 px wide at 1x (not the chart's size on screen), a
    // title line naming the experiment, run, supply, alpha and date, both axis titles, 4 or
    // more value labels, and no text drawn elided; the chart on screen is as it was.
    void exportStandsAlone_data() {
        QTest::addColumn<int>("chart");
        for (int c = 0; c < ChartsPanel::kChartCount; ++c) {
            if (c != ChartsPanel::kResidual) QTest::newRow(qPrintable(ChartsPanel::chartName(c))) << c;
        }
    }
    void exportStandsAlone() {
        QFETCH(int, chart);
        QTemporaryDir dir;
        QSettings settings(dir.filePath("settings.ini"), QSettings::IniFormat);
        ui::MainWindow w(&settings);
        w.setDiscardOnClose(true);
        w.resize(1024, 700);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.setSpeed(0.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY_WITH_TIMEOUT(w.bridge()->result() != nullptr && !w.bridge()->isActive(), 30000);
        w.redrawNow();
        ui::Plot* p = w.charts()->plot(chart);
        const QSize onScreen = p->widget()->size();
        QVERIFY(onScreen.width() < ChartsPanel::kExportWidthPx);  // the case in point
        const QStringList ticksBefore = p->tickLabels(Qt::Vertical);
        const QString png = dir.filePath("chart.png");
        QVERIFY(w.exportChart(chart, png, 1.0));
        const QImage img(png);
        QCOMPARE(img.size(), QSize(ChartsPanel::kExportWidthPx, ChartsPanel::kExportWidthPx / 2));
        const QStringList texts = w.charts()->exportedTexts(chart);
        const QString shots = qEnvironmentVariable("EHSS_SHOT_DIR");
        if (!shots.isEmpty()) img.save(QDir(shots).filePath("export-" + ChartsPanel::chartName(chart) + ".png"));
        for (const QString& t : texts) QVERIFY2(!elided(t), qPrintable(QString("'%1' in %2").arg(t, texts.join(" | "))));
        QString title;
        for (const QString& t : texts) {
            if (t.startsWith(ChartsPanel::chartTitle(chart) + QString::fromUtf8(" — "))) title = t;
        }
        QVERIFY2(!title.isEmpty(), qPrintable(texts.join(" | ")));
        QVERIFY2(title.contains("harmonic") && title.contains("run 1") && title.contains("alpha = 0.86") &&
                     title.contains(QRegularExpression("\\d{4}-\\d{2}-\\d{2} \\d{2}:\\d{2}")),
                 qPrintable(title));
        QCOMPARE(title.contains("supply: Load sensing"), chart != ChartsPanel::kFlow);  // the flow chart: all
        QVERIFY(texts.contains("t [s]"));
        QVERIFY(texts.contains(ChartsPanel::valueTitle(chart)));
        int values = 0;
        for (const QString& t : texts) {
            bool number = false;
            t.toDouble(&number);
            values += number;
        }
        QVERIFY2(values >= 4 + 5, qPrintable(texts.join(" | ")));  // value and time labels
        // At 2x: twice the pixels of the same image.
        QVERIFY(w.exportChart(chart, dir.filePath("chart2.png"), 2.0));
        QCOMPARE(QImage(dir.filePath("chart2.png")).size(), img.size() * 2);
        // On screen as before: its title, size and ticks.
        QCoreApplication::processEvents();
        QCOMPARE(p->widget()->size(), onScreen);
        QCOMPARE(p->tickLabels(Qt::Vertical), ticksBefore);
        auto* view = qobject_cast<QGraphicsView*>(p->widget());
        bool titled = false;
        for (QGraphicsItem* item : view->scene()->items()) {
            if (auto* t = dynamic_cast<QGraphicsSimpleTextItem*>(item); t && t->isVisible()) {
                QVERIFY(!t->text().contains("run 1"));
                titled = titled || t->text() == ChartsPanel::chartTitle(chart);
            }
        }
        QVERIFY(titled);
    }

    // The overlay is drawn in a colour and dash no channel of any chart has, and its legend
    // entries carry the overlay's label (as does the read-out).
    void overlayStyleIsItsOwn() {
        fill(store_, 0.0, 3.0, plain);
        session::SampleStore other;
        other.setLanes({0, 1, 2});
        fill(other, 0.0, 3.0, [](experiment::Sample& s) { s.x_m += 2e-3; });
        panel().setStore(&store_);
        panel().setOverlay(&other, "alpha = 0.123456789 first");
        panel().setViewMode(ChartsPanel::ViewMode::WholeRun);
        settle();
        panel().setOverlay(&other, "alpha = 0.9");  // replaced while shown: the legend follows
        grab("charts-overlay");
        int overlays = 0;
        for (int c = 0; c < ChartsPanel::kChartCount; ++c) {
            ui::Plot* p = panel().plot(c);
            for (int t = 0; t < p->traceCount(); ++t) {
                const ui::TraceStyle o = p->traceStyle(t);
                if (!o.name.contains("alpha = 0.9")) continue;
                ++overlays;
                QVERIFY(p->pointCount(t) > 0);
                for (int d = 0; d < ChartsPanel::kChartCount; ++d) {
                    ui::Plot* q = panel().plot(d);
                    for (int u = 0; u < q->traceCount(); ++u) {
                        const ui::TraceStyle ch = q->traceStyle(u);
                        if (ch.name.contains("alpha = 0.9")) continue;
                        QVERIFY2(ch.style != o.style && ch.color.rgb() != o.color.rgb(),
                                 qPrintable(QString("overlay %1 looks like %2").arg(o.name, ch.name)));
                    }
                }
            }
        }
        QCOMPARE(overlays, 4);  // x, e, ps, u_d
        panel().setOverlay(nullptr, {});
        for (int t = 0; t < panel().plot(ChartsPanel::kPosition)->traceCount(); ++t) {
            QVERIFY(!panel().plot(ChartsPanel::kPosition)->traceStyle(t).name.contains("alpha"));
        }
    }

    // Export: both axis titles in the image though the screen leaves the time title out; a PNG
    // at 1, 2 and 4 device pixels per pixel; the chart on screen unchanged afterwards.
    void exportHasTitlesAndScale_data() {
        QTest::addColumn<double>("scale");
        QTest::newRow("x1") << 1.0;
        QTest::newRow("x2") << 2.0;
        QTest::newRow("x4") << 4.0;
    }
    void exportHasTitlesAndScale() {
        QFETCH(double, scale);
        fill(store_, 0.0, 3.0, plain);
        panel().setStore(&store_);
        panel().setViewMode(ChartsPanel::ViewMode::WholeRun);
        settle();
        QTemporaryDir dir;
        ui::Plot* p = panel().plot(ChartsPanel::kPressure);
        const int heightBefore = p->plotHeightPx();
        const QString png = dir.filePath("pressures.png");
        QVERIFY(panel().exportChart(ChartsPanel::kPressure, png, scale));
        const QImage img(png);
        const QSize image(ChartsPanel::kExportWidthPx, ChartsPanel::kExportWidthPx / 2);  // not the chart's on screen
        QCOMPARE(img.size(), image * scale);
        // The same picture as at scale 1, only finer: scaled back down it differs from the
        // 1x export by little more than antialiasing (a double-scaled render is far off).
        const QString one = dir.filePath("one.png");
        QVERIFY(panel().exportChart(ChartsPanel::kPressure, one, 1.0));
        const QImage a = QImage(one).convertToFormat(QImage::Format_RGB32);
        const QImage b = img.scaled(a.size(), Qt::IgnoreAspectRatio, Qt::SmoothTransformation)
                             .convertToFormat(QImage::Format_RGB32);
        double diff = 0.0;
        for (int y = 0; y < a.height(); ++y) {
            for (int x = 0; x < a.width(); ++x) {
                const QRgb u = a.pixel(x, y), v = b.pixel(x, y);
                diff += std::abs(qRed(u) - qRed(v)) + std::abs(qGreen(u) - qGreen(v)) + std::abs(qBlue(u) - qBlue(v));
            }
        }
        diff /= 3.0 * a.width() * a.height();
        QVERIFY2(diff < 6.0, qPrintable(QString("mean difference %1 of 255").arg(diff)));
        const QString shots = qEnvironmentVariable("EHSS_SHOT_DIR");
        if (!shots.isEmpty()) img.save(QDir(shots).filePath(QString("export-x%1.png").arg(scale)));
        const QString svg = dir.filePath("pressures.svg");
        QVERIFY(panel().exportChart(ChartsPanel::kPressure, svg, scale));
        QFile f(svg);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QByteArray text = f.readAll();
        QVERIFY2(text.contains("t [s]"), "time-axis title missing in the SVG");
        QVERIFY2(text.contains("pressure [bar]"), "value-axis title missing in the SVG");
        // Back on screen: no time title, so the plot area regains its height.
        QTRY_COMPARE(p->plotHeightPx(), heightBefore);
        QVERIFY(panel().exportChart(ChartsPanel::kPressure, dir.filePath("default.png")));  // scale 1
        QCOMPARE(QImage(dir.filePath("default.png")).size(), image);
        QVERIFY(!panel().exportChart(ChartsPanel::kPressure, dir.filePath("bad.png"), 0.0));
    }
};

QTEST_MAIN(TestCharts)
#include "tst_charts.moc"
