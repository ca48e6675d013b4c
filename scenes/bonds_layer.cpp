#include "scenes/bonds_layer.h"

#include <algorithm>
#include <cmath>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>

#include "scenes/particles_layer.h"
#include "scenes/periodic_segment.h"

namespace caldem::scenes {

BondsLayer::BondsLayer()
    : intact_(vtkSmartPointer<vtkActor>::New()), broken_(vtkSmartPointer<vtkActor>::New()) {}

void BondsLayer::update(const SceneSnapshot& s, const RenderView& v) {
  const Key key{s.version, v.clip};
  if (key_ && *key_ == key) return;
  key_ = key;
  constexpr double um = 1e6;

  auto points = vtkSmartPointer<vtkPoints>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  auto radius = vtkSmartPointer<vtkDoubleArray>::New();
  radius->SetName("bond_radius");
  auto marks = vtkSmartPointer<vtkPoints>::New();
  intact_drawn_ = broken_drawn_ = 0;
  double mean_radius = 0.0;
  for (double r : s.radius) mean_radius += r;
  mean_radius = s.size() ? mean_radius / s.size() : 1e-6;
  std::vector<Segment> pieces;
  for (const BondLine& b : s.bonds) {
    if (!b.intact) {
      if (!in_slab(v.clip, b.break_point)) continue;
      marks->InsertNextPoint(b.break_point.x * um, b.break_point.y * um, b.break_point.z * um);
      ++broken_drawn_;
      continue;
    }
    const Vec3 a = s.position[b.i];
    const Vec3 e = s.position[b.j] + Vec3{b.shift[0] * s.box_x, b.shift[1] * s.box_y, 0.0};
    if (!in_slab(v.clip, a)) continue;
    pieces.clear();
    clip_to_periodic_cell(a, e, s.box_x, s.box_y, pieces);
    for (const Segment& p : pieces) {
      const vtkIdType ids[2] = {points->InsertNextPoint(p.a.x * um, p.a.y * um, p.a.z * um),
                                points->InsertNextPoint(p.b.x * um, p.b.y * um, p.b.z * um)};
      lines->InsertNextCell(2, ids);
      radius->InsertNextValue(b.radius * um);
      radius->InsertNextValue(b.radius * um);
    }
    ++intact_drawn_;
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(lines);
  poly->GetPointData()->SetScalars(radius);
  auto tubes = vtkSmartPointer<vtkTubeFilter>::New();
  tubes->SetInputData(poly);
  tubes->SetVaryRadiusToVaryRadiusByAbsoluteScalar();
  tubes->SetNumberOfSides(8);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(tubes->GetOutputPort());
  mapper->ScalarVisibilityOff();
  intact_->SetMapper(mapper);
  intact_->GetProperty()->SetColor(0.78, 0.72, 0.55);  // binder-like beige

  auto mark_poly = vtkSmartPointer<vtkPolyData>::New();
  mark_poly->SetPoints(marks);
  auto ball = vtkSmartPointer<vtkSphereSource>::New();
  ball->SetRadius(0.3 * mean_radius * um);
  ball->SetThetaResolution(12);
  ball->SetPhiResolution(8);
  auto mark_mapper = vtkSmartPointer<vtkGlyph3DMapper>::New();
  mark_mapper->SetInputData(mark_poly);
  mark_mapper->SetSourceConnection(ball->GetOutputPort());
  mark_mapper->ScalingOff();
  mark_mapper->ScalarVisibilityOff();
  broken_->SetMapper(mark_mapper);
  broken_->GetProperty()->SetColor(0.85, 0.05, 0.55);  // magenta: distinct from chains and colour maps
}

}  // namespace caldem::scenes
