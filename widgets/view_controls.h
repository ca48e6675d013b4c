// The view's own controls, above the 3-D picture: how the particles show
// (automatic: ghosted while the force chains show; solid; translucent;
// hidden), their drawn size, and the bonds' drawn width. They set the
// VtkWindow's display; the main window's controls (colour, layers, camera)
// set its RenderView.
#pragma once

#include <QWidget>

class QComboBox;
class QSpinBox;

namespace caldem::widgets {

class VtkWindow;

class ViewControls : public QWidget {
  Q_OBJECT
 public:
  explicit ViewControls(VtkWindow* window, QWidget* parent = nullptr);
  QComboBox* particles() const { return particles_; }
  QSpinBox* particle_size() const { return size_; }
  QSpinBox* bond_width() const { return bond_width_; }

 private:
  VtkWindow* window_;
  QComboBox* particles_;
  QSpinBox* size_;
  QSpinBox* bond_width_;
  void apply();
};

}  // namespace caldem::widgets
