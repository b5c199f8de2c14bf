#include "RunBanner.h"

#include "CoreText.h"

#include <cmath>

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace ehss::ui {

RunBanner::RunBanner(QWidget* parent) : QFrame(parent) {
    setObjectName("runBanner");
    setFrameShape(QFrame::StyledPanel);
    title_ = new QLabel;
    title_->setObjectName("runBannerTitle");
    QFont f = title_->font();
    f.setBold(true);
    f.setPointSizeF(f.pointSizeF() * 1.1);
    title_->setFont(f);
    title_->setWordWrap(true);
    detail_ = new QLabel;
    detail_->setObjectName("runBannerDetail");
    detail_->setWordWrap(true);
    detail_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    rearm_ = new QPushButton(tr("Re-arm"));
    rearm_->setObjectName("runBannerRearm");
    rearm_->setToolTip(tr("Acknowledge the trip once its cause is cleared: the run ends, a new one can start"));
    connect(rearm_, &QPushButton::clicked, this, &RunBanner::rearmRequested);
    auto* text = new QVBoxLayout;
    text->setSpacing(2);
    text->addWidget(title_);
    text->addWidget(detail_);
    auto* h = new QHBoxLayout(this);
    h->setContentsMargins(10, 6, 10, 6);
    h->addLayout(text, 1);
    h->addWidget(rearm_, 0, Qt::AlignVCenter);
    refresh();
}

void RunBanner::showTrip(const QString& cause, double t_s, const QString& likelyCause) {
    tripped_ = true;
    tripTitle_ = std::isfinite(t_s) ? tr("SAFETY TRIP at t = %1 s: %2").arg(num(t_s, 'f', 3), coreText(cause))
                                    : tr("SAFETY TRIP: %1").arg(coreText(cause));
    tripDetail_.clear();
    if (!likelyCause.isEmpty()) tripDetail_ = tr("Likely cause: %1").arg(likelyCause) + "\n";
    tripDetail_ += tr("Safe output latched: valve centred, PRV at its minimum, enable off. The run has ended: "
                      "clear the cause, then Re-arm to acknowledge it and start a new run.");
    refresh();
}

void RunBanner::clearTrip() {
    tripped_ = false;
    refresh();
}

void RunBanner::showPhase(const QString& text) {
    phase_ = text;
    refresh();
}

void RunBanner::showWarning(const QString& text) {
    warning_ = text.isEmpty() ? QString() : coreText(text);
    refresh();
}

QString RunBanner::text() const {
    return isHidden() ? QString() : title_->text() + "\n" + detail_->text();
}

void RunBanner::refresh() {
    if (tripped_) {
        setStyleSheet("#runBanner { background: #c0392b; border: 2px solid #922b21; }"
                      "#runBanner QLabel { color: white; }");
        title_->setText(tripTitle_);
        detail_->setText(tripDetail_);
        detail_->show();
        rearm_->show();
        show();
        return;
    }
    rearm_->hide();
    if (!warning_.isEmpty()) {
        setStyleSheet("#runBanner { background: #f9e79f; border: 2px solid #b7950b; }"
                      "#runBanner QLabel { color: #4d3800; }");
        title_->setText(tr("WARNING: %1").arg(warning_));
        detail_->setText(phase_);
        detail_->setVisible(!phase_.isEmpty());
        show();
        return;
    }
    if (phase_.isEmpty()) {
        hide();
        return;
    }
    setStyleSheet("#runBanner { background: #d6eaf8; border: 1px solid #5dade2; }"
                  "#runBanner QLabel { color: #1b4f72; }");
    title_->setText(phase_);
    detail_->clear();
    detail_->hide();
    show();
}

}  // namespace ehss::ui
