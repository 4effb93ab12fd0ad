// Slope guides (−1, −1/2, 0, +1/2, +1) on a log-log Allan plot, draggable, with IEEE 952 read-offs.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QObject>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <QVector>
#include <array>

class QCustomPlot;
class QCPItemStraightLine;
class QCPItemText;
class QCPItemTracer;
class QMouseEvent;

namespace allanite::ui {

class SlopeGuides : public QObject {
  Q_OBJECT

 public:
  static constexpr int kCount = 5;
  // Slopes of σ(τ) in log-log, in the order of the IEEE terms Q, N, B, K, R.
  static constexpr std::array<double, kCount> kSlopes = {-1.0, -0.5, 0.0, 0.5, 1.0};

  explicit SlopeGuides(QCustomPlot* plot, QObject* parent = nullptr);

  [[nodiscard]] bool isShown() const { return shown_; }
  [[nodiscard]] QPointF anchor(int index) const { return anchors_.at(index); }  // (τ, σ)
  [[nodiscard]] int itemCount() const;  // guide lines currently on the plot

  // Coefficient read off the guide at the IEEE point: Q at τ=√3 s, N at τ=1 s, B = σ/0.6643 on the
  // flat line, K at τ=3 s, R at τ=√2 s (IEEE Std 952-1997, annex C). Units of the curve.
  [[nodiscard]] double readOff(int index) const;
  // (τ, σ) of the read-off point on the guide.
  [[nodiscard]] QPointF readOffPoint(int index) const;

  // The unit of each read-off (Q, N, B, K, R: e.g. "rad/s·√s" for N), shown after its value.
  void setTermUnits(const std::array<QString, kCount>& units);
  [[nodiscard]] QString labelText(int index) const;  // "−½ N = 3e-3 rad/s·√s"
  // The label's rectangle in plot pixels (empty while hidden).
  [[nodiscard]] QRectF labelRect(int index) const;

  // Anchors each guide tangent to the curve from below (minimum of log σ − s·log τ).
  void anchorToCurve(const QVector<double>& tau, const QVector<double>& dev);
  void setAnchor(int index, QPointF tau_sigma);
  // The curve a dragged guide snaps to: its anchor follows the curve at the mouse τ (log-log
  // interpolation); Shift when grabbing drags freely. Empty: always free.
  void setSnapCurve(const QVector<double>& tau, const QVector<double>& dev);
  // σ of the snap curve at τ (log-log interpolation); 0 outside it or without one.
  [[nodiscard]] double snapValue(double tau) const;

  // Re-creates the items (call after the plot's items were cleared). Does not replot.
  void rebuild();

  [[nodiscard]] bool isDragging() const { return drag_index_ >= 0; }

 public slots:
  void setShown(bool shown);

 signals:
  void changed();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  int hitGuide(QPointF pixel) const;

  QCustomPlot* plot_;
  bool shown_ = false;
  std::array<QPointF, kCount> anchors_{};
  std::array<QCPItemStraightLine*, kCount> lines_{};
  std::array<QCPItemText*, kCount> labels_{};
  std::array<QCPItemTracer*, kCount> tracers_{};
  int drag_index_ = -1;
  bool free_drag_ = false;
  QVector<double> snap_tau_, snap_dev_;
  std::array<QString, kCount> units_{};
};

}  // namespace allanite::ui
