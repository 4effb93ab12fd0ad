// SPDX-License-Identifier: GPL-3.0-or-later
#include "jobs/job_runner.hpp"

#include <QPromise>
#include <QtConcurrent>
#include <exception>

namespace allanite::ui {

namespace {
constexpr int kProgressSteps = 1000;
}

JobRunner::JobRunner(QObject* parent) : QObject(parent) {}

JobRunner::~JobRunner() {
  if (watcher_) {
    watcher_->disconnect(this);
    watcher_->cancel();
    watcher_->waitForFinished();
  }
}

void JobRunner::start(const QString& title, JobWork work) {
  if (watcher_) {
    watcher_->disconnect(this);
    watcher_->cancel();
    watcher_->waitForFinished();  // the old job polls cancel every few ms
    watcher_->deleteLater();
    watcher_ = nullptr;
    if (busy_) emit cancelled(title_);
  }
  title_ = title;
  busy_ = true;
  ++generation_;
  watcher_ = new QFutureWatcher<std::function<void()>>(this);
  connect(watcher_, &QFutureWatcherBase::progressValueChanged, this,
          [this](int v) { emit progressChanged(static_cast<double>(v) / kProgressSteps); });
  connect(watcher_, &QFutureWatcherBase::finished, this, &JobRunner::onFinished);
  auto future = QtConcurrent::run([work = std::move(work)](QPromise<std::function<void()>>& promise) {
    promise.setProgressRange(0, kProgressSteps);
    const ProgressFn progress = [&promise](double fraction) {
      const double f = fraction < 0.0 ? 0.0 : (fraction > 1.0 ? 1.0 : fraction);
      promise.setProgressValue(static_cast<int>(f * kProgressSteps));
      return !promise.isCanceled();
    };
    try {
      promise.addResult(work(progress));
    } catch (const std::exception& e) {
      const std::string msg = e.what();
      promise.addResult([msg]() { throw std::runtime_error(msg); });
    } catch (...) {
      promise.addResult([]() { throw std::runtime_error("unknown error"); });
    }
  });
  watcher_->setFuture(future);
  emit started(title);
  emit busyChanged(true);
}

void JobRunner::cancel() {
  if (watcher_ && busy_) watcher_->cancel();
}

void JobRunner::waitForFinished() {
  if (watcher_) watcher_->waitForFinished();
  QCoreApplication::sendPostedEvents(this);
  QCoreApplication::sendPostedEvents(watcher_);
}

void JobRunner::onFinished() {
  auto* w = watcher_;
  busy_ = false;
  emit busyChanged(false);
  const QString title = title_;
  if (w->isCanceled() || w->future().resultCount() == 0) {
    emit cancelled(title);
    return;
  }
  const std::function<void()> apply = w->result();
  if (!apply) {
    emit finished(title);
    return;
  }
  try {
    apply();
    emit finished(title);
  } catch (const std::exception& e) {
    emit failed(title, QString::fromStdString(e.what()));
  }
}

}  // namespace allanite::ui
