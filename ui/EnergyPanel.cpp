#include "EnergyPanel.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>
#include <vector>

#include "Channels.h"
#include "CoreText.h"
#include "experiment/RunReport.h"

namespace ehss::ui {

namespace {

struct Segment {
    const char* name;
    QColor color;
};
const Segment kSegments[] = {
    // Names translated where drawn (tr(s.name) in EnergyBars).
    {QT_TRANSLATE_NOOP("ehss::ui::EnergyBars", "useful"), QColor(0x2e, 0x86, 0xc1)},
    {QT_TRANSLATE_NOOP("ehss::ui::EnergyBars", "metering"), QColor(0xf5, 0xb0, 0x41)},
    {QT_TRANSLATE_NOOP("ehss::ui::EnergyBars", "relief/overflow"), QColor(0xe7, 0x4c, 0x3c)},
    {QT_TRANSLATE_NOOP("ehss::ui::EnergyBars", "leakage"), QColor(0x8e, 0x44, 0xad)},
    {QT_TRANSLATE_NOOP("ehss::ui::EnergyBars", "friction"), QColor(0x7f, 0x8c, 0x8d)},
    {QT_TRANSLATE_NOOP("ehss::ui::EnergyBars", "stored"), QColor(0xd5, 0xdb, 0xdb)},
};

QString kJ(double j) { return num(j / 1000.0, 'f', 2) + " kJ"; }

}  // namespace

EnergyBars::EnergyBars(QWidget* parent) : QWidget(parent) {
    setObjectName("energyBars");
    paper_.fill(std::nan(""));
    estimate_.fill(std::nan(""));
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void EnergyBars::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(rect(), palette().base());
    QFont f = font();
    f.setPointSizeF(9);
    p.setFont(f);
    const QFontMetrics fm(f);
    double maxV = 1.0;
    for (int i = 0; i < 3; ++i) {
        maxV = std::max(maxV, lanes_[static_cast<std::size_t>(i)].supply_J);
        if (std::isfinite(estimate_[static_cast<std::size_t>(i)])) maxV = std::max(maxV, estimate_[static_cast<std::size_t>(i)]);
        if (std::isfinite(paper_[static_cast<std::size_t>(i)])) maxV = std::max(maxV, paper_[static_cast<std::size_t>(i)]);
    }
    // Grow the scale in steps so the bars visibly grow instead of the axis shrinking.
    while (scaleMax_ < maxV * 1.05) scaleMax_ *= 1.5;
    if (scaleMax_ > maxV * 4 && maxV > 1.0) scaleMax_ = maxV * 1.2;
    // Widest (translated) supply title and value text.
    int labelW = 0;
    for (int i = 0; i < 3; ++i) labelW = std::max(labelW, fm.horizontalAdvance(supplyTitle(i)) + 16);
    const int valueW = fm.horizontalAdvance(QStringLiteral("20.00 kJ") + tr("  (%1 % saved)").arg(num(100.0, 'f', 1))) + 12;
    // The legend (segments, then the paper's marker) wraps onto more rows where the panel is
    // narrow: never cut.
    QFont sf = f;
    sf.setPointSizeF(8);
    const QFontMetrics sfm(sf);
    struct LegendEntry {
        QString text;
        int width;
        int segment;  // -1: the paper's figure
    };
    std::vector<LegendEntry> legend;
    for (int i = 0; i < 6; ++i) {
        const QString t = tr(kSegments[i].name);
        legend.push_back({t, 16 + sfm.horizontalAdvance(t) + 14, i});
    }
    legend.push_back({tr("paper's figure"), 6 + sfm.horizontalAdvance(tr("paper's figure")) + 4, -1});
    const int legendLeft = 8, legendRight = width() - 8, legendRowH = sfm.height() + 4;
    int legendRows = 1;
    for (int x = legendLeft; const auto& e : legend) {
        if (x > legendLeft && x + e.width > legendRight) {
            ++legendRows;
            x = legendLeft;
        }
        x += e.width;
    }
    const int legendH = legendRows * legendRowH + 6;
    const QRect area = rect().adjusted(8, 6, -8, -legendH);
    const int barX = area.left() + labelW;
    const int barW = std::max(40, area.width() - labelW - valueW);
    const int rowH = area.height() / 3;
    const double fixedJ = lanes_[0].present ? lanes_[0].supply_J : estimate_[0];
    for (int i = 0; i < 3; ++i) {
        const LaneEnergy& e = lanes_[static_cast<std::size_t>(i)];
        const int y = area.top() + i * rowH;
        const int barH = std::max(10, static_cast<int>(rowH * 0.55));
        const int by = y + (rowH - barH) / 2;
        p.setPen(supplyColor(i).darker(120));
        QFont bf = f;
        bf.setBold(true);
        p.setFont(bf);
        p.drawText(QRect(area.left(), y, labelW, rowH), Qt::AlignVCenter | Qt::AlignLeft, supplyTitle(i));
        p.setFont(f);
        p.setPen(QColor(0xcc, 0xcc, 0xcc));
        p.setBrush(QColor(0xf7, 0xf9, 0xf9));
        p.drawRect(QRect(barX, by, barW, barH));
        // The paper's figure for this supply: a dashed marker on the bar.
        auto paperMarker = [&](int supply, int barTop, int barHeight) {
            const double pj = paper_[static_cast<std::size_t>(supply)];
            if (!std::isfinite(pj)) return;
            const double px = barX + pj / scaleMax_ * barW;
            p.setPen(QPen(QColor(0x2c, 0x3e, 0x50), 2, Qt::DashLine));
            p.drawLine(QPointF(px, barTop - 4), QPointF(px, barTop + barHeight + 4));
            p.setPen(QColor(0x2c, 0x3e, 0x50));
            QFont sf = f;
            sf.setPointSizeF(7.5);
            p.setFont(sf);
            p.drawText(QPointF(px + 3, barTop - 2), tr("paper %1").arg(kJ(pj)));
            p.setFont(f);
        };
        const double est = estimate_[static_cast<std::size_t>(i)];
        if (!e.present && std::isfinite(est)) {
            // Not driven: a hatched outline, labelled, never a filled (simulated) bar.
            const QRectF bar(barX, by, est / scaleMax_ * barW, barH);
            p.setPen(QPen(supplyColor(i), 1.5, Qt::DashLine));
            p.setBrush(QBrush(supplyColor(i), Qt::BDiagPattern));
            p.drawRect(bar);
            p.setPen(palette().text().color());
            QString value = tr("≈ %1 paper-style estimate").arg(kJ(est));
            if (const double s = experiment::saving(est, fixedJ); i > 0 && std::isfinite(s)) {
                value += tr("  (%1 % saved)").arg(num(100.0 * s, 'f', 1));
            }
            p.drawText(QRect(barX + 6, by, barW + valueW, barH), Qt::AlignVCenter, value);
            paperMarker(i, by, barH);
            continue;
        }
        if (!e.present) {
            p.setPen(Qt::gray);
            p.drawText(QRect(barX + 6, by, barW, barH), Qt::AlignVCenter, tr("not in this run"));
            continue;
        }
        const double parts[5] = {e.useful_J, e.metering_J, e.relief_J, e.leakage_J, e.friction_J};
        double used = 0.0, x = barX;
        for (int s = 0; s < 6; ++s) {
            double v = s < 5 ? std::max(0.0, parts[s]) : std::max(0.0, e.supply_J - used);
            if (s < 5) used += v;
            if (s < 5 && used > e.supply_J) v = std::max(0.0, v - (used - e.supply_J));
            const double w = v / scaleMax_ * barW;
            if (w <= 0.0) continue;
            p.setPen(Qt::NoPen);
            p.setBrush(kSegments[s].color);
            p.drawRect(QRectF(x, by, w, barH));
            x += w;
        }
        p.setPen(QPen(supplyColor(i), 2));
        p.setBrush(Qt::NoBrush);
        p.drawRect(QRectF(barX, by, e.supply_J / scaleMax_ * barW, barH));
        paperMarker(i, by, barH);
        QString value = kJ(e.supply_J);
        if (const double s = experiment::saving(e.supply_J, fixedJ); i > 0 && std::isfinite(s)) {
            value += tr("  (%1 % saved)").arg(num(100.0 * s, 'f', 1));
        }
        p.setPen(palette().text().color());
        p.drawText(QRect(barX + barW + 8, y, valueW, rowH), Qt::AlignVCenter | Qt::AlignLeft, value);
    }
    // Legend
    p.setFont(sf);
    int lx = legendLeft;
    int ly = rect().bottom() - legendH + 4;
    for (const auto& e : legend) {
        if (lx > legendLeft && lx + e.width > legendRight) {
            lx = legendLeft;
            ly += legendRowH;
        }
        if (e.segment >= 0) {
            p.setPen(Qt::NoPen);
            p.setBrush(kSegments[e.segment].color);
            p.drawRect(QRect(lx, ly + 2, 12, 10));
            p.setPen(palette().text().color());
            p.drawText(QPoint(lx + 16, ly + 11), e.text);
        } else {
            p.setPen(QPen(QColor(0x2c, 0x3e, 0x50), 2, Qt::DashLine));
            p.drawLine(lx, ly + 1, lx, ly + 13);
            p.setPen(palette().text().color());
            p.drawText(QPoint(lx + 6, ly + 11), e.text);
        }
        lx += e.width;
    }
}

EnergyPanel::EnergyPanel(QWidget* parent) : QWidget(parent) {
    setObjectName("energyPanel");
    bars_ = new EnergyBars;
    estimate_.fill(std::nan(""));
    caption_ = new QLabel;
    caption_->setObjectName("energyCaption");
    caption_->setStyleSheet("color: #34495e; font-weight: bold;");
    caption_->setTextFormat(Qt::PlainText);
    coverage_ = new QLabel;
    coverage_->setObjectName("energyCoverage");
    coverage_->setTextFormat(Qt::PlainText);
    coverage_->setWordWrap(true);
    coverage_->hide();
    summary_ = new QLabel;
    summary_->setObjectName("energySummary");
    summary_->setTextFormat(Qt::RichText);
    summary_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    summary_->setMinimumWidth(230);
    summary_->setWordWrap(true);
    summaryTimer_ = new QTimer(this);
    summaryTimer_->setSingleShot(true);
    connect(summaryTimer_, &QTimer::timeout, this, [this] { showSummary(true); });
    caption_->setWordWrap(true);
    caption_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Maximum);
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(4, 4, 4, 4);
    outer->setSpacing(2);
    auto* h = new QHBoxLayout;
    h->setContentsMargins(0, 0, 0, 0);
    h->addWidget(bars_, 3);
    // The caption heads the summary column: no extra row under the charts.
    auto* v = new QVBoxLayout;
    v->setSpacing(2);
    v->addWidget(caption_);
    v->addWidget(summary_, 1);
    h->addLayout(v, 1);
    outer->addLayout(h, 1);
    // What the figures cover (complete, incomplete, tripped) spans the panel: never squeezed
    // into the summary column, never cut.
    coverage_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Minimum);
    outer->addWidget(coverage_);
    clear();
}

