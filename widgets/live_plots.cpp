#include "widgets/live_plots.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <QChart>
#include <QChartView>
#include <QLegendMarker>
#include <QLineSeries>
#include <QScatterSeries>
#include <QTimer>
#include <QValueAxis>
#include <QVBoxLayout>

namespace caldem::widgets {

namespace {

QChartView* view_of(QChart* chart, QWidget* parent) {
  auto* v = new QChartView(chart, parent);
  v->setRenderHint(QPainter::Antialiasing);
  v->setMinimumHeight(150);
  return v;
}

void fit(QValueAxis* axis, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return;
  if (hi - lo < 1e-300 + 1e-12 * std::max(std::abs(lo), std::abs(hi))) {
    const double pad = std::max(std::abs(hi) * 0.05, 1e-30);
    lo -= pad;
    hi += pad;
  }
  const double margin = 0.04 * (hi - lo);
  axis->setRange(lo == 0.0 ? 0.0 : lo - margin, hi + margin);
  axis->applyNiceNumbers();
}

}  // namespace

LivePlots::LivePlots(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  make_chart(process_, "Process: plate force against plate position", "plate position [um]", "force [N]",
             {{"plate force", QColor(200, 60, 30)}});
  make_chart(energy_, "Kinetic energy", "time [us]", "kinetic energy [J]", {{"kinetic energy", QColor(30, 90, 170)}});
  make_chart(counts_, "Contacts and bonds", "time [us]", "count",
             {{"contacts", QColor(40, 140, 70)}, {"bonds intact", QColor(130, 60, 160)},
              {"bonds broken", QColor(220, 140, 20)}});
  process_view_ = view_of(process_.chart, this);
  energy_view_ = view_of(energy_.chart, this);
  counts_view_ = view_of(counts_.chart, this);
  process_view_->setObjectName("plot_process");
  layout->addWidget(process_view_, 1);
  layout->addWidget(energy_view_, 1);
  layout->addWidget(counts_view_, 1);
  // Curves are redrawn at a steady rate (1 Hz), however fast samples arrive:
  // each redraw lays out three charts on the GUI thread, beside the engine.
  auto* timer = new QTimer(this);
  connect(timer, &QTimer::timeout, this, [this] {
    if (dirty_) redraw();
  });
  timer->start(1000);
}

void LivePlots::make_chart(Chart& c, const QString& title, const QString& x, const QString& y,
                           const std::vector<std::pair<QString, QColor>>& curves) {
  c.chart = new QChart();
  c.chart->setTitle(title);
  c.chart->setMargins(QMargins(4, 4, 4, 4));
  c.chart->legend()->setAlignment(Qt::AlignTop);
  c.chart->legend()->setFont(QFont(c.chart->legend()->font().family(), 8));
  c.x = new QValueAxis();
  c.x->setTitleText(x);
  c.x->setLabelFormat("%.4g");
  c.y = new QValueAxis();
  c.y->setTitleText(y);
  c.y->setLabelFormat("%.3g");
  c.chart->addAxis(c.x, Qt::AlignBottom);
  c.chart->addAxis(c.y, Qt::AlignLeft);
  for (const auto& [name, color] : curves) {
    auto* s = new QLineSeries();
    s->setName(name);
    s->setPen(QPen(color, 2));
    c.chart->addSeries(s);
    s->attachAxis(c.x);
    s->attachAxis(c.y);
    c.series.push_back(s);
  }
  c.edits = new QScatterSeries();
  c.edits->setName("parameter changed");
  c.edits->setMarkerShape(QScatterSeries::MarkerShapeRectangle);
  c.edits->setMarkerSize(9);
  c.edits->setColor(QColor(0, 0, 0));
  c.chart->addSeries(c.edits);
  c.edits->attachAxis(c.x);
  c.edits->attachAxis(c.y);
  c.chart->legend()->markers(c.edits).front()->setVisible(false);
}

void LivePlots::clear() {
  samples_.clear();
  marks_ = 0;
  for (Chart* c : {&process_, &energy_, &counts_}) {
    for (QLineSeries* s : c->series) s->clear();
    c->edits->clear();
    c->chart->legend()->markers(c->edits).front()->setVisible(false);
  }
  dirty_ = true;
}

void LivePlots::add(const LiveSample& s) {
  if (s.has_plate && s.curve != labelled_) label_process(s.curve);
  samples_.push_back(s);
  dirty_ = true;
}

QString LivePlots::process_title() const { return process_.chart->title(); }

// Titles, axis and legend of the process plot for what it shows.
void LivePlots::label_process(ProcessCurve curve) {
  labelled_ = curve;
  struct Labels {
    const char *title, *x, *series;
  };
  const Labels l = curve == ProcessCurve::punch ? Labels{"Process: punch force against the punch face height",
                                                         "punch face [um]", "punch force"}
                   : curve == ProcessCurve::roll ? Labels{"Process: roll force (z) against the roll axis position",
                                                          "roll axis x [um]", "roll force"}
                   : curve == ProcessCurve::nip  ? Labels{"Process: roll force on the element against its position along the nip",
                                                          "position along the nip [um]", "roll force"}
                                                 : Labels{"Process: plate force against plate position",
                                                          "plate position [um]", "plate force"};
  process_.chart->setTitle(l.title);
  process_.x->setTitleText(l.x);
  process_.series.front()->setName(l.series);
}

void LivePlots::mark_edit(const QString& what) {
  if (samples_.empty()) return;
  const LiveSample& s = samples_.back();
  if (s.has_plate) process_.edits->append(s.plate_z * 1e6, s.plate_force);
  energy_.edits->append(s.time * 1e6, s.kinetic_energy);
  counts_.edits->append(s.time * 1e6, s.contacts);
  for (Chart* c : {&process_, &energy_, &counts_}) {
    c->chart->legend()->markers(c->edits).front()->setVisible(true);
    c->edits->setName("parameter changed (" + what + ")");
  }
  ++marks_;
  dirty_ = true;
}

void LivePlots::redraw() {
  dirty_ = false;
  // At most ~1000 points per curve (a chart is a few hundred pixels wide; each
  // point is stroked on the GUI thread): a stride over the samples, the last one always in.
  const size_t n = samples_.size();
  const size_t stride = std::max<size_t>(1, n / 1000);
  QList<QPointF> force, energy, contacts, intact, broken;
  double px_lo = 1e300, px_hi = -1e300, py_lo = 1e300, py_hi = -1e300;
  double e_hi = 0.0, c_hi = 0.0;
  bool bonds = false;
  std::vector<size_t> picks;
  for (size_t k = 0; k < n; k += stride) picks.push_back(k);
  if (n > 0 && picks.back() != n - 1) picks.push_back(n - 1);
  for (size_t k : picks) {
    const LiveSample& s = samples_[k];
    const double t = s.time * 1e6;
    if (s.has_plate) {
      force.append({s.plate_z * 1e6, s.plate_force});
      px_lo = std::min(px_lo, s.plate_z * 1e6);
      px_hi = std::max(px_hi, s.plate_z * 1e6);
      py_lo = std::min(py_lo, s.plate_force);
      py_hi = std::max(py_hi, s.plate_force);
    }
    energy.append({t, s.kinetic_energy});
    contacts.append({t, s.contacts});
    intact.append({t, s.bonds_intact});
    broken.append({t, s.bonds_broken});
    e_hi = std::max(e_hi, s.kinetic_energy);
    c_hi = std::max({c_hi, s.contacts, s.bonds_intact, s.bonds_broken});
    bonds |= s.bonds_intact > 0 || s.bonds_broken > 0;
  }
  process_.series[0]->replace(force);
  energy_.series[0]->replace(energy);
  counts_.series[0]->replace(contacts);
  counts_.series[1]->replace(bonds ? intact : QList<QPointF>{});
  counts_.series[2]->replace(bonds ? broken : QList<QPointF>{});
  if (n == 0) return;
  const double t0 = samples_.front().time * 1e6, t1 = samples_.back().time * 1e6;
  if (!force.isEmpty()) {
    fit(process_.x, px_lo, px_hi);
    fit(process_.y, std::min(0.0, py_lo), py_hi);
  }
  fit(energy_.x, t0, t1);
  fit(energy_.y, 0.0, e_hi);
  fit(counts_.x, t0, t1);
  fit(counts_.y, 0.0, std::max(1.0, c_hi));
}

}  // namespace caldem::widgets
