// SPDX-License-Identifier: GPL-3.0-or-later
#include "jobs/job_runner.hpp"

#include <QPromise>
#include <QtConcurrent>
#include <exception>

namespace allanite::ui {

namespace {
constexpr int kProgressSteps = 1000;
}

QString errorCodeLabel(ErrorCode code) {
  switch (code) {
    case ErrorCode::Io: return QStringLiteral("Io");
    case ErrorCode::Encoding: return QStringLiteral("Encoding");
    case ErrorCode::Layout: return QStringLiteral("Layout");
    case ErrorCode::Number: return QStringLiteral("Number");
    case ErrorCode::Time: return QStringLiteral("Time");
    case ErrorCode::Usage: return QStringLiteral("Usage");
    case ErrorCode::TooShort: return QStringLiteral("TooShort");
    case ErrorCode::Computation: return QStringLiteral("Computation");
    case ErrorCode::Cancelled: return QStringLiteral("Cancelled");
    case ErrorCode::Format: return QStringLiteral("Format");
  }
  return {};
}

JobRunner::JobRunner(QObject* parent) : QObject(parent) {}

JobRunner::~JobRunner() {
  if (watcher_) {
    watcher_->disconnect(this);
    watcher_->cancel();
    waitForWorker();
  }
}

void JobRunner::waitForWorker() {
  if (!worker_) return;
  std::unique_lock lock(worker_->mutex);
  // A job cancelled before a pool thread picked it up is never called: abandon it instead.
  if (!worker_->running) {
    worker_->abandoned = true;
    return;
  }
  worker_->cv.wait(lock, [this]() { return worker_->done; });
}

void JobRunner::start(const QString& title, JobWork work) {
  if (watcher_) {
    watcher_->disconnect(this);
    watcher_->cancel();
    waitForWorker();  // the old job polls cancel every few ms
    watcher_->deleteLater();
    watcher_ = nullptr;
    if (busy_) emit cancelled(title_);
  }
  title_ = title;
  busy_ = true;
  ++generation_;
  watcher_ = new QFutureWatcher<Result<JobApply>>(this);
  worker_ = std::make_shared<WorkerState>();
  connect(watcher_, &QFutureWatcherBase::progressValueChanged, this,
          [this](int v) { emit progressChanged(static_cast<double>(v) / kProgressSteps); });
  connect(watcher_, &QFutureWatcherBase::finished, this, &JobRunner::onFinished);
  auto future = QtConcurrent::run([work = std::move(work), state = worker_](QPromise<Result<JobApply>>& promise) {
    struct Done {  // marks the worker finished however it leaves
      std::shared_ptr<WorkerState> s;
      ~Done() {
        {
          const std::lock_guard lock(s->mutex);
          s->done = true;
        }
        s->cv.notify_all();
      }
    } done{state};
    {
      const std::lock_guard lock(state->mutex);
      if (state->abandoned) return;
      state->running = true;
    }
    promise.setProgressRange(0, kProgressSteps);
    const ProgressFn progress = [&promise](double fraction) {
      const double f = fraction < 0.0 ? 0.0 : (fraction > 1.0 ? 1.0 : fraction);
      promise.setProgressValue(static_cast<int>(f * kProgressSteps));
      return !promise.isCanceled();
    };
    // The one catch-all of a job: core reports failures as Results, this only guards bad_alloc & co.
    try {
      promise.addResult(work(progress));
    } catch (const std::exception& e) {
      promise.addResult(Result<JobApply>(Error::computation(e.what())));
    } catch (...) {
      promise.addResult(Result<JobApply>(Error::computation("unknown error")));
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
  waitForWorker();
  QCoreApplication::sendPostedEvents(this);
  QCoreApplication::sendPostedEvents(watcher_);
}

void JobRunner::onFinished() {
  auto* w = watcher_;
  // After cancel() the watcher reports "finished" before the worker returned (Qt 6 does not wait
  // for a canceled future); the worker polls its progress callback every few ms, so this wait is
  // short, and afterwards the job is truly over.
  if (w->isCanceled()) waitForWorker();
  busy_ = false;
  emit busyChanged(false);
  const QString title = title_;
  if (w->isCanceled() || w->future().resultCount() == 0) {
    emit cancelled(title);
    return;
  }
  const Result<JobApply> result = w->result();
  if (!result) {
    if (result.error().code == ErrorCode::Cancelled) emit cancelled(title);
    else emit failed(title, result.error());
    return;
  }
  if (*result) (*result)();
  emit finished(title);
}

}  // namespace allanite::ui
