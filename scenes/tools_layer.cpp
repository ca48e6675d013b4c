#include "scenes/tools_layer.h"

#include <algorithm>
#include <cmath>

#include <vtkActor.h>
#include <vtkOutlineSource.h>
#include <vtkPlaneSource.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>

namespace caldem::scenes {

std::array<double, 6> scene_bounds(const SceneSnapshot& s) {
  double z_lo = INFINITY, z_hi = -INFINITY;
  for (size_t k = 0; k < s.size(); ++k) {
    z_lo = std::min(z_lo, s.position[k].z - s.radius[k]);
    z_hi = std::max(z_hi, s.position[k].z + s.radius[k]);
  }
  for (const WallPlane& w : s.walls) {
    if (w.normal_sign > 0) z_lo = std::min(z_lo, w.z);
    else z_hi = std::max(z_hi, w.z);
  }
  if (!std::isfinite(z_lo)) z_lo = 0.0;
  if (!(z_hi > z_lo)) z_hi = z_lo + std::max(s.box_x, s.box_y);
  return {0.0, s.box_x, 0.0, s.box_y, z_lo, z_hi};
}

ToolsLayer::ToolsLayer() : box_(vtkSmartPointer<vtkActor>::New()) {}

void ToolsLayer::update(const SceneSnapshot& s) {
  if (version_ == s.version) return;
  version_ = s.version;
  constexpr double um = 1e6;
  const std::array<double, 6> b = scene_bounds(s);

  auto outline = vtkSmartPointer<vtkOutlineSource>::New();
  outline->SetBounds(b[0] * um, b[1] * um, b[2] * um, b[3] * um, b[4] * um, b[5] * um);
  auto box_mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  box_mapper->SetInputConnection(outline->GetOutputPort());
  box_->SetMapper(box_mapper);
  box_->GetProperty()->SetColor(0.15, 0.15, 0.15);
  box_->GetProperty()->SetLineWidth(1.0);
  box_->GetProperty()->LightingOff();

  walls_.clear();
  for (const WallPlane& w : s.walls) {
    auto plane = vtkSmartPointer<vtkPlaneSource>::New();
    plane->SetOrigin(0.0, 0.0, w.z * um);
    plane->SetPoint1(s.box_x * um, 0.0, w.z * um);
    plane->SetPoint2(0.0, s.box_y * um, w.z * um);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputConnection(plane->GetOutputPort());
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    if (w.normal_sign > 0) {  // the current collector: copper foil
      actor->GetProperty()->SetColor(0.80, 0.50, 0.30);
      actor->GetProperty()->SetOpacity(0.55);
    } else {                   // a steel plate
      actor->GetProperty()->SetColor(0.55, 0.62, 0.72);
      actor->GetProperty()->SetOpacity(0.30);
    }
    walls_.push_back(actor);
  }
}

}  // namespace caldem::scenes
