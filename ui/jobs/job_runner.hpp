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
#include <optional>
#include <stdexcept>

#include "allanite/error.hpp"
#include "allanite/progress.hpp"

namespace allanite::ui {

// The work: runs on a worker thread, polls `progress` (false = cancelled) and returns a closure
// that the runner calls on the GUI thread to apply the result (may be empty).
using JobWork = std::function<std::function<void()>(const ProgressFn& progress)>;

// In a job: the value of r; nullopt when r was cancelled (the job then returns an empty closure);
// otherwise throws the error's text, which the runner reports through failed().
template <class T>
std::optional<T> takeOrThrow(Result<T>&& r) {
  if (r) return std::move(r).value();
  if (r.error().code == ErrorCode::Cancelled) return std::nullopt;
  throw std::runtime_error(r.error().toString());
}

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
  void failed(const QString& title, const QString& message);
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
  QFutureWatcher<std::function<void()>>* watcher_ = nullptr;
  QString title_;
  bool busy_ = false;
  quint64 generation_ = 0;
};

}  // namespace allanite::ui
