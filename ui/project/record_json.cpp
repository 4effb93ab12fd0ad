// SPDX-License-Identifier: GPL-3.0-or-later
#include "project/record_json.hpp"

#include <QJsonArray>
#include <QJsonValue>
#include <QStringList>
#include <cmath>

namespace allanite::ui {
namespace {

QJsonValue num(double v) { return std::isfinite(v) ? QJsonValue(v) : QJsonValue(QJsonValue::Null); }
QString qs(const std::string& s) { return QString::fromStdString(s); }
std::string ss(const QString& s) { return s.toStdString(); }

QJsonObject estimateJson(const Estimate& e) {
  return QJsonObject{{QStringLiteral("value"), num(e.value)}, {QStringLiteral("lo"), num(e.lo)},
                     {QStringLiteral("hi"), num(e.hi)}};
}

QJsonArray stringsJson(const std::vector<std::string>& v) {
  QJsonArray a;
  for (const auto& s : v) a.append(qs(s));
  return a;
}

Estimate readEstimate(JsonReader& r, const QJsonObject& parent, const QString& key, const QString& path) {
  const QJsonObject o = r.object(parent, key, path);
  const QString p = path + QLatin1Char('.') + key;
  return Estimate{r.number(o, QStringLiteral("value"), p), r.number(o, QStringLiteral("lo"), p),
                  r.number(o, QStringLiteral("hi"), p)};
}

QString indexPath(const QString& path, const QString& key, int i) {
  return path + QLatin1Char('.') + key + QLatin1Char('[') + QString::number(i) + QLatin1Char(']');
}

}  // namespace

void JsonReader::fail(const QString& path, const QString& what) {
  if (error_.isEmpty()) error_ = path + QStringLiteral(": ") + what;
}

double JsonReader::number(const QJsonObject& o, const QString& key, const QString& path, bool optional, double fallback) {
  const QJsonValue v = o.value(key);
  if (v.isDouble()) return v.toDouble();
  if (v.isNull()) return kNaN;  // written for NaN
  if (v.isUndefined() && optional) return fallback;
  fail(path + QLatin1Char('.') + key, v.isUndefined() ? ProjectFile::tr("missing number") : ProjectFile::tr("expected a number"));
  return fallback;
}

qint64 JsonReader::integer(const QJsonObject& o, const QString& key, const QString& path, bool optional, qint64 fallback) {
  const QJsonValue v = o.value(key);
  if (v.isDouble()) {
    const double d = v.toDouble();
    if (d == std::floor(d) && std::abs(d) < 9.0e15) return static_cast<qint64>(d);
  }
  if (v.isUndefined() && optional) return fallback;
  fail(path + QLatin1Char('.') + key, v.isUndefined() ? ProjectFile::tr("missing integer") : ProjectFile::tr("expected an integer"));
  return fallback;
}

QString JsonReader::string(const QJsonObject& o, const QString& key, const QString& path, bool optional) {
  const QJsonValue v = o.value(key);
  if (v.isString()) return v.toString();
  if (v.isUndefined() && optional) return {};
  fail(path + QLatin1Char('.') + key, v.isUndefined() ? ProjectFile::tr("missing string") : ProjectFile::tr("expected a string"));
  return {};
}

bool JsonReader::boolean(const QJsonObject& o, const QString& key, const QString& path, bool optional, bool fallback) {
  const QJsonValue v = o.value(key);
  if (v.isBool()) return v.toBool();
  if (v.isUndefined() && optional) return fallback;
  fail(path + QLatin1Char('.') + key, v.isUndefined() ? ProjectFile::tr("missing true/false") : ProjectFile::tr("expected true or false"));
  return fallback;
}

QJsonObject JsonReader::object(const QJsonObject& o, const QString& key, const QString& path, bool optional) {
  const QJsonValue v = o.value(key);
  if (v.isObject()) return v.toObject();
  if (v.isUndefined() && optional) return {};
  fail(path + QLatin1Char('.') + key, v.isUndefined() ? ProjectFile::tr("missing object") : ProjectFile::tr("expected an object"));
  return {};
}

QJsonArray JsonReader::array(const QJsonObject& o, const QString& key, const QString& path, bool optional) {
  const QJsonValue v = o.value(key);
  if (v.isArray()) return v.toArray();
  if (v.isUndefined() && optional) return {};
  fail(path + QLatin1Char('.') + key, v.isUndefined() ? ProjectFile::tr("missing array") : ProjectFile::tr("expected an array"));
  return {};
}

QStringList JsonReader::strings(const QJsonObject& o, const QString& key, const QString& path, bool optional) {
  QStringList out;
  const QJsonArray a = array(o, key, path, optional);
  for (int i = 0; i < a.size(); ++i) {
    if (!a[i].isString()) {
      fail(indexPath(path, key, i), ProjectFile::tr("expected a string"));
      return out;
    }
    out << a[i].toString();
  }
  return out;
}

QJsonObject recordToJson(const AnalysisRecord& r) {
  QJsonObject o;
  o[QStringLiteral("title")] = qs(r.title);
  o[QStringLiteral("session")] = qs(r.session);
  o[QStringLiteral("created_utc")] = qs(r.created_utc);
  o[QStringLiteral("software")] = qs(r.software);

  QJsonArray sources;
  for (const auto& s : r.sources) {
    sources.append(QJsonObject{{QStringLiteral("path"), qs(s.path)},
                               {QStringLiteral("sha256"), qs(s.sha256)},
                               {QStringLiteral("bytes"), static_cast<double>(s.bytes)},
                               {QStringLiteral("rows"), static_cast<double>(s.rows)},
                               {QStringLiteral("rate_hz"), num(s.rate_hz)},
                               {QStringLiteral("duration_s"), num(s.duration_s)},
                               {QStringLiteral("warnings"), stringsJson(s.warnings)}});
  }
  o[QStringLiteral("sources")] = sources;

  QJsonObject settings;
  settings[QStringLiteral("statistic")] = qs(std::string(statisticName(r.settings.stat)));
  settings[QStringLiteral("tau_grid")] = qs(r.settings.tau_grid);
  settings[QStringLiteral("ci_level")] = num(r.settings.ci_level);
  settings[QStringLiteral("fit_method")] = qs(r.settings.fit_method);
  settings[QStringLiteral("terms")] = stringsJson(r.settings.terms);
  QJsonArray imp;
  for (const auto& [k, v] : r.settings.import) imp.append(QJsonArray{qs(k), qs(v)});
  settings[QStringLiteral("import")] = imp;
  o[QStringLiteral("settings")] = settings;

  QJsonArray axes;
  for (const auto& a : r.axes) {
    QJsonObject ax;
    ax[QStringLiteral("run")] = qs(a.run);
    ax[QStringLiteral("axis")] = qs(a.axis);
    ax[QStringLiteral("unit")] = qs(a.unit);
    ax[QStringLiteral("kind")] = qs(a.kind);
    ax[QStringLiteral("tau0")] = num(a.tau0);
    ax[QStringLiteral("samples")] = static_cast<double>(a.samples);
    QJsonArray curve;
    for (const auto& p : a.curve) {
      curve.append(QJsonArray{num(p.tau), static_cast<double>(p.m), static_cast<double>(p.n), num(p.dev),
                              num(p.dev_lo), num(p.dev_hi), num(p.alpha), num(p.edf)});
    }
    ax[QStringLiteral("curve_columns")] = QJsonArray{QStringLiteral("tau"), QStringLiteral("m"), QStringLiteral("n"),
                                                     QStringLiteral("dev"), QStringLiteral("dev_lo"),
                                                     QStringLiteral("dev_hi"), QStringLiteral("alpha"),
                                                     QStringLiteral("edf")};
    ax[QStringLiteral("curve")] = curve;
    ax[QStringLiteral("has_fit")] = a.has_fit;
    ax[QStringLiteral("fit_method")] = qs(a.fit_method);
    ax[QStringLiteral("fit_chi2")] = num(a.fit_chi2);
    QJsonArray terms;
    for (const auto& t : a.terms) {
      QJsonObject to = estimateJson(t.coefficient);
      to[QStringLiteral("term")] = qs(std::string(termName(t.term)));
      to[QStringLiteral("determined")] = t.determined;
      if (t.region) to[QStringLiteral("region")] = QJsonArray{num(t.region->first), num(t.region->second)};
      terms.append(to);
    }
    ax[QStringLiteral("terms")] = terms;
    if (a.gauss_markov) {
      ax[QStringLiteral("gauss_markov")] = QJsonObject{{QStringLiteral("sigma"), num(a.gauss_markov->sigma)},
                                                       {QStringLiteral("correlation"), num(a.gauss_markov->correlation)}};
    }
    ax[QStringLiteral("bias")] = QJsonObject{{QStringLiteral("found"), a.bias.found},
                                             {QStringLiteral("tau_opt"), estimateJson(a.bias.tau_opt)},
                                             {QStringLiteral("avar_min"), estimateJson(a.bias.avar_min)},
                                             {QStringLiteral("sigma_min"), estimateJson(a.bias.sigma_min)},
                                             {QStringLiteral("note"), qs(a.bias.note)}};
    axes.append(ax);
  }
  o[QStringLiteral("axes")] = axes;

  QJsonArray tables;
  for (const auto& t : r.tables) {
    QJsonArray rows;
    for (const auto& row : t.rows) {
      QJsonArray cells;
      for (const auto& c : row.cells) cells.append(estimateJson(c));
      rows.append(QJsonObject{{QStringLiteral("quantity"), qs(row.quantity)},
                              {QStringLiteral("unit"), qs(row.unit)},
                              {QStringLiteral("cells"), cells}});
    }
    tables.append(QJsonObject{{QStringLiteral("title"), qs(t.title)},
                              {QStringLiteral("columns"), stringsJson(t.columns)},
                              {QStringLiteral("rows"), rows}});
  }
  o[QStringLiteral("tables")] = tables;
  o[QStringLiteral("notes")] = stringsJson(r.notes);
  return o;
}

Result<AnalysisRecord> recordFromJson(const QJsonObject& o, const QString& where) {
  JsonReader r(where);
  AnalysisRecord rec;
  const QString& p = where;
  rec.title = ss(r.string(o, QStringLiteral("title"), p));
  rec.session = ss(r.string(o, QStringLiteral("session"), p, true));
  rec.created_utc = ss(r.string(o, QStringLiteral("created_utc"), p, true));
  rec.software = ss(r.string(o, QStringLiteral("software"), p, true));

  const QJsonArray sources = r.array(o, QStringLiteral("sources"), p);
  for (int i = 0; i < sources.size() && !r.failed(); ++i) {
    const QString sp = indexPath(p, QStringLiteral("sources"), i);
    const QJsonObject so = sources[i].toObject();
    SourceRecord s;
    s.path = ss(r.string(so, QStringLiteral("path"), sp));
    s.sha256 = ss(r.string(so, QStringLiteral("sha256"), sp));
    s.bytes = r.integer(so, QStringLiteral("bytes"), sp);
    s.rows = r.integer(so, QStringLiteral("rows"), sp);
    s.rate_hz = r.number(so, QStringLiteral("rate_hz"), sp);
    s.duration_s = r.number(so, QStringLiteral("duration_s"), sp);
    for (const auto& w : r.strings(so, QStringLiteral("warnings"), sp, true)) s.warnings.push_back(ss(w));
    rec.sources.push_back(std::move(s));
  }

  const QJsonObject so = r.object(o, QStringLiteral("settings"), p);
  const QString sp = p + QStringLiteral(".settings");
  const QString stat = r.string(so, QStringLiteral("statistic"), sp);
  if (!r.failed()) {
    auto st = parseStatistic(ss(stat));
    if (!st) r.fail(sp + QStringLiteral(".statistic"), ProjectFile::tr("unknown statistic '%1'").arg(stat));
    else rec.settings.stat = *st;
  }
  rec.settings.tau_grid = ss(r.string(so, QStringLiteral("tau_grid"), sp));
  rec.settings.ci_level = r.number(so, QStringLiteral("ci_level"), sp);
  rec.settings.fit_method = ss(r.string(so, QStringLiteral("fit_method"), sp));
  rec.settings.terms.clear();
  for (const auto& t : r.strings(so, QStringLiteral("terms"), sp)) rec.settings.terms.push_back(ss(t));
  const QJsonArray imp = r.array(so, QStringLiteral("import"), sp, true);
  for (int i = 0; i < imp.size(); ++i) {
    const QJsonArray kv = imp[i].toArray();
    if (kv.size() != 2 || !kv[0].isString() || !kv[1].isString()) {
      r.fail(indexPath(sp, QStringLiteral("import"), i), ProjectFile::tr("expected [name, value]"));
      break;
    }
    rec.settings.import.emplace_back(ss(kv[0].toString()), ss(kv[1].toString()));
  }

  const QJsonArray axes = r.array(o, QStringLiteral("axes"), p);
  for (int i = 0; i < axes.size() && !r.failed(); ++i) {
    const QString ap = indexPath(p, QStringLiteral("axes"), i);
    if (!axes[i].isObject()) {
      r.fail(ap, ProjectFile::tr("expected an object"));
      break;
    }
    const QJsonObject ao = axes[i].toObject();
    AxisRecord a;
    a.run = ss(r.string(ao, QStringLiteral("run"), ap));
    a.axis = ss(r.string(ao, QStringLiteral("axis"), ap));
    a.unit = ss(r.string(ao, QStringLiteral("unit"), ap));
    a.kind = ss(r.string(ao, QStringLiteral("kind"), ap));
    a.tau0 = r.number(ao, QStringLiteral("tau0"), ap);
    a.samples = r.integer(ao, QStringLiteral("samples"), ap);
    const QJsonArray curve = r.array(ao, QStringLiteral("curve"), ap);
    a.curve.reserve(static_cast<std::size_t>(curve.size()));
    for (int k = 0; k < curve.size() && !r.failed(); ++k) {
      const QJsonArray c = curve[k].toArray();
      bool ok = curve[k].isArray() && c.size() == 8;
      for (int j = 0; ok && j < 8; ++j) ok = c[j].isDouble() || (c[j].isNull() && j != 1 && j != 2);
      if (!ok) {
        r.fail(indexPath(ap, QStringLiteral("curve"), k), ProjectFile::tr("expected [tau, m, n, dev, dev_lo, dev_hi, alpha, edf]"));
        break;
      }
      auto d = [&](int j) { return c[j].isNull() ? kNaN : c[j].toDouble(); };
      a.curve.push_back(DevPoint{d(0), static_cast<std::int64_t>(c[1].toDouble()), static_cast<std::int64_t>(c[2].toDouble()),
                                 d(3), d(4), d(5), d(6), d(7)});
    }
    a.has_fit = r.boolean(ao, QStringLiteral("has_fit"), ap);
    a.fit_method = ss(r.string(ao, QStringLiteral("fit_method"), ap, true));
    a.fit_chi2 = r.number(ao, QStringLiteral("fit_chi2"), ap, true);
    const QJsonArray terms = r.array(ao, QStringLiteral("terms"), ap);
    for (int k = 0; k < terms.size() && !r.failed(); ++k) {
      const QString tp = indexPath(ap, QStringLiteral("terms"), k);
      const QJsonObject to = terms[k].toObject();
      TermRecord t;
      const QString name = r.string(to, QStringLiteral("term"), tp);
      auto term = parseTerm(ss(name));
      if (!r.failed() && !term) r.fail(tp + QStringLiteral(".term"), ProjectFile::tr("unknown term '%1'").arg(name));
      if (term) t.term = *term;
      t.coefficient = Estimate{r.number(to, QStringLiteral("value"), tp), r.number(to, QStringLiteral("lo"), tp),
                               r.number(to, QStringLiteral("hi"), tp)};
      t.determined = r.boolean(to, QStringLiteral("determined"), tp);
      if (to.contains(QStringLiteral("region"))) {
        const QJsonArray reg = r.array(to, QStringLiteral("region"), tp);
        if (reg.size() != 2 || !reg[0].isDouble() || !reg[1].isDouble()) r.fail(tp + QStringLiteral(".region"), ProjectFile::tr("expected [tau_min, tau_max]"));
        else t.region = std::make_pair(reg[0].toDouble(), reg[1].toDouble());
      }
      a.terms.push_back(t);
    }
    if (ao.contains(QStringLiteral("gauss_markov"))) {
      const QJsonObject g = r.object(ao, QStringLiteral("gauss_markov"), ap);
      const QString gp = ap + QStringLiteral(".gauss_markov");
      a.gauss_markov = GaussMarkov{r.number(g, QStringLiteral("sigma"), gp), r.number(g, QStringLiteral("correlation"), gp)};
    }
    const QJsonObject b = r.object(ao, QStringLiteral("bias"), ap);
    const QString bp = ap + QStringLiteral(".bias");
    a.bias.found = r.boolean(b, QStringLiteral("found"), bp);
    a.bias.tau_opt = readEstimate(r, b, QStringLiteral("tau_opt"), bp);
    a.bias.avar_min = readEstimate(r, b, QStringLiteral("avar_min"), bp);
    a.bias.sigma_min = readEstimate(r, b, QStringLiteral("sigma_min"), bp);
    a.bias.note = ss(r.string(b, QStringLiteral("note"), bp, true));
    rec.axes.push_back(std::move(a));
  }

  const QJsonArray tables = r.array(o, QStringLiteral("tables"), p, true);
  for (int i = 0; i < tables.size() && !r.failed(); ++i) {
    const QString tp = indexPath(p, QStringLiteral("tables"), i);
    const QJsonObject to = tables[i].toObject();
    StatsTable t;
    t.title = ss(r.string(to, QStringLiteral("title"), tp));
    for (const auto& c : r.strings(to, QStringLiteral("columns"), tp)) t.columns.push_back(ss(c));
    const QJsonArray rows = r.array(to, QStringLiteral("rows"), tp);
    for (int k = 0; k < rows.size() && !r.failed(); ++k) {
      const QString rp = indexPath(tp, QStringLiteral("rows"), k);
      const QJsonObject ro = rows[k].toObject();
      StatsTableRow row;
      row.quantity = ss(r.string(ro, QStringLiteral("quantity"), rp));
      row.unit = ss(r.string(ro, QStringLiteral("unit"), rp));
      const QJsonArray cells = r.array(ro, QStringLiteral("cells"), rp);
      for (int c = 0; c < cells.size() && !r.failed(); ++c) {
        const QString cp = indexPath(rp, QStringLiteral("cells"), c);
        const QJsonObject co = cells[c].toObject();
        row.cells.push_back(Estimate{r.number(co, QStringLiteral("value"), cp), r.number(co, QStringLiteral("lo"), cp),
                                     r.number(co, QStringLiteral("hi"), cp)});
      }
      if (!r.failed() && row.cells.size() != t.columns.size())
        r.fail(rp + QStringLiteral(".cells"), ProjectFile::tr("%1 cells for %2 columns").arg(row.cells.size()).arg(t.columns.size()));
      t.rows.push_back(std::move(row));
    }
    rec.tables.push_back(std::move(t));
  }
  for (const auto& n : r.strings(o, QStringLiteral("notes"), p, true)) rec.notes.push_back(ss(n));

  if (r.failed()) return Error{ErrorCode::Format, ss(r.error()), {}, 0, 0};
  return rec;
}

}  // namespace allanite::ui
