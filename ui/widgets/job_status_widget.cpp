// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/job_status_widget.hpp"

#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QToolButton>

#include "jobs/job_runner.hpp"

namespace allanite::ui {

JobStatusWidget::JobStatusWidget(JobRunner* runner, QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  label_ = new QLabel(this);
  bar_ = new QProgressBar(this);
  bar_->setRange(0, 1000);
  bar_->setMaximumWidth(180);
  bar_->setMaximumHeight(16);
  bar_->setTextVisible(false);
  cancel_ = new QToolButton(this);
  cancel_->setText(tr("Cancel"));
  cancel_->setToolTip(tr("Cancel the running job; the previous results stay"));
  cancel_->setAutoRaise(true);
  layout->addWidget(label_);
  layout->addWidget(bar_);
  layout->addWidget(cancel_);
  setVisible(false);
  connect(cancel_, &QToolButton::clicked, runner, &JobRunner::cancel);
  connect(runner, &JobRunner::started, this, [this](const QString& title) {
    label_->setText(title);
    bar_->setValue(0);
    setVisible(true);
  });
  connect(runner, &JobRunner::progressChanged, this,
          [this](double f) { bar_->setValue(static_cast<int>(f * 1000.0)); });
  connect(runner, &JobRunner::busyChanged, this, [this](bool busy) {
    if (!busy) setVisible(false);
  });
}

}  // namespace allanite::ui
