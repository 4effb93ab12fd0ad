// SPDX-License-Identifier: GPL-3.0-or-later
#include "plot/region_editor.hpp"

#include <qcustomplot.h>

#include <QMouseEvent>
#include <cmath>

namespace allanite::ui {

RegionEditor::RegionEditor(QCustomPlot* plot, QObject* parent) : QObject(parent), plot_(plot) {
  plot_->installEventFilter(this);
}

void RegionEditor::setActiveTerm(const QString& term) {
  active_term_ = term;
  plot_->setCursor(term.isEmpty() ? Qt::ArrowCursor : Qt::CrossCursor);
}

void RegionEditor::setRegions(const RegionMap& regions) {
  regions_ = regions;
  rebuild();
}

void RegionEditor::rebuild() {
  for (QCPItemRect* r : std::as_const(items_.region_rects))
    if (plot_->hasItem(r)) plot_->removeItem(r);
  for (QCPItemText* t : std::as_const(items_.region_labels))
    if (plot_->hasItem(t)) plot_->removeItem(t);
  items_ = {};
  for (auto it = regions_.cbegin(); it != regions_.cend(); ++it)
    addRegionBand(plot_, PlotRegion{it.key(), it.value().first, it.value().second}, theme_, &items_);
}

void RegionEditor::updateBand(const QString& term) {
  const auto range = regions_.value(term);
  QCPItemRect* rect = items_.region_rects.value(term);
  if (rect && plot_->hasItem(rect)) {
    rect->topLeft->setCoords(range.first, 0.0);
    rect->bottomRight->setCoords(range.second, 1.0);
  } else {
    addRegionBand(plot_, PlotRegion{term, range.first, range.second}, theme_, &items_);
  }
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

double RegionEditor::tauAt(double pixel_x) const { return plot_->xAxis->pixelToCoord(pixel_x); }

bool RegionEditor::eventFilter(QObject* watched, QEvent* event) {
  if (watched != plot_ || active_term_.isEmpty()) return false;
  auto* me = dynamic_cast<QMouseEvent*>(event);
  if (!me) return false;
  if (event->type() == QEvent::MouseButtonPress && me->button() == Qt::LeftButton) {
    if (!plot_->axisRect()->rect().contains(me->position().toPoint())) return false;
    // The legend stays clickable (hide a curve) while a region tool is active.
    if (plot_->legend && plot_->legend->visible() && plot_->legend->outerRect().contains(me->position().toPoint()))
      return false;
    const double x = me->position().x();
    mode_ = Mode::Create;
    drag_term_ = active_term_;
    // Edges of any band (5 px) resize it; the inside of the active term's band moves it. Where
    // bands touch (an adopted proposal tiles the curve) the active term's edge wins.
    bool on_edge = false;
    for (auto it = regions_.cbegin(); it != regions_.cend(); ++it) {
      const double x0 = plot_->xAxis->coordToPixel(it.value().first);
      const double x1 = plot_->xAxis->coordToPixel(it.value().second);
      const auto key = parseBandKey(it.key());
      const bool active = key && termText(key->term) == active_term_;
      const bool near0 = std::abs(x - x0) <= 5.0, near1 = std::abs(x - x1) <= 5.0;
      if ((near0 || near1) && (!on_edge || active)) {
        mode_ = near0 ? Mode::ResizeMin : Mode::ResizeMax;
        drag_term_ = it.key();
        on_edge = true;
        if (active) break;
        continue;
      }
      if (!on_edge && active && x > x0 && x < x1) {
        mode_ = Mode::Move;
        drag_term_ = it.key();
      }
    }
    existed_ = regions_.contains(drag_term_);
    before_ = regions_.value(drag_term_, {0.0, 0.0});
    press_tau_ = tauAt(x);
    return true;
  }
  if (event->type() == QEvent::MouseMove && mode_ != Mode::None) {
    const double tau = tauAt(me->position().x());
    if (!(tau > 0.0) || !(press_tau_ > 0.0)) return true;
    QPair<double, double> r = regions_.value(drag_term_, before_);
    switch (mode_) {
      case Mode::Create: r = {std::min(press_tau_, tau), std::max(press_tau_, tau)}; break;
      case Mode::Move: {
        const double f = tau / press_tau_;  // log-space translation
        r = {before_.first * f, before_.second * f};
        break;
      }
      case Mode::ResizeMin: r = {std::min(tau, r.second), std::max(tau, r.second)}; break;
      case Mode::ResizeMax: r = {std::min(tau, r.first), std::max(tau, r.first)}; break;
      case Mode::None: break;
    }
    if (r.second > r.first) {
      regions_[drag_term_] = r;
      updateBand(drag_term_);
      emit regionEdited(drag_term_, r.first, r.second);
    }
    return true;
  }
  if (event->type() == QEvent::MouseButtonRelease && mode_ != Mode::None) {
    const Mode mode = mode_;
    mode_ = Mode::None;
    if (!regions_.contains(drag_term_)) return true;  // a click without a drag
    const auto r = regions_.value(drag_term_);
    // A degenerate create (less than 3 px wide) is a click, not a region.
    if (mode == Mode::Create &&
        std::abs(plot_->xAxis->coordToPixel(r.second) - plot_->xAxis->coordToPixel(r.first)) < 3.0) {
      if (existed_) regions_[drag_term_] = before_; else regions_.remove(drag_term_);
      rebuild();
      plot_->replot();
      return true;
    }
    emit regionCommitted(drag_term_, r.first, r.second, existed_ ? before_.first : 0.0,
                         existed_ ? before_.second : 0.0);
    return true;
  }
  return false;
}

}  // namespace allanite::ui
