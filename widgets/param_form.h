// Typed fields built from parameter descriptions (contact/registry.h): one row
// per parameter with its name, a value field in the description's unit, the
// unit, and below the rows one message line of the form that names a field
// whose value is not valid, in the field's unit ("diameter: must be > 0 um,
// got -100 um"). The line's space is kept while it is empty, so a message
// never moves the fields under the mouse. The form owns no engine data: it
// shows values it is given and reports what the user typed. A value that is
// not valid is never passed on; it stays red in its field until it is
// corrected or taken back (Esc: the last valid value), and the main window
// refuses to save or run while one is shown (field_problems()). Fields that
// count (steps, seeds, classes: `integer`) accept digits only, show and write
// whole numbers, and reject a value with a fraction.
#pragma once

#include <functional>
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
// the reason in the display unit, e.g. "must be in (0, 1], got 1.2" or
// "must be > 0 bar, got -5 bar" or "must be a whole number".
std::string parse_field(const ParamDesc& p, const QString& text, double& si_value, bool integer = false);
// The range of `p` as the user reads it: "(0, 1]", "> 0 um", "any value".
std::string range_text(const ParamDesc& p, bool integer = false);

// Takes every item out of `layout` now and deletes its widgets once control
// returns to the event loop (one of them may be emitting the signal that
// asked for the rebuild).
void clear_layout_later(QLayout* layout);

// A message of at most `lines` lines that never widens its parent: longer
// text is elided (the whole text is its tooltip). With `keep_space` its
// height is kept while it is hidden.
class MessageLabel : public QLabel {
  Q_OBJECT
 public:
  explicit MessageLabel(QWidget* parent, int lines = 1, bool keep_space = true);
  void show_message(const QString& text);  // empty: hidden
  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 protected:
  void paintEvent(QPaintEvent* e) override;

 private:
  int lines_;
};

// The fields that hold a value the user typed and the scenario does not have
// (red, with a message). Every field of the window reports here; changed()
// fires when one turns red or is cleared.
class FieldProblems : public QObject {
  Q_OBJECT
 public:
  // Marks `edit` (problem empty: clears it).
  void mark(QLineEdit* edit, const QString& problem);
  static QString problem(const QLineEdit* edit);
  static void revert(QLineEdit* edit);  // as Esc in the field
 signals:
  void changed();
};
FieldProblems& field_problems();

// Esc in `edit` while it shows a problem calls `revert` (which puts the last
// valid value back); FieldProblems::revert presses it for every field.
void revert_on_escape(QLineEdit* edit, std::function<void()> revert);

class ParamField : public QObject {
  Q_OBJECT
 public:
  // `message`: the form's message line.
  ParamField(const ParamDesc& desc, QGridLayout* grid, int row, QWidget* parent, MessageLabel* message,
             bool integer = false);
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
  // Back to the last valid value (Esc in the field).
  void revert();

 signals:
  // A valid value the user entered (SI), with the text to write in the file.
  void edited(const QString& name, double si_value, const QString& file_text);
  void problem_changed();

 private:
  ParamDesc desc_;
  bool integer_;
  QLabel* name_;
  QLineEdit* edit_;
  QLabel* unit_;
  MessageLabel* message_;
  double value_ = 0.0;
  QString error_;
  void commit();
  void set_error(const QString& error);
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
  MessageLabel* message() const { return message_; }

 signals:
  void edited(const QString& name, double si_value, const QString& file_text);

 private:
  QGridLayout* grid_;
  MessageLabel* message_;
  std::vector<ParamField*> fields_;
  void show_problems();
};

}  // namespace caldem::widgets
