// Live curves (Qt Charts) of a running scenario: the process curve (force on
// the plate against its position), the kinetic energy, and the contact and
// bond counts against time. Points come from the samples the engine worker
// publishes; parameter changes made during the run are marked on every curve.
#pragma once

#include <vector>

#include <QWidget>

class QChart;
class QChartView;
class QLineSeries;
class QScatterSeries;
class QValueAxis;
class QLogValueAxis;

namespace caldem::widgets {

// What the process plot shows: the plate (a wall facing down), the punch or
// the roll (the scenario's first tool), or the roll over a nip element
// against the element's position along the nip (process/nip.h).
enum class ProcessCurve { plate, punch, roll, nip };

struct LiveSample {
  double time = 0.0;  // s
  int64_t step = 0;
  double kinetic_energy = 0.0;  // J
  double contacts = 0.0, bonds_intact = 0.0, bonds_broken = 0.0;
  bool has_plate = false;
  double plate_z = 0.0, plate_force = 0.0;  // m, N (pushing on the particles: positive)
  ProcessCurve curve = ProcessCurve::plate;  // plate_z is the punch face, the roll axis x, the nip position
  double max_overlap = 0.0;                 // m
};

class LivePlots : public QWidget {
  Q_OBJECT
 public:
  explicit LivePlots(QWidget* parent = nullptr);
  void clear();
  void add(const LiveSample& s);
  void mark_edit(const QString& what);  // at the last sample
  size_t points() const { return samples_.size(); }
  size_t edit_marks() const { return marks_; }
  QString process_title() const;
  QChartView* process_view() const { return process_view_; }

 private:
  struct Chart {
    QChart* chart = nullptr;
    QValueAxis* x = nullptr;
    QValueAxis* y = nullptr;
    std::vector<QLineSeries*> series;
    QScatterSeries* edits = nullptr;
  };
  Chart process_, energy_, counts_;
  QChartView *process_view_, *energy_view_, *counts_view_;
  std::vector<LiveSample> samples_;
  ProcessCurve labelled_ = ProcessCurve::plate;
  void label_process(ProcessCurve curve);
  size_t marks_ = 0;
  bool dirty_ = false;
  void make_chart(Chart& c, const QString& title, const QString& x, const QString& y,
                  const std::vector<std::pair<QString, QColor>>& curves);
  void redraw();
};

}  // namespace caldem::widgets
