// The variants of a `caldem sweep` (its DIR/sweep_summary.csv): a table of
// their values, status and figures; the selected variant's run shown beside
// it (its status and a plot of its curves); a double click, Enter or Open
// asks for the variant to be opened, with its last saved state when its run
// kept one. Not an editor: access to what the sweep wrote.
#pragma once

#include <QDialog>
#include <QString>
#include <QStringList>

class QLabel;
class QTableWidget;

namespace caldem::widgets {

class SweepDialog : public QDialog {
  Q_OBJECT
 public:
  explicit SweepDialog(QWidget* parent = nullptr);

  // Reads DIR/sweep_summary.csv; returns why it cannot, or an empty string.
  QString load(const QString& dir);
  QTableWidget* table() const { return table_; }
  int variants() const;
  QString scenario_of(int row) const;  // DIR/<variant>/scenario.yaml
  QString state_of(int row) const;     // the run's last states/*.cdst, or empty
  QString run_text() const;            // what the run panel says about the selected variant
  void open_row(int row);              // emits open_variant for the row

 signals:
  void open_variant(const QString& scenario, const QString& state);

 private:
  void show_run(int row);
  QString dir_;
  QStringList variant_dirs_;
  QTableWidget* table_ = nullptr;
  QLabel* run_label_ = nullptr;
  QLabel* plot_ = nullptr;
};

}  // namespace caldem::widgets
