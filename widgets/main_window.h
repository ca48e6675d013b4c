// The caldem-gui main window: the editors (recipe, materials, contacts,
// process, output) on the left, the live 3-D view with its display controls
// in the middle, the live plots on the right, run controls in the tool bar
// and the run's state in the status bar. It holds the scenario document and
// the resolved scenario; the engine lives in an EngineWorker on its own
// thread. Every change of the document goes through change(), which records
// it for Undo; a value the user typed that is not valid stays red in its
// field, and Save, Run, Step, Reset and Generate refuse to go on while one is
// shown (the scenario does not have it), saying which.
//
// Its definitions by what the user sees: main_window.cpp (construction,
// layout, view controls, status bar), main_window_menus.cpp (menus, tool
// bar), main_window_editors.cpp (the editors' tabs), main_window_edits.cpp
// (the document's edits, Undo, Generate), main_window_files.cpp (files,
// exports) and main_window_run.cpp (run controls, the engine).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>

#include <QElapsedTimer>
#include <QMainWindow>
#include <QPointer>
#include <QThread>

#include "core/model/scenario.h"
#include "widgets/scenario_document.h"

class QAction;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QMenu;
class QMessageBox;
class QSpinBox;
class QSplitter;
class QTabWidget;
class QTimer;
class QToolBar;
class QUndoStack;

namespace caldem::widgets {

class ContactEditor;
struct ContactPreset;
class EngineWorker;
class LivePlots;
class MaterialEditor;
class ProcessEditor;
class RecipeEditor;
class RunPicturesGui;
class SweepDialog;
class VtkView;
class ParamForm;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Files. open_file shows the loader's message in a dialog and changes
  // nothing when the file is bad; returns whether it opened.
  bool open_file(const QString& path);
  // A state a run saved (RUN/states/state_N.cdst): opens the run's scenario
  // (its summary.json names it; a relative name is looked up from the run's
  // folder and the folders above it) and continues the run from that state,
  // bit for bit as `caldem run --resume` does: the engine runs the scenario as
  // the file gives it (a recipe is generated again, same seed, same
  // structure) and adopts the state. Run goes on to the scenario's end, Reset
  // goes back to its time 0.
  bool open_state(const QString& path);
  bool save_to(const QString& path);
  // A sweep's folder (caldem sweep --out DIR): a dialog of its variants; one
  // opens with its last saved state if its run kept one, else its scenario.
  // Returns the dialog, or nullptr after showing why DIR is not a sweep.
  SweepDialog* open_sweep(const QString& dir);
  void new_scenario();
  const ScenarioDocument& document() const { return doc_; }
  const std::optional<Scenario>& scenario() const { return scenario_; }
  QUndoStack* undo_stack() const { return undo_; }

  // Run controls.
  void run();
  void pause();
  void step_n(int64_t n);
  void reset();
  // Generate (Recipe tab): builds the recipe's structure on its own thread;
  // cancel_generation stops it at its next growth step. A recipe that makes
  // binder bonds while no contact entry names a bond law first asks whether
  // to add one (the bonds would be dropped, as caldem run drops them).
  void generate();
  void cancel_generation();
  bool generating() const { return generating_; }
  const std::optional<Scenario>& generated() const { return generated_; }
  bool running() const { return running_; }
  int64_t current_step() const { return current_step_; }
  void set_output_dir(const QString& dir);
  QString output_dir() const { return out_dir_; }
  void set_publish_hz(double hz);  // snapshots per second while running (default 15)

  // The fields that show a value the scenario does not have (not valid), as
  // "name: reason" in the field's unit.
  QStringList invalid_fields() const;
  // Puts the last valid value back into every such field.
  void take_back_invalid_fields();

  // Export: the 3-D view drawn offscreen at width x height (emits
  // picture_exported when it is written); the live curves as CSV and the
  // plots as PNG into `dir` (returns the files written).
  void export_picture(const QString& path, int width, int height);
  QStringList export_plots(const QString& dir);

  // Brings an editor tab to the front: "Recipe", "Materials", "Contacts", "Process" or "Output".
  void show_editor(const QString& tab);
  ContactEditor* contact_editor() const { return contacts_; }
  RecipeEditor* recipe_editor() const { return recipe_; }
  ProcessEditor* process_editor() const { return process_; }
  MaterialEditor* material_editor() const { return materials_; }
  ParamForm* output_form() const { return output_form_; }
  LivePlots* plots() const { return plots_; }
  VtkView* view() const { return view_; }
  QMessageBox* error_dialog() const { return error_dialog_; }
  QMessageBox* question_dialog() const { return question_; }
  void set_ask_on_close(bool ask) { ask_on_close_ = ask; }
  QString status_text() const;
  // The whole window as the user sees it, with the 3-D view (a native GL
  // window that QWidget::grab leaves out) drawn in.
  QImage grab_window();

  static QStringList example_files();

 signals:
  void run_stopped();
  void outputs_written(const QString& dir);
  void generation_finished(const QString& outcome);  // "done", "cancelled" or "failed"
  void picture_exported(const QString& path, const QString& problem);