void EnergyPanel::showSummary(bool now) {
    if (latestSummary_ == summary_->text()) {
        summaryTimer_->stop();
        return;
    }
    if (now || !summarySet_.isValid() || summarySet_.elapsed() >= kSummaryMs) {
        summaryTimer_->stop();
        summary_->setText(latestSummary_);
        summarySet_.start();
        return;
    }
    if (!summaryTimer_->isActive()) summaryTimer_->start(kSummaryMs - static_cast<int>(summarySet_.elapsed()));
}

void EnergyPanel::setExperiment(const experiment::Experiment& e) {
    paper_ = e.paper;
    std::array<double, 3> p{std::nan(""), std::nan(""), std::nan("")};
    if (paper_) p = {paper_->fixed_J, paper_->vspc_J, paper_->loadSensing_J};
    bars_->setPaper(p);
}

void EnergyPanel::setCaption(const QString& text) {
    caption_->setText(text);
    caption_->setToolTip(text);
}

QString EnergyPanel::caption() const { return caption_->text(); }

void EnergyPanel::setEstimates(const std::array<double, 3>& estimate_J) {
    estimate_ = estimate_J;
    bars_->setEstimates(estimate_J);
}

void EnergyPanel::clear() {
    setEstimates({std::nan(""), std::nan(""), std::nan("")});
    bars_->setLanes({});
    update({nullptr, nullptr, nullptr});
    showSummary(true);  // a reset shows at once
}

