// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/number_format.hpp"
#include "plot/slope_guides.hpp"

#include <qcustomplot.h>

#include <QMouseEvent>
#include <algorithm>
#include <cmath>

namespace allanite::ui {
namespace {

// τ at which each term is read off its guide, and the factor from σ to the coefficient.
// Q: σ = √3·Q/τ → at τ=√3, σ = Q. N: σ = N/√τ → τ=1. B: σ = 0.6643·B (flat). K: σ = K·√(τ/3) → τ=3.
// R: σ = R·τ/√2 → τ=√2.
constexpr std::array<double, SlopeGuides::kCount> kReadTau = {1.7320508075688772, 1.0, 1.0, 3.0,
                                                              1.4142135623730951};
constexpr double kFlickerFactor = 0.6643;  // √(2 ln2/π)

const char* const kNames[SlopeGuides::kCount] = {"Q", "N", "B", "K", "R"};

QString slopeText(double s) {
  if (s == -1.0) return QStringLiteral("−1");
  if (s == -0.5) return QStringLiteral("−½");
  if (s == 0.0) return QStringLiteral("0");
  if (s == 0.5) return QStringLiteral("+½");
  return QStringLiteral("+1");
}

}  // namespace

SlopeGuides::SlopeGuides(QCustomPlot* plot, QObject* parent) : QObject(parent), plot_(plot) {
  for (int i = 0; i < kCount; ++i) anchors_[i] = QPointF(1.0, 1.0);
  plot_->installEventFilter(this);
}

int SlopeGuides::itemCount() const {
  int n = 0;
  for (auto* line : lines_) n += line != nullptr;
  return n;
}

QPointF SlopeGuides::readOffPoint(int index) const {
  const double s = kSlopes.at(index);
  const QPointF a = anchors_.at(index);
  const double tau = index == 2 ? a.x() : kReadTau.at(index);
  return {tau, a.y() * std::pow(tau / a.x(), s)};
}

double SlopeGuides::readOff(int index) const {
  const double sigma = readOffPoint(index).y();
  return index == 2 ? sigma / kFlickerFactor : sigma;
}

void SlopeGuides::anchorToCurve(const QVector<double>& tau, const QVector<double>& dev) {
  for (int i = 0; i < kCount; ++i) {
    double best = std::numeric_limits<double>::infinity();
    int best_j = -1;
    for (qsizetype j = 0; j < tau.size() && j < dev.size(); ++j) {
      if (!(tau[j] > 0.0) || !(dev[j] > 0.0)) continue;
      const double v = std::log(dev[j]) - kSlopes[i] * std::log(tau[j]);
      if (v < best) {
        best = v;
        best_j = static_cast<int>(j);
      }
    }
    if (best_j >= 0) anchors_[i] = QPointF(tau[best_j], dev[best_j]);
  }
  emit changed();
}

void SlopeGuides::setAnchor(int index, QPointF tau_sigma) {
  if (!(tau_sigma.x() > 0.0) || !(tau_sigma.y() > 0.0)) return;
  anchors_.at(index) = tau_sigma;
  if (lines_[index]) {
    const double s = kSlopes[index];
    lines_[index]->point1->setCoords(tau_sigma);
    lines_[index]->point2->setCoords(tau_sigma.x() * 10.0, tau_sigma.y() * std::pow(10.0, s));
    const QPointF r = readOffPoint(index);
    tracers_[index]->position->setCoords(r);
    // The guide touches its curve from below, so the curve lies above it everywhere: the label
    // hangs a few pixels below the read-off point, on the side where the line rises (left of a
    // falling guide, right of a rising one), and so never covers that curve.
    labels_[index]->setPositionAlignment(Qt::AlignTop | (s < 0.0 ? Qt::AlignRight : Qt::AlignLeft));
    labels_[index]->position->setCoords(s < 0.0 ? -5.0 : 5.0, 5.0);  // px from the tracer
    labels_[index]->setText(labelText(index));
  }
  emit changed();
}

void SlopeGuides::setTermUnits(const std::array<QString, kCount>& units) {
  units_ = units;
  for (int i = 0; i < kCount; ++i)
    if (labels_[i]) labels_[i]->setText(labelText(i));
}

QString SlopeGuides::labelText(int index) const {
  const QString value = formatValue(readOff(index), 3);
  const QString unit = units_.at(index);
  return QStringLiteral("%1 %2 = %3").arg(slopeText(kSlopes.at(index)), QString::fromLatin1(kNames[index]),
                                          unit.isEmpty() ? value : value + QLatin1Char(' ') + unit);
}

QRectF SlopeGuides::labelRect(int index) const {
  const QCPItemText* label = labels_.at(index);
  if (!label) return {};
  return QRectF(label->topLeft->pixelPosition(), label->bottomRight->pixelPosition()).normalized();
}

void SlopeGuides::setSnapCurve(const QVector<double>& tau, const QVector<double>& dev) {
  snap_tau_.clear();
  snap_dev_.clear();
  for (qsizetype i = 0; i < tau.size() && i < dev.size(); ++i) {
    if (tau[i] > 0.0 && dev[i] > 0.0 && (snap_tau_.isEmpty() || tau[i] > snap_tau_.back())) {
      snap_tau_.push_back(tau[i]);
      snap_dev_.push_back(dev[i]);
    }
  }
}

double SlopeGuides::snapValue(double tau) const {
  if (snap_tau_.size() < 2 || !(tau >= snap_tau_.front()) || !(tau <= snap_tau_.back())) return 0.0;
  const auto it = std::lower_bound(snap_tau_.begin(), snap_tau_.end(), tau);
  const qsizetype j = std::max<qsizetype>(1, it - snap_tau_.begin());
  const double t = std::log(tau / snap_tau_[j - 1]) / std::log(snap_tau_[j] / snap_tau_[j - 1]);
  return std::exp(std::log(snap_dev_[j - 1]) + t * std::log(snap_dev_[j] / snap_dev_[j - 1]));
}

void SlopeGuides::rebuild() {
  for (int i = 0; i < kCount; ++i) {
    lines_[i] = nullptr;  // the plot owned and deleted them when its items were cleared
    labels_[i] = nullptr;
    tracers_[i] = nullptr;
  }
  if (!shown_) return;
  for (int i = 0; i < kCount; ++i) {
    auto* line = new QCPItemStraightLine(plot_);
    line->setPen(QPen(QColor(110, 110, 110), 1.2, Qt::DashDotLine));
    line->setSelectedPen(QPen(QColor(0, 0, 0), 2.0, Qt::DashDotLine));
    line->setClipToAxisRect(true);
    auto* tracer = new QCPItemTracer(plot_);
    tracer->setStyle(QCPItemTracer::tsCircle);
    tracer->setSize(8);
    tracer->setPen(QPen(QColor(60, 60, 60), 1.5));
    tracer->setBrush(QBrush(QColor(255, 255, 255, 180)));
    tracer->setSelectable(false);
    auto* label = new QCPItemText(plot_);
    label->setColor(QColor(90, 90, 90));
    label->setSelectable(false);
    label->setClipToAxisRect(true);
    label->position->setParentAnchor(tracer->position);  // its coordinates: a pixel offset
    lines_[i] = line;
    tracers_[i] = tracer;
    labels_[i] = label;
    const QSignalBlocker block(this);
    setAnchor(i, anchors_[i]);
  }
}

void SlopeGuides::setShown(bool shown) {
  if (shown_ == shown) return;
  shown_ = shown;
  if (!shown) {
    for (int i = 0; i < kCount; ++i) {
      if (lines_[i]) plot_->removeItem(lines_[i]);
      if (labels_[i]) plot_->removeItem(labels_[i]);
      if (tracers_[i]) plot_->removeItem(tracers_[i]);
      lines_[i] = nullptr;
      labels_[i] = nullptr;
      tracers_[i] = nullptr;
    }
  } else {
    rebuild();
  }
  plot_->replot();
  emit changed();
}

int SlopeGuides::hitGuide(QPointF pixel) const {
  int best = -1;
  double best_d = 7.0;  // px
  for (int i = 0; i < kCount; ++i) {
    if (!lines_[i]) continue;
    const double d = lines_[i]->selectTest(pixel, false);
    if (d >= 0.0 && d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

bool SlopeGuides::eventFilter(QObject* watched, QEvent* event) {
  if (watched != plot_ || !shown_) return false;
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      auto* me = static_cast<QMouseEvent*>(event);
      if (me->button() != Qt::LeftButton) return false;
      const int hit = hitGuide(me->position());
      if (hit < 0) return false;
      drag_index_ = hit;
      free_drag_ = me->modifiers() & Qt::ShiftModifier;
      return true;  // keep QCustomPlot from starting a range drag
    }
    case QEvent::MouseMove: {
      if (drag_index_ < 0) return false;
      auto* me = static_cast<QMouseEvent*>(event);
      const double tau = plot_->xAxis->pixelToCoord(me->position().x());
      double sigma = plot_->yAxis->pixelToCoord(me->position().y());
      // Anchored on the curve unless Shift was held when grabbing (or the mouse is beyond the curve).
      if (!free_drag_ && !(me->modifiers() & Qt::ShiftModifier))
        if (const double on_curve = snapValue(tau); on_curve > 0.0) sigma = on_curve;
      setAnchor(drag_index_, QPointF(tau, sigma));
      plot_->replot(QCustomPlot::rpQueuedReplot);
      return true;
    }
    case QEvent::MouseButtonRelease: {
      if (drag_index_ < 0) return false;
      drag_index_ = -1;
      plot_->replot();
      return true;
    }
    default:
      return false;
  }
}

}  // namespace allanite::ui
