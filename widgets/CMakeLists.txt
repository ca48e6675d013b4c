# caldem_widgets: the Qt 6 editors, live 3-D view, live plots and the main
# window of caldem-gui, on top of core and scenes. Linked for the desktop's
# OpenGL through Qt: never with the OSMesa link order of the headless programs.
set(CMAKE_AUTOMOC ON)
add_library(caldem_widgets STATIC
  yaml_splice.cpp
  scenario_document.cpp
  param_form.cpp
  contact_editor.cpp
  contact_presets.cpp
  material_editor.cpp
  flow_layout.cpp
  process_editor.cpp
  gravity_editor.cpp
  recipe_editor.cpp
  vtk_view.cpp
  view_controls.cpp
  qt_render_window.cpp
  live_plots.cpp
  engine_worker.cpp
  run_pictures_gui.cpp
  main_window.cpp
  main_window_editors.cpp
  main_window_edits.cpp
  main_window_files.cpp
  main_window_menus.cpp
  main_window_run.cpp
  sweep_dialog.cpp
)
target_link_libraries(caldem_widgets PUBLIC caldem_scenes caldem_core Qt6::Widgets Qt6::OpenGLWidgets Qt6::Charts)
vtk_module_autoinit(TARGETS caldem_widgets MODULES ${VTK_LIBRARIES})
