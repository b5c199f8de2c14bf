// The charts panel under the offscreen platform, fed by hand-made sample stores (no loop, no
// rig): run phases shaded (approach, tripped) on every chart and drawn behind the traces;
// a gap in the samples breaks the lines; the whole-run and rolling views include the approach
// at t < 0; the error chart plots e = x - x_d; round tick labels (the nice-ticks helper, and
// the labels the charts show); the overlay style is one no channel has, named by its label;
// chart export with both axis titles and a resolution factor.
// EHSS_SHOT_DIR=<dir> saves the grabbed panels there (to look at them).
#include <QDir>
#include <QGraphicsTextItem>
#include <QGraphicsWidget>
#include <QGraphicsView>
#include <QFile>
#include <QMouseEvent>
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

    // What Qt Charts draws, not only the categories asked for: in the main window at 1024x700
    // and at the default size, no axis label of a chart is "..." (Qt elides a label taller than
    // height / (n + 1) less its padding; the small charts used to show only ellipses).
    void noElidedAxisLabels_data() {
        QTest::addColumn<QSize>("size");
        QTest::newRow("1024x700") << QSize(1024, 700);
        QTest::newRow("1066x774") << QSize(1066, 774);
        QTest::newRow("1280x800") << QSize(1280, 800);
    }
    // The legend's own entries (QLegend, a graphics widget above them) are not axis labels.
    static bool inLegend(const QGraphicsItem* item) {
        for (const QGraphicsItem* p = item->parentItem(); p; p = p->parentItem()) {
            if (p->isWidget() && QString(static_cast<const QGraphicsWidget*>(p)->metaObject()->className()).contains("Legend")) {
                return true;
            }
        }
        return false;
    }
    void noElidedAxisLabels() {
        QFETCH(QSize, size);
        QTemporaryDir dir;
        QSettings settings(dir.filePath("settings.ini"), QSettings::IniFormat);
        ui::MainWindow w(&settings);
        w.setDiscardOnClose(true);
        w.resize(size);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        for (int pass = 0; pass < 2; ++pass) {  // the empty charts before a run, then a whole run
            if (pass == 1) {
                w.setSpeed(0.0);
                QVERIFY(w.startRun());
                QTRY_VERIFY_WITH_TIMEOUT(!w.bridge()->isActive(), 20000);
            }
            w.redrawNow();
            QCoreApplication::processEvents();
            for (int c = 0; c < ChartsPanel::kChartCount; ++c) {
                if (!w.charts()->plot(c)->widget()->isVisible()) continue;  // the residual chart (no twin)
                auto* view = qobject_cast<QGraphicsView*>(w.charts()->plot(c)->widget());
                QVERIFY(view && view->scene());
                int labels = 0;
                for (QGraphicsItem* item : view->scene()->items()) {
                    auto* text = dynamic_cast<QGraphicsTextItem*>(item);
                    if (!text || !text->isVisible() || inLegend(text)) continue;
                    const QString t = text->toPlainText();
                    QVERIFY2(!t.contains("...") && !t.contains(QChar(0x2026)),
                             qPrintable(QString("chart %1 at %2: '%3'").arg(c).arg(size.height()).arg(t)));
                    ++labels;
                }
                QVERIFY(labels >= 2);  // a value and a time label at least
            }
        }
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
        QCOMPARE(img.size(), p->widget()->size() * scale);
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
        QCOMPARE(QImage(dir.filePath("default.png")).size(), p->widget()->size());
        QVERIFY(!panel().exportChart(ChartsPanel::kPressure, dir.filePath("bad.png"), 0.0));
    }
};

QTEST_MAIN(TestCharts)
#include "tst_charts.moc"
