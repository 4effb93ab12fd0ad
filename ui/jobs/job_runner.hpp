// Runs long work off the GUI thread (QtConcurrent::run + QPromise), one job at a time, with
// progress and cancel; the result is applied on the GUI thread only when the job was not cancelled.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>

#include "allanite/error.hpp"
#include "allanite/progress.hpp"

namespace allanite::ui {

// What a job hands back to the GUI thread: a closure that applies its result (may be empty).
using JobApply = std::function<void()>;
// The work: runs on a worker thread, polls `progress` (false = cancelled) and returns the closure,
// or the Error that stopped it (code, file and line reach failed(); Cancelled reaches cancelled()).
using JobWork = std::function<Result<JobApply>(const ProgressFn& progress)>;

// "Io", "Number", ... for messages.
QString errorCodeLabel(ErrorCode code);

class JobRunner : public QObject {
  Q_OBJECT

 public:
  explicit JobRunner(QObject* parent = nullptr);
  ~JobRunner() override;

  [[nodiscard]] bool isBusy() const { return busy_; }
  [[nodiscard]] QString title() const { return title_; }

  // Starts a job; a job already running is cancelled first (its result is dropped).
  void start(const QString& title, JobWork work);
  // Blocks until the current job ended (for tests and shutdown only).
  void waitForFinished();

 public slots:
  void cancel();

 signals:
  void started(const QString& title);
  void progressChanged(double fraction);
  void finished(const QString& title);   // applied
  void cancelled(const QString& title);  // dropped, the previous state stays
  void failed(const QString& title, const allanite::Error& error);
  void busyChanged(bool busy);

 private:
  struct WorkerState {
    std::mutex mutex;
    std::condition_variable cv;
    bool running = false;    // the worker started
    bool abandoned = false;  // cancelled before it started: it must not run
    bool done = false;
  };
  void onFinished();
  void waitForWorker();

  std::shared_ptr<WorkerState> worker_;
  QFutureWatcher<Result<JobApply>>* watcher_ = nullptr;
  QString title_;
  bool busy_ = false;
  quint64 generation_ = 0;
};

}  // namespace allanite::ui