 protected:
  void closeEvent(QCloseEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;

 private:
  ScenarioDocument doc_;
  std::optional<Scenario> scenario_;   // the document, resolved
  std::optional<Scenario> generated_;  // with a structure from Generate
  std::string generated_recipe_;       // recipe_key() of what Generate built
  std::string resume_from_;            // the state the next engine adopts (open_state)
  std::string resume_after_generate_;  // a state to continue once the structure is generated again
  QUndoStack* undo_ = nullptr;
  QThread worker_thread_;
  EngineWorker* worker_ = nullptr;
  // The `render:` pictures of the current engine's run, drawn on their own thread.
  QThread pictures_thread_;
  RunPicturesGui* pictures_ = nullptr;
  RunPicturesGui* exports_ = nullptr;  // Export picture, on the same thread
  QStringList run_files_;              // the run's CSV and JSON files, until the pictures are done
  bool running_ = false;
  QElapsedTimer status_clock_;  // the last status label update
  int64_t current_step_ = 0;
  int64_t edits_seen_ = 0;
  uint64_t epoch_ = 0;       // of the engine the GUI shows
  bool fresh_view_ = false;  // a new document: its first snapshot resets the camera
  QString last_edit_;
  QString out_dir_;
  bool out_dir_custom_ = false;
  bool ask_on_close_ = true;
  bool generating_ = false;
  uint64_t generation_ = 0;  // of the build whose result the GUI waits for
  std::shared_ptr<std::atomic<bool>> cancel_generation_;
  std::vector<QPointer<QThread>> generate_threads_;  // a cancelled one may still be ending

  QSplitter* split_ = nullptr;
  bool split_moved_ = false;  // by the user: the window keeps their sizes
  QTabWidget* tabs_ = nullptr;
  RecipeEditor* recipe_ = nullptr;
  MaterialEditor* materials_ = nullptr;
  ContactEditor* contacts_ = nullptr;
  ProcessEditor* process_ = nullptr;
  ParamForm* output_form_ = nullptr;
  QLineEdit* out_dir_edit_ = nullptr;
  QLabel* out_dir_note_ = nullptr;
  VtkView* view_ = nullptr;
  LivePlots* plots_ = nullptr;
  QMessageBox* error_dialog_ = nullptr;
  QMessageBox* question_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QAction *run_action_, *pause_action_, *step_action_, *reset_action_, *run_pause_action_;
  QSpinBox* step_count_ = nullptr;
  QComboBox *color_by_, *color_map_, *style_;
  QCheckBox *chains_, *bonds_, *tools_, *box_, *clip_;
  QDoubleSpinBox *threshold_, *clip_lo_, *clip_hi_;
  QComboBox* clip_axis_;
  QLabel *time_label_, *step_label_, *rate_label_, *eta_label_, *inertial_label_, *message_label_;

  void build_menus();
  // New and Open as File and the tool bar give them: unsaved changes first
  // saved or let go (maybe_save), Open then asks for the file.
  void new_asked();
  void open_asked();
  void build_toolbar();
  void build_run_controls(QToolBar* bar);  // Run, Pause, Step N, Reset and Space
  void start_threads();                    // the engine's and the pictures' threads
  QWidget* build_editors();
  QWidget* build_view_panel();
  QWidget* build_output_tab();
  void build_status_bar();
  void load_document(ScenarioDocument doc);
  void rebuild_editors();
  void rebuild_output_form();
  void refresh_title();
  void add_recent(const QString& path);
  void refresh_recent_menu();
  bool maybe_save();
  bool save_as_dialog();
  void save();
  void show_error(const QString& title, const QString& text);
  void show_message(const QString& text, bool error = false);
  // True (with a dialog naming the fields) when fields hold values that are not valid.
  bool refuse_while_invalid(const QString& action);
  void picture_dialog();
  void plots_dialog();
  void show_empty_view();
  void reset_status();
  QString default_output_dir() const;
  QString save_folder() const;
  void apply_view_controls();
  void on_published();
  void on_stopped();
  void start_engine(const Scenario& s);
  // What the structure Generate builds depends on: the electrode section, the
  // seed, and whether a bond law keeps its bonds (run/prepare.h).
  std::string recipe_key() const;
  // The engine's scenario after Generate: the structure it built (particles,
  // bonds, its box) under everything else as the document has it now, the
  // process set up on it as a fresh start does. `note` says what of the
  // structure no longer matches the document. Throws when the process cannot
  // be set up on it.
  Scenario on_generated_structure(QString& note) const;
  void start_generation();
  void drop_pictures();
  void outputs_done(const QString& dir, const QStringList& files);
  void update_run_actions();
  // Edits from the editors. change() runs `edit` on the document and records
  // what it did for Undo; consecutive changes with the same non-empty
  // `merge` key (the keystrokes of one field) are one step.
  void change(const QString& what, const std::function<void()>& edit, const QString& merge = {});
  // Undo and Redo: the document as it was, resolved, the editors rebuilt and
  // the contact laws that differ sent to the engine.
  void restore_document(const std::string& text, const QString& what);
  // Returns the loader's message when the document no longer resolves.
  QString edit_scalar(const YamlPath& path, const QString& text, bool resolve_now);
  // The scenario's gravity (ProcessEditor's gravity editor): the document with
  // the new components is read by the core loader first, and the edit is
  // refused (the loader's message returned, the document unchanged) when it
  // brings a problem. No components: the key goes.
  QString edit_gravity(const QStringList& components);
  void set_wall_rigid(int wall, bool rigid);
  void contact_changed(int entry, const QString& what);
  // After an entry or a phase was added or removed: resolved again, the editor rebuilt.
  void contacts_restructured(const QString& what);
  void recipe_restructured(const QString& what);
  void process_restructured();
  void apply_contact_preset(int entry, const ContactPreset& preset);
  void add_bond_law_and_generate();
  std::vector<int> bonded_entries() const;
  friend class DocumentChange;
};

}  // namespace caldem::widgets