void EnergyPanel::setCoverage(const QString& text, bool incomplete) {
    coverage_->setText(text);
    coverage_->setStyleSheet(incomplete ? QStringLiteral("color: #c0392b; font-weight: bold;") : QString());
    coverage_->setVisible(!text.isEmpty());
}

QString EnergyPanel::coverage() const { return coverage_->isVisible() ? coverage_->text() : QString(); }

void EnergyPanel::update(const std::array<const experiment::Sample*, 3>& last) {
    std::array<LaneEnergy, 3> lanes{};
    // The lanes tick in lockstep: their last samples cover the same experiment interval. Until
    // an experiment sample exists (the approach, a trip before t = 0) there is nothing to
    // compare, so no saving is shown.
    bool experimentRan = false;
    for (std::size_t i = 0; i < 3; ++i) {
        if (!last[i]) continue;
        const auto& s = *last[i];
        lanes[i] = {true, s.supply_J, s.useful_J, s.metering_J, s.relief_J, s.leakage_J, s.friction_J};
        experimentRan = experimentRan || ((s.flags & experiment::kSampleApproach) == 0 && s.t_s >= 0.0);
    }
    bars_->setLanes(lanes);
    auto pct = [experimentRan](double v) {
        return experimentRan && std::isfinite(v) ? num(100 * v, 'f', 1) + " %" : QString("–");
    };
    // A supply the run did not drive counts with its paper-style estimate, marked as such.
    auto energyOf = [&](std::size_t i) { return lanes[i].present ? lanes[i].supply_J : estimate_[i]; };
    auto saved = [&](std::size_t i) { return experiment::saving(energyOf(i), energyOf(0)); };
    auto estimated = [&](std::size_t i) { return !lanes[i].present && std::isfinite(estimate_[i]); };
    auto mark = [&](std::size_t i) { return estimated(i) || estimated(0) ? tr(" (paper-style)") : QString(); };
    QString html = tr("<b>Saved vs fixed pump</b><table cellspacing=3>"
                      "<tr><td></td><td><i>this run</i></td><td><i>paper</i></td></tr>");
    html += tr("<tr><td>VSPC</td><td><b>%1</b></td><td>%2</td></tr>")
                .arg(pct(saved(1)) + mark(1), pct(paper_ ? paper_->savingVsFixed_vspc : std::nan("")));
    html += tr("<tr><td>Load sensing</td><td><b>%1</b></td><td>%2</td></tr></table>")
                .arg(pct(saved(2)) + mark(2), pct(paper_ ? paper_->savingVsFixed_loadSensing : std::nan("")));
    if (!experimentRan && (lanes[0].present || lanes[1].present || lanes[2].present)) {
        html += tr("<p>The experiment has not run (approach to x_d(0)): no energy to compare.</p>");
    }
    if (paper_ && !paper_->notes.empty()) {
        html += "<p style='color:#7f8c8d'>" + coreText(paper_->notes).toHtmlEscaped() + "</p>";
    }
    latestSummary_ = html;
    showSummary(false);
}

}  // namespace ehss::ui
