// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/region_panel.hpp"

#include <QComboBox>
#include <QEvent>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "allanite/analysis_settings.hpp"
#include "model/analysis_document.hpp"
#include "model/number_format.hpp"

namespace allanite::ui {
namespace {

constexpr int kScopeRole = Qt::UserRole + 1;  // on column 0: the band's scope key ("" = every curve)

// The term of a row (column 0 keeps its name).
Term rowTerm(const QTableWidget* table, int row) {
  return parseTerm(table->item(row, 0)->data(Qt::UserRole).toString().toStdString()).value_or(Term::N);
}

}  // namespace

RegionPanel::RegionPanel(AnalysisDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* layout = new QVBoxLayout(this);
  table_ = new QTableWidget(this);
  table_->setColumnCount(5);
  table_->verticalHeader()->setVisible(false);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  layout->addWidget(table_);
  auto* buttons = new QHBoxLayout;
  remove_ = new QPushButton(this);
  clear_ = new QPushButton(this);
  buttons->addWidget(remove_);
  buttons->addWidget(clear_);
  buttons->addStretch();
  layout->addLayout(buttons);
  retranslate();
  connect(doc_, &AnalysisDocument::settingsChanged, this, &RegionPanel::rebuild);
  connect(doc_, &AnalysisDocument::sessionChanged, this, &RegionPanel::rebuild);
  connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
    if (!building_) commitRow(item->row());
  });
  connect(remove_, &QPushButton::clicked, this, [this]() {
    const int row = table_->currentRow();
    if (row < 0) return;
    AnalysisSettings s = doc_->settings();
    const Term term = rowTerm(table_, row);
    removeBand(s, table_->item(row, 0)->data(kScopeRole).toString(), term);
    doc_->changeSettings(s, tr("Remove %1 region").arg(termText(term)));
  });
  connect(clear_, &QPushButton::clicked, this, [this]() {
    AnalysisSettings s = doc_->settings();
    clearRegions(s);
    doc_->changeSettings(s, tr("Remove all regions"));
  });
}

void RegionPanel::retranslate() {
  table_->setHorizontalHeaderLabels({tr("Term"), tr("τ min (s)"), tr("τ max (s)"), tr("Applies to"), tr("Curves fitted with it")});
  remove_->setText(tr("Remove"));
  remove_->setToolTip(tr("Remove the selected region: its term is fitted outside all regions again"));
  clear_->setText(tr("Remove all"));
  table_->setToolTip(tr("Double-click a bound to edit it; drag on a plot pane with a term selected to draw a region "
                        "for that pane's quantity; “Applies to” narrows it to one axis (every run)"));
  rebuild();
}

void RegionPanel::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(event);
}

QStringList RegionPanel::scopeChoices(const QString& scope, QStringList* keys) const {
  // Every curve (kept for the CLI's regions), each quantity, each axis of the session.
  QStringList labels{tr("Every curve")};
  *keys = QStringList{QString()};
  const Session* session = doc_->session();
  for (const CurveGroup& g : doc_->groups()) {
    labels << tr("%1: all axes").arg(groupTitle(g));
    *keys << g.key;
    if (!session || session->runs.empty()) continue;
    for (int a : g.axes) {
      const std::string& name = session->runs.front().axes[static_cast<std::size_t>(a)].name;
      labels << tr("%1 only (every run)").arg(QString::fromStdString(name));
      *keys << QString::fromStdString(axisRegionKey(name));
    }
  }
  if (!keys->contains(scope)) {  // a scope of axes this session does not have (from a project)
    labels << scope;
    *keys << scope;
  }
  return labels;
}

void RegionPanel::rebuild() {
  building_ = true;
  const AnalysisSettings& s = doc_->settings();
  struct Band {
    QString scope;
    Term term;
    TauRange range;
  };
  QVector<Band> bands;  // every curve's, then each scope's (key order), in term order
  const auto add = [&](const QString& scope, const RegionSet& set) {
    for (Term t : kAllTerms)
      if (const auto& r = set[static_cast<std::size_t>(termIndex(t))]) bands.push_back({scope, t, *r});
  };
  add(QString(), s.fit.regions);
  for (const auto& [scope, set] : s.scoped_regions) add(QString::fromStdString(scope), set);
  table_->setRowCount(static_cast<int>(bands.size()));
  for (int row = 0; row < bands.size(); ++row) {
    const auto& [scope, t, range] = bands[row];
    const QString key = termText(t);
    auto* term = new QTableWidgetItem(tr("%1 region").arg(key));
    term->setData(Qt::UserRole, key);
    term->setData(kScopeRole, scope);
    term->setFlags(term->flags() & ~Qt::ItemIsEditable);
    table_->setItem(row, 0, term);
    QStringList keys;
    const QStringList labels = scopeChoices(scope, &keys);
    auto* box = new QComboBox(table_);
    box->addItems(labels);
    for (int i = 0; i < keys.size(); ++i) box->setItemData(i, keys[i]);
    box->setCurrentIndex(static_cast<int>(keys.indexOf(scope)));
    box->setToolTip(tr("Which curves this band is fitted on"));
    connect(box, &QComboBox::activated, this, [this, scope, t, box](int) { moveBand(scope, t, box->currentData().toString()); });
    table_->setCellWidget(row, 3, box);
    auto* hidden = new QTableWidgetItem(labels.value(static_cast<int>(keys.indexOf(scope))));
    hidden->setFlags(hidden->flags() & ~Qt::ItemIsEditable);
    table_->setItem(row, 3, hidden);  // the scope as text too (copy, tests)
    table_->setItem(row, 1, new QTableWidgetItem(formatValue(range.tau_min, 4)));
    table_->setItem(row, 2, new QTableWidgetItem(formatValue(range.tau_max, 4)));
    const QStringList curves = doc_->curvesOfBand(scope, t);
    auto* applies = new QTableWidgetItem(curves.isEmpty() ? tr("none (narrower bands replace it)") : curves.join(QStringLiteral(", ")));
    applies->setToolTip(curves.join(QLatin1Char('\n')));
    applies->setData(Qt::UserRole, curves);
    applies->setFlags(applies->flags() & ~Qt::ItemIsEditable);
    table_->setItem(row, 4, applies);
  }
  remove_->setEnabled(!bands.isEmpty());
  clear_->setEnabled(!bands.isEmpty());
  building_ = false;
}

void RegionPanel::moveBand(const QString& from, Term term, const QString& to) {
  if (from == to) return;
  AnalysisSettings s = doc_->settings();
  const auto range = bandOf(s, from, term);
  if (!range) return;
  removeBand(s, from, term);
  setBand(s, to, term, *range);
  doc_->changeSettings(s, tr("Apply %1 region to other curves").arg(termText(term)));
}

void RegionPanel::commitRow(int row) {
  bool ok_lo = false, ok_hi = false;
  const double lo = parseNumber(table_->item(row, 1)->text(), &ok_lo);
  const double hi = parseNumber(table_->item(row, 2)->text(), &ok_hi);
  const Term term = rowTerm(table_, row);
  const QString scope = table_->item(row, 0)->data(kScopeRole).toString();
  if (!ok_lo || !ok_hi || !(lo > 0.0) || !(hi > lo)) {
    rebuild();  // refuse: restore the previous bounds
    return;
  }
  AnalysisSettings s = doc_->settings();
  setBand(s, scope, term, TauRange{lo, hi});
  doc_->changeSettings(s, tr("Edit %1 region").arg(termText(term)));
}

}  // namespace allanite::ui
