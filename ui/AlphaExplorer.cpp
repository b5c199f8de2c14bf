#include "AlphaExplorer.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFrame>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMetaObject>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "Channels.h"
#include "control/Controller.h"
#include "experiment/WorkerPool.h"
#include "model/PlantProfile.h"
#include "plot/Plot.h"

namespace ehss::ui {

namespace {
constexpr double kKJ = 1e-3;  // J -> kJ
// Loaded run: a black ring; overlay run: a grey diamond outline (the charts' overlay grey).
const QColor kLoadedInk(0x11, 0x11, 0x11);
const QColor kOverlayInk(0x20, 0x20, 0x20, 150);
MarkerShape supplyMarker(int supply) { return supply == 1 ? MarkerShape::Circle : MarkerShape::Square; }
// Smallest axis spans: tracking error twice the smallest cost (a spread below it fills at most
// half the axis), margin 1 bar, energy 0.1 kJ (the relative span of AlphaExplorer::
// readableRange takes over for any real run).
constexpr double kMinErrorSpan_mm = 2.0 * AlphaExplorer::kMinCostSpread_m * kMm;
constexpr double kMinMarginSpan_bar = 1.0;
constexpr double kMinEnergySpan_kJ = 0.1;
}  // namespace

QString AlphaExplorer::alphaText(double alpha) { return QString::number(alpha, 'g', 3); }

experiment::RunnerConfig AlphaExplorer::withAlpha(experiment::RunnerConfig c, double alpha) {
    // The experiment's own alpha override would win over the set: drop it for the sweep.
    auto& o = c.experiment.overrides;
    o.erase(std::remove_if(o.begin(), o.end(), [](const auto& kv) { return kv.first == "vspc.alpha"; }), o.end());
    c.params.set("vspc.alpha", alpha);
    return c;
}

AlphaExplorer::AlphaExplorer(QWidget* parent) : QWidget(parent) {
    setObjectName("alphaExplorer");
    auto mk = [](const char* name, double v) {
        auto* b = new QDoubleSpinBox;
        b->setObjectName(name);
        b->setDecimals(3);
        b->setRange(0.01, 1.0);
        b->setSingleStep(0.01);
        b->setValue(v);
        return b;
    };
    from_ = mk("alphaFrom", 0.5);
    to_ = mk("alphaTo", 1.0);
    step_ = mk("alphaStep", 0.05);
    step_->setRange(0.001, 1.0);
    run_ = new QPushButton(tr("Sweep"));
    run_->setObjectName("alphaRun");
    cancelButton_ = new QPushButton(tr("Cancel"));
    cancelButton_->setObjectName("alphaCancel");
    cancelButton_->setEnabled(false);
    progress_ = new QProgressBar;
    progress_->setObjectName("alphaProgress");
    progress_->setRange(0, 1);
    progress_->setValue(0);
    message_ = new QLabel;
    message_->setObjectName("alphaMessage");
    message_->setWordWrap(true);
    overlay_ = new QCheckBox(tr("click loads as overlay"));
    overlay_->setObjectName("alphaOverlay");

    auto* form = new QHBoxLayout;
    form->addWidget(new QLabel(tr("alpha from")));
    form->addWidget(from_);
    form->addWidget(new QLabel(tr("to")));
    form->addWidget(to_);
    form->addWidget(new QLabel(tr("step")));
    form->addWidget(step_);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(run_);
    buttons->addWidget(cancelButton_);
    buttons->addWidget(progress_, 1);

    loadedLabel_ = new QLabel;
    loadedLabel_->setObjectName("alphaLoaded");
    loadedLabel_->setWordWrap(true);

    // The verdict of a finished sweep: a framed note, the offer of alpha-study beside it.
    auto* verdictFrame = new QFrame;
    verdictFrame->setObjectName("alphaVerdict");
    verdictFrame->setFrameShape(QFrame::StyledPanel);
    verdictFrame->setStyleSheet("#alphaVerdict { background: #fdf6e3; border: 1px solid #d9c48f; border-radius: 3px; }");
    costNote_ = new QLabel;
    costNote_->setObjectName("alphaCostNote");
    costNote_->setWordWrap(true);
    costNote_->setTextFormat(Qt::RichText);
    offerStudy_ = new QPushButton(tr("Sweep %1").arg(QString::fromLatin1(kStudyExperiment)));
    offerStudy_->setObjectName("alphaOfferStudy");
    offerStudy_->setToolTip(tr("Select the %1 experiment (non-ideal plant) and sweep the same alpha range")
                                .arg(QString::fromLatin1(kStudyExperiment)));
    auto* verdictLayout = new QHBoxLayout(verdictFrame);  // the offer beside the note: one row less
    verdictLayout->setContentsMargins(8, 6, 8, 6);
    verdictLayout->addWidget(costNote_, 1);
    verdictLayout->addWidget(offerStudy_, 0, Qt::AlignBottom);
    verdict_ = verdictFrame;
    verdict_->setVisible(false);
    connect(offerStudy_, &QPushButton::clicked, this,
            [this] { emit experimentRequested(QString::fromLatin1(kStudyExperiment)); });

    errorPlot_ = makePlot(this);
    errorPlot_->setTitle(tr("Supply energy E vs mean tracking error"));
    // Value title short: a rotated title longer than the plot is cut.
    errorPlot_->setAxisTitles(tr("mean |e| [mm]"), tr("E [kJ]"));
    marginPlot_ = makePlot(this);
    marginPlot_->setTitle(tr("Supply energy E vs max pressure margin"));
    marginPlot_->setAxisTitles(tr("max margin [bar]"), tr("E [kJ]"));
    for (Plot* p : {errorPlot_, marginPlot_}) {
        for (int s = 1; s < 3; ++s) {
            TraceStyle st{supplyTitle(s), supplyColor(s), Qt::SolidLine, 1.0, true};
            st.marker = supplyMarker(s);
            st.markerSize = s == 1 ? 9.0 : 8.0;
            p->addTrace(st);
        }
        // The marks say what they mark beside the points; the legend keeps to the data.
        TraceStyle loaded{tr("loaded"), kLoadedInk, Qt::SolidLine, 2.0, true};
        loaded.markerSize = 17.0;
        loaded.hollow = true;
        loaded.inLegend = false;
        p->addTrace(loaded);
        TraceStyle over{tr("overlay"), kOverlayInk, Qt::SolidLine, 2.0, true};
        over.marker = MarkerShape::Diamond;
        over.markerSize = 21.0;
        over.hollow = true;
        over.inLegend = false;
        p->addTrace(over);
        p->setTraceVisible(kLoadedMark, false);
        p->setTraceVisible(kOverlayMark, false);
        p->setHoverLine(false);
        connect(p, &Plot::pointHovered, this, [this, p](int trace, int index) { showHover(p, trace, index); });
        // Tall enough for five value labels (Qt Charts elides what does not fit).
        p->widget()->setMinimumHeight(240);
        connect(p, &Plot::pointClicked, this, [this](int trace, int index, Qt::KeyboardModifiers mods) {
            if (trace < 0 || trace >= static_cast<int>(traceToPoint_.size())) return;
            const auto& map = traceToPoint_[static_cast<std::size_t>(trace)];
            if (index < 0 || index >= static_cast<int>(map.size())) return;
            const SweepPoint& pt = points_[static_cast<std::size_t>(map[static_cast<std::size_t>(index)])];
            const bool asOverlay = overlay_->isChecked() || mods.testFlag(Qt::ShiftModifier);
            message_->setText(tr("loading alpha = %1").arg(pt.alpha));
            emit loadRequested(pt.alpha, asOverlay);  // the window marks it once it has loaded
        });
    }
    for (int s = 1; s < 3; ++s) {
        errorPlot_->addTrace({tr("%1 front").arg(supplyTitle(s)), supplyColor(s).darker(115),
                              s == 1 ? Qt::SolidLine : Qt::DashLine, 1.3, false});
    }
    // The knees: a dark triangle in the supply's colour, named beside the point.
    for (int s = 1; s < 3; ++s) {
        TraceStyle k{tr("%1 knee").arg(supplyTitle(s)), supplyColor(s).darker(170), Qt::SolidLine, 1.0, true};
        k.marker = MarkerShape::Triangle;
        k.markerSize = 14.0;
        k.inLegend = false;
        errorPlot_->addTrace(k);
        errorPlot_->setTraceVisible(s == 1 ? kVspcKnee : kLsKnee, false);
    }
    errorPlot_->widget()->setObjectName("alphaErrorPlot");
    marginPlot_->widget()->setObjectName("alphaMarginPlot");

    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(6, 6, 6, 6);
    v->addLayout(form);
    v->addLayout(buttons);
    v->addWidget(message_);
    v->addWidget(verdict_);
    v->addWidget(overlay_);
    v->addWidget(loadedLabel_);
    v->addWidget(errorPlot_->widget(), 1);
    v->addWidget(marginPlot_->widget(), 1);
    auto* hint = new QLabel(tr("Click a point to load its traces into the charts; Shift+click to overlay."));
    hint->setWordWrap(true);
    hint->setStyleSheet("color: #7f8c8d;");
    v->addWidget(hint);

    connect(run_, &QPushButton::clicked, this, [this] { startSweep(); });
    connect(cancelButton_, &QPushButton::clicked, this, &AlphaExplorer::cancel);
}

AlphaExplorer::~AlphaExplorer() {
    cancel_ = true;
    joinWorker();
}

void AlphaExplorer::joinWorker() {
    if (worker_.joinable()) worker_.join();
}

void AlphaExplorer::setRange(double from, double to, double step) {
    from_->setValue(from);
    to_->setValue(to);
    step_->setValue(step);
}

QString AlphaExplorer::message() const { return message_->text(); }

bool AlphaExplorer::startSweep() {
    if (running_) return false;
    const double a0 = from_->value(), a1 = to_->value(), da = step_->value();
    if (!(a1 >= a0) || !(da > 0)) {
        message_->setText(tr("alpha range [%1, %2] step %3 is not valid: need from <= to and step > 0").arg(a0).arg(a1).arg(da));
        return false;
    }
    if (a0 < 0.05 || a1 > 1.0) {
        message_->setText(tr("alpha range [%1, %2] is outside the allowed [0.05, 1]").arg(a0).arg(a1));
        return false;
    }
    if (!provider_) return false;
    std::vector<double> alphas;
    for (int i = 0;; ++i) {
        const double a = a0 + i * da;
        if (a > a1 + 1e-9) break;
        alphas.push_back(std::min(a, 1.0));
        if (i > 1000) break;
    }
    experiment::RunnerConfig base = provider_();
    joinWorker();
    points_.clear();
    swept_ = base;
    loaded_.reset();
    overlayAlpha_.reset();
    const int gen = ++generation_;
    complete_ = false;
    updateVerdict();
    updateMarks();
    cancel_ = false;
    running_ = true;
    run_->setEnabled(false);
    cancelButton_->setEnabled(true);
    progress_->setRange(0, static_cast<int>(alphas.size()));
    progress_->setValue(0);
    message_->setText(tr("sweeping %1 points...").arg(alphas.size()));
    const sim::IntegratorConfig integ = integrator_;
    // The sweep runs on the core worker pool, from a background thread so the GUI never
    // waits; points are posted in alpha order (the finished prefix), whatever finishes first.
    const int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    worker_ = std::thread([this, base, alphas, integ, jobs, gen] {
        const int total = static_cast<int>(alphas.size());
        std::vector<SweepPoint> pts(alphas.size());
        std::vector<char> ended(alphas.size(), 0);
        std::size_t posted = 0;
        experiment::WorkerPoolOptions pool;
        pool.jobs = jobs;
        pool.stop = &cancel_;
        pool.onJobDone = [&](std::size_t i, const experiment::JobOutcome& outcome, std::size_t) {
            if (outcome.state == experiment::JobState::Failed) {
                pts[i].alpha = alphas[i];
                pts[i].lanes.clear();
                pts[i].ok = false;
                pts[i].error = outcome.error;
            }
            ended[i] = 1;
            for (; posted < pts.size() && ended[posted]; ++posted) {
                QMetaObject::invokeMethod(
                    this, [this, p = pts[posted], total, gen] { if (gen == generation_) onPoint(p, total); },
                    Qt::QueuedConnection);
            }
        };
        experiment::runJobs(
            alphas.size(),
            [&](std::size_t i) {
                SweepPoint& p = pts[i];
                p.alpha = alphas[i];
                const auto res = experiment::runSimulation(withAlpha(base, alphas[i]), integ);
                p.ok = res.ok;
                p.error = res.error;
                for (const auto& l : res.lanes) {
                    p.lanes.push_back({static_cast<int>(l.supply), l.energy_J, l.metrics.meanAbsError_m(),
                                       l.metrics.maxAbsError_m, l.metrics.maxMargin_Pa});
                }
            },
            pool);
        const bool cancelled = posted < pts.size();
        QMetaObject::invokeMethod(this, [this, cancelled, gen] { if (gen == generation_) onDone(cancelled); },
                                  Qt::QueuedConnection);
    });
    return true;
}

void AlphaExplorer::cancel() {
    if (running_) cancel_ = true;
}

void AlphaExplorer::clearSweep() {
    const bool had = running_ || !points_.empty();
    cancel_ = true;
    joinWorker();  // the pool stops between points; what it posted is dropped by the generation
    ++generation_;
    running_ = false;
    complete_ = false;
    run_->setEnabled(true);
    cancelButton_->setEnabled(false);
    progress_->setRange(0, 1);
    progress_->setValue(0);
    points_.clear();
    loaded_.reset();
    overlayAlpha_.reset();
    if (had) message_->setText(tr("The experiment changed: the earlier sweep is cleared; press Sweep to sweep this one."));
    updateVerdict();
    updateMarks();
}

void AlphaExplorer::onPoint(SweepPoint p, int total) {
    points_.push_back(std::move(p));
    progress_->setValue(static_cast<int>(points_.size()));
    if (!points_.back().ok) message_->setText(tr("alpha %1 failed: %2").arg(points_.back().alpha).arg(QString::fromStdString(points_.back().error)));
    else message_->setText(tr("%1 / %2 points").arg(points_.size()).arg(total));
    redrawPlots();
    emit pointFinished(static_cast<int>(points_.size()) - 1);
}

void AlphaExplorer::onDone(bool cancelled) {
    joinWorker();
    running_ = false;
    run_->setEnabled(true);
    cancelButton_->setEnabled(false);
    message_->setText(cancelled ? tr("cancelled after %1 points").arg(points_.size())
                                : tr("done: %1 points; click one to load its traces").arg(points_.size()));
    complete_ = !cancelled;
    updateVerdict();
    redrawPlots();
    emit sweepFinished(cancelled);
}

QString AlphaExplorer::describePoint(int index, int supply) const {
    if (index < 0 || index >= static_cast<int>(points_.size())) return {};
    const SweepPoint& p = points_[static_cast<std::size_t>(index)];
    const auto lane = std::find_if(p.lanes.begin(), p.lanes.end(), [supply](const auto& l) { return l.supply == supply; });
    if (lane == p.lanes.end()) return {};
    // The id: the title of a built-in names its own alpha, which the sweep overrides.
    const QString experimentName = QString::fromStdString(swept_.experiment.id);
    QString text = tr("alpha = %1, %2").arg(alphaText(p.alpha), supplyTitle(supply));
    text += QLatin1Char('\n') + tr("energy %1 kJ").arg(lane->energy_J * kKJ, 0, 'f', 3);
    text += QLatin1Char('\n') + tr("mean |e| %1 mm, max |e| %2 mm")
                                    .arg(lane->meanError_m * kMm, 0, 'f', 3)
                                    .arg(lane->maxError_m * kMm, 0, 'f', 3);
    text += QLatin1Char('\n') + tr("max margin %1 bar").arg(lane->maxMargin_Pa * kBarPerPa, 0, 'f', 1);
    text += QLatin1Char('\n') + tr("experiment: %1").arg(experimentName);
    text += QLatin1Char('\n') + tr("controller: %1").arg(QString::fromLatin1(control::controllerName(swept_.controller)));
    text += QLatin1Char('\n') +
            tr("plant: %1").arg(QString::fromStdString(model::describeProfile(swept_.experiment.applyTo(swept_.params))));
    if (loaded_ && *loaded_ == p.alpha) text += QLatin1Char('\n') + tr("loaded in the charts");
    if (overlayAlpha_ && *overlayAlpha_ == p.alpha) text += QLatin1Char('\n') + tr("overlay in the charts");
    return text;
}

void AlphaExplorer::showHover(Plot* plot, int trace, int index) {
    if (trace != kVspcPoints && trace != kLsPoints) {
        plot->setCursorText({});
        return;
    }
    const auto& map = traceToPoint_[static_cast<std::size_t>(trace)];
    if (index < 0 || index >= static_cast<int>(map.size())) return;
    plot->setCursorText(describePoint(map[static_cast<std::size_t>(index)], trace == kVspcPoints ? 1 : 2));
}

void AlphaExplorer::markLoaded(std::optional<double> alpha, bool asOverlay) {
    (asOverlay ? overlayAlpha_ : loaded_) = alpha;
    updateMarks();
}

void AlphaExplorer::updateMarks() {
    const QString loadedName = loaded_ ? tr("loaded: alpha = %1").arg(alphaText(*loaded_)) : QString();
    const QString overlayName = overlayAlpha_ ? tr("overlay: alpha = %1").arg(alphaText(*overlayAlpha_)) : QString();
    for (Plot* p : {errorPlot_, marginPlot_}) {
        p->setTraceName(kLoadedMark, loadedName);
        p->setTraceName(kOverlayMark, overlayName);
        p->setPointText(kLoadedMark, loaded_ ? tr("loaded %1").arg(alphaText(*loaded_)) : QString());
        p->setPointText(kOverlayMark, overlayAlpha_ ? tr("overlay %1").arg(alphaText(*overlayAlpha_)) : QString());
    }
    QStringList parts;
    if (loaded_) parts << tr("Charts: alpha = %1").arg(alphaText(*loaded_));
    if (overlayAlpha_) parts << tr("overlay: alpha = %1").arg(alphaText(*overlayAlpha_));
    loadedLabel_->setText(parts.join(QStringLiteral(" · ")));
    redrawPlots();
}

void AlphaExplorer::redrawPlots() {
    traceToPoint_.assign(2, {});
    for (int which = 0; which < 2; ++which) {
        Plot* plot = which == 0 ? errorPlot_ : marginPlot_;
        const auto xOf = [which](const SweepPoint::Lane& l) {
            return which == 0 ? l.meanError_m * kMm : l.maxMargin_Pa * kBarPerPa;
        };
        double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
        QList<QPointF> loadedPts, overlayPts;
        for (int s = 1; s < 3; ++s) {
            QList<QPointF> pts;
            std::vector<int> map;
            for (std::size_t i = 0; i < points_.size(); ++i) {
                for (const auto& l : points_[i].lanes) {
                    if (l.supply != s || !points_[i].ok) continue;
                    const double x = xOf(l);
                    const double y = l.energy_J * kKJ;
                    pts.append(QPointF(x, y));
                    map.push_back(static_cast<int>(i));
                    if (loaded_ && *loaded_ == points_[i].alpha) loadedPts.append(QPointF(x, y));
                    if (overlayAlpha_ && *overlayAlpha_ == points_[i].alpha) overlayPts.append(QPointF(x, y));
                    xlo = std::min(xlo, x);
                    xhi = std::max(xhi, x);
                    ylo = std::min(ylo, y);
                    yhi = std::max(yhi, y);
                }
            }
            plot->setTraceData(s == 1 ? kVspcPoints : kLsPoints, pts);
            traceToPoint_[static_cast<std::size_t>(s - 1)] = map;
            if (which == 0) {
                // The staircase through the front: from each point level to the next one's
                // error, then down to its energy (every point right of it costs at least as much).
                QList<QPointF> stairs;
                for (int idx : paretoFront(points_, s)) {
                    for (const auto& l : points_[static_cast<std::size_t>(idx)].lanes) {
                        if (l.supply != s) continue;
                        const QPointF q(xOf(l), l.energy_J * kKJ);
                        if (!stairs.isEmpty()) stairs.append(QPointF(q.x(), stairs.back().y()));
                        stairs.append(q);
                    }
                }
                plot->setTraceData(s == 1 ? kVspcFront : kLsFront, stairs);
            }
        }
        plot->setTraceData(kLoadedMark, loadedPts);
        plot->setTraceData(kOverlayMark, overlayPts);
        plot->setTraceVisible(kLoadedMark, loaded_.has_value());
        plot->setTraceVisible(kOverlayMark, overlayAlpha_.has_value());
        if (which == 0) {
            // The knee of each supply whose tracking alpha costs (a finished sweep only).
            for (int s = 1; s < 3; ++s) {
                const int trace = s == 1 ? kVspcKnee : kLsKnee;
                const int k = complete_ && trackingCost(points_, s).has ? knee(points_, s) : -1;
                QList<QPointF> at;
                if (k >= 0) {
                    for (const auto& l : points_[static_cast<std::size_t>(k)].lanes) {
                        if (l.supply == s) at.append(QPointF(xOf(l), l.energy_J * kKJ));
                    }
                }
                plot->setTraceData(trace, at);
                plot->setTraceVisible(trace, !at.isEmpty());
                plot->setPointText(trace, k >= 0 ? tr("knee %1").arg(alphaText(points_[static_cast<std::size_t>(k)].alpha))
                                                 : QString());
            }
        }
        if (xhi >= xlo) {
            // Round ranges with room for the marks' text (centred on the point), never narrower
            // than a minimum span: a cluster of points stays a cluster.
            readableRange(xlo, xhi, 0.15, which == 0 ? kMinErrorSpan_mm : kMinMarginSpan_bar, Qt::Horizontal);
            plot->setXRange(xlo, xhi);
            readableRange(ylo, yhi, 0.12, kMinEnergySpan_kJ, Qt::Vertical);
            plot->setYRange(ylo, yhi);
        } else {  // no points (cleared): no range left over from another experiment's sweep
            plot->setXRange(0.0, 1.0);
            plot->setYRange(0.0, 1.0);
        }
    }
}

}  // namespace ehss::ui
