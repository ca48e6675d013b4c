// Typed fields built from parameter descriptions (contact/registry.h): one row
// per parameter with its name, a value field in the description's unit, the
// unit, and a validation message next to the field. The form owns no engine
// data: it shows values it is given and reports what the user typed. Fields
// that count (steps, seeds, classes: `integer`) accept digits only, show and
// write whole numbers, and reject a value with a fraction.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include <QLabel>
#include <QLineEdit>
#include <QWidget>

#include "core/contact/registry.h"

class QGridLayout;
class QLayout;

namespace caldem::widgets {

// Factor from the display unit to SI (1 for "-" and units the parser does not know).
double unit_scale(const ParamDesc& p);
// A value in SI as the text a scenario file would carry: "0.4", "1.5e+14 N/m3"
// ("20000" for an integer, never "2e+04").
std::string file_text(const ParamDesc& p, double si_value, bool integer = false);
QString display_text(const ParamDesc& p, double si_value, bool integer = false);
// What the user typed into a field of `p` (a number in the display unit, or a
// value with its own unit, "0.2 GPa"), in SI; empty when it is valid, else
// the reason, e.g. "must be in (0, 1], got 1.2" or "must be a whole number".
std::string parse_field(const ParamDesc& p, const QString& text, double& si_value, bool integer = false);

// Takes every item out of `layout` now and deletes its widgets once control
// returns to the event loop (one of them may be emitting the signal that
// asked for the rebuild).
void clear_layout_later(QLayout* layout);

class ParamField : public QObject {
  Q_OBJECT
 public:
  ParamField(const ParamDesc& desc, QGridLayout* grid, int row, QWidget* parent, bool integer = false);
  const ParamDesc& desc() const { return desc_; }
  bool integer() const { return integer_; }
  void set_value(double si_value);  // shows it without reporting an edit
  double value() const { return value_; }
  bool valid() const { return error_.isEmpty(); }
  QString error() const { return error_; }
  QLineEdit* edit() const { return edit_; }
  QLabel* message() const { return message_; }
  void remove_from(QGridLayout* grid);
  // Reports every valid value as it is typed, not only when the field is left.
  void set_live(bool live);

 signals:
  // A valid value the user entered (SI), with the text to write in the file.
  void edited(const QString& name, double si_value, const QString& file_text);

 private:
  ParamDesc desc_;
  bool integer_;
  QLabel* name_;
  QLineEdit* edit_;
  QLabel* unit_;
  QLabel* message_;
  double value_ = 0.0;
  QString error_;
  void commit();
};

// A group of fields for one model's parameter list.
class ParamForm : public QWidget {
  Q_OBJECT
 public:
  explicit ParamForm(QWidget* parent = nullptr);
  // `integers`: the names of the parameters that count (ProcessNumber::integer,
  // the steps of a wall stage, run steps, seeds).
  void build(const std::vector<ParamDesc>& params, const std::map<std::string, double>& values,
             const std::set<std::string>& integers = {});
  ParamField* field(const std::string& name) const;
  const std::vector<ParamField*>& fields() const { return fields_; }
  std::map<std::string, double> values() const;

 signals:
  void edited(const QString& name, double si_value, const QString& file_text);

 private:
  QGridLayout* grid_;
  std::vector<ParamField*> fields_;
};

}  // namespace caldem::widgets
