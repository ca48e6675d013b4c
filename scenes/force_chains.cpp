#include "scenes/force_chains.h"

#include <algorithm>
#include <cmath>

#include <vtkActor.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkCylinderSource.h>
#include <vtkGlyph3DMapper.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>

#include "scenes/color_map.h"
#include "scenes/particles_layer.h"

namespace caldem::scenes {

ForceChains force_chains(const SceneSnapshot& s, double threshold, const ClipSpec& clip) {
  ForceChains out;
  for (const ContactLine& c : s.contacts) {
    out.max_force = std::max(out.max_force, c.force);
    out.mean_force += c.force;
  }
  if (s.contacts.empty() || out.max_force <= 0.0) return out;
  out.mean_force /= s.contacts.size();
  const double cut = threshold * out.mean_force;
  for (const ContactLine& c : s.contacts) {
    if (c.force <= cut || c.force <= 0.0) continue;
    const Vec3 a = s.position[c.i];
    const Vec3 b = s.position[c.j] + Vec3{c.shift[0] * s.box_x, c.shift[1] * s.box_y, 0.0};
    Vec3 mid = 0.5 * (a + b);
    mid.x -= s.box_x * std::floor(mid.x / s.box_x);
    mid.y -= s.box_y * std::floor(mid.y / s.box_y);
    if (!in_slab(clip, mid)) continue;
    std::vector<Segment> pieces;
    clip_to_periodic_cell(a, b, s.box_x, s.box_y, pieces);
    for (const Segment& p : pieces) out.pieces.push_back({p, c.force / out.max_force});
    ++out.contacts_drawn;
  }
  return out;
}

ForceChainsLayer::ForceChainsLayer() : actor_(vtkSmartPointer<vtkActor>::New()) {}

void ForceChainsLayer::update(const SceneSnapshot& s, const RenderView& v) {
  const Key key{s.version, v.chain_threshold, v.chain_max_radius, v.clip};
  if (key_ && *key_ == key) return;
  key_ = key;

  const ForceChains chains = force_chains(s, v.chain_threshold, v.clip);
  drawn_ = chains.contacts_drawn;
  double mean_radius = 0.0;
  for (double r : s.radius) mean_radius += r;
  mean_radius = s.size() ? mean_radius / s.size() : 1e-6;
  constexpr double um = 1e6;
  const double max_radius_um = (v.chain_max_radius > 0.0 ? v.chain_max_radius : 0.35 * mean_radius) * um;

  // One cylinder glyph per piece, placed at its midpoint, turned along it and
  // scaled to (length, radius, radius): drawn by the glyph mapper from one
  // cylinder, so no tube geometry is built on the CPU.
  auto centres = vtkSmartPointer<vtkPoints>::New();
  centres->SetNumberOfPoints(static_cast<vtkIdType>(chains.pieces.size()));
  auto force = vtkSmartPointer<vtkDoubleArray>::New();
  force->SetName("normalised_force");
  force->SetNumberOfTuples(static_cast<vtkIdType>(chains.pieces.size()));
  auto direction = vtkSmartPointer<vtkDoubleArray>::New();
  direction->SetName("direction");
  direction->SetNumberOfComponents(3);
  direction->SetNumberOfTuples(static_cast<vtkIdType>(chains.pieces.size()));
  auto scale = vtkSmartPointer<vtkDoubleArray>::New();
  scale->SetName("scale");
  scale->SetNumberOfComponents(3);
  scale->SetNumberOfTuples(static_cast<vtkIdType>(chains.pieces.size()));
  double lowest = 1.0;
  for (size_t k = 0; k < chains.pieces.size(); ++k) {
    const ChainPiece& p = chains.pieces[k];
    const Vec3 mid = 0.5 * (p.segment.a + p.segment.b) * um;
    const Vec3 d = (p.segment.b - p.segment.a) * um;
    const vtkIdType id = static_cast<vtkIdType>(k);
    centres->SetPoint(id, mid.x, mid.y, mid.z);
    direction->SetTuple3(id, d.x, d.y, d.z);
    // Line weight scaled by the normalised force (ge2022 fig. 9), with a floor
    // so the weak end of the network stays visible.
    const double r = max_radius_um * std::max(0.12, p.normalised_force);
    scale->SetTuple3(id, norm(d), r, r);
    force->SetValue(id, p.normalised_force);
    lowest = std::min(lowest, p.normalised_force);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(centres);
  poly->GetPointData()->AddArray(force);
  poly->GetPointData()->AddArray(direction);
  poly->GetPointData()->AddArray(scale);

  // A unit cylinder along x, centred at the origin (vtkCylinderSource is along y).
  auto cylinder = vtkSmartPointer<vtkCylinderSource>::New();
  cylinder->SetRadius(1.0);
  cylinder->SetHeight(1.0);
  cylinder->SetResolution(chains.pieces.size() > 100000 ? 6 : 10);
  cylinder->CappingOn();
  auto turn = vtkSmartPointer<vtkTransform>::New();
  turn->RotateZ(-90.0);
  auto along_x = vtkSmartPointer<vtkTransformPolyDataFilter>::New();
  along_x->SetInputConnection(cylinder->GetOutputPort());
  along_x->SetTransform(turn);

  auto mapper = vtkSmartPointer<vtkGlyph3DMapper>::New();
  mapper->SetInputData(poly);
  mapper->SetSourceConnection(along_x->GetOutputPort());
  mapper->SetOrientationArray("direction");
  mapper->SetOrientationModeToDirection();
  mapper->SetScaleArray("scale");
  mapper->SetScaleModeToScaleByVectorComponents();
  mapper->ScalingOn();
  mapper->SetLookupTable(force_chain_lookup_table(std::min(lowest, 0.99)));
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectColorArray("normalised_force");
  mapper->UseLookupTableScalarRangeOn();
  mapper->ScalarVisibilityOn();
  actor_->SetMapper(mapper);
  actor_->GetProperty()->SetAmbient(0.2);
  actor_->GetProperty()->SetDiffuse(0.8);
}

}  // namespace caldem::scenes
