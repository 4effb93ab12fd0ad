// The CSV logs the UI tests write, as text: numbers with to_chars, so no locale applies.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QFile>
#include <QString>
#include <charconv>
#include <string>

namespace allanite::test {

// A CSV file's text, numbers written with to_chars (no locale: a QApplication may have set a
// decimal comma): header, then put() values and endRow().
class CsvText {
 public:
  explicit CsvText(const std::string& header) : text_(header + '\n') {}
  CsvText& put(double v) {
    if (!at_row_start_) text_ += ',';
    char buf[32];
    text_.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
    at_row_start_ = false;
    return *this;
  }
  CsvText& cell(const std::string& raw) {  // a cell as given (a bad value, a text)
    if (!at_row_start_) text_ += ',';
    text_ += raw;
    at_row_start_ = false;
    return *this;
  }
  void endRow() {
    text_ += '\n';
    at_row_start_ = true;
  }
  [[nodiscard]] const std::string& text() const { return text_; }
  // Writes the file; false when it cannot.
  [[nodiscard]] bool save(const QString& path) const {
    QFile f(path);
    return f.open(QIODevice::WriteOnly) && f.write(text_.data(), static_cast<qint64>(text_.size())) == static_cast<qint64>(text_.size());
  }

 private:
  std::string text_;
  bool at_row_start_ = true;
};

}  // namespace allanite::test
