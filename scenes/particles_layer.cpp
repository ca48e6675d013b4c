#include "scenes/particles_layer.h"

#include <algorithm>

#include <vtkActor.h>
#include <vtkDoubleArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkSphereSource.h>

#include "scenes/color_map.h"

namespace caldem::scenes {
namespace {

// A sphere impostor for the splat mapper: discard outside the unit disc and
// shade with the normal of the sphere under the fragment (light from the
// viewer's upper left), so splats read as balls, not discs.
const char* kSphereSplatShader =
    "//VTK::Color::Impl\n"
    "float r2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
    "if (r2 > 1.0) { discard; }\n"
    "vec3 sphere_normal = vec3(offsetVCVSOutput.xy, sqrt(1.0 - r2));\n"
    "float lambert = max(dot(sphere_normal, normalize(vec3(-0.35, 0.45, 0.82))), 0.0);\n"
    "float highlight = pow(max(dot(sphere_normal, normalize(vec3(-0.2, 0.3, 1.0))), 0.0), 40.0);\n"
    "diffuseColor = diffuseColor * (0.3 + 0.7 * lambert) + vec3(0.35 * highlight);\n"
    "ambientColor = vec3(0.0);\n";

}  // namespace

ParticlesLayer::ParticlesLayer() : actor_(vtkSmartPointer<vtkActor>::New()) {}

vtkScalarsToColors* ParticlesLayer::lookup_table() const { return lut_; }

void ParticlesLayer::update(const SceneSnapshot& s, const RenderView& v) {
  const Key key{s.version, v.color_by, v.color_map, v.range, v.particle_style, v.particle_opacity, v.clip};
  if (key_ && *key_ == key) return;
  key_ = key;

  const ParticleScalars scalars = particle_scalars(s, v.color_by);
  title_ = scalars.title;
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto radius = vtkSmartPointer<vtkDoubleArray>::New();
  radius->SetName("radius_um");
  auto value = vtkSmartPointer<vtkDoubleArray>::New();
  value->SetName("color_value");
  constexpr double um = 1e6;  // pictures are drawn in micrometres
  double lo = INFINITY, hi = -INFINITY;
  for (size_t k = 0; k < s.size(); ++k) {
    if (!in_slab(v.clip, s.position[k])) continue;
    points->InsertNextPoint(s.position[k].x * um, s.position[k].y * um, s.position[k].z * um);
    radius->InsertNextValue(s.radius[k] * um);
    value->InsertNextValue(scalars.values[k]);
    lo = std::min(lo, scalars.values[k]);
    hi = std::max(hi, scalars.values[k]);
  }
  drawn_ = points->GetNumberOfPoints();
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->GetPointData()->AddArray(radius);
  poly->GetPointData()->AddArray(value);

  if (v.color_by == ColorBy::phase) {
    // Only the materials of particles (not of walls) appear in the colour bar.
    uint16_t highest = 0;
    for (uint16_t m : s.material) highest = std::max(highest, m);
    std::vector<std::string> names(s.material_names.begin(),
                                   s.material_names.begin() + std::min<size_t>(highest + 1, s.material_names.size()));
    lut_ = phase_lookup_table(names);
  } else {
    if (v.range) {
      lo = (*v.range)[0];
      hi = (*v.range)[1];
    } else if (!(hi > lo)) {
      lo = std::isfinite(lo) ? lo : 0.0;
      hi = lo + 1.0;
    }
    lut_ = continuous_lookup_table(v.color_map, lo, hi);
  }

  vtkSmartPointer<vtkMapper> mapper;
  if (v.particle_style == ParticleStyle::splats) {
    auto splats = vtkSmartPointer<vtkPointGaussianMapper>::New();
    splats->SetInputData(poly);
    splats->SetScaleArray("radius_um");
    splats->SetScaleFactor(1.0);
    splats->SetEmissive(false);
    splats->SetSplatShaderCode(kSphereSplatShader);
    splats->SetTriangleScale(1.0);
    mapper = splats;
  } else {
    auto sphere = vtkSmartPointer<vtkSphereSource>::New();
    sphere->SetRadius(1.0);
    // Fewer facets for large scenes: at 100k particles each covers few pixels.
    const int res = drawn_ > 30000 ? 10 : 16;
    sphere->SetThetaResolution(res);
    sphere->SetPhiResolution(res * 2 / 3);
    auto glyphs = vtkSmartPointer<vtkGlyph3DMapper>::New();
    glyphs->SetInputData(poly);
    glyphs->SetSourceConnection(sphere->GetOutputPort());
    glyphs->SetScaleArray("radius_um");
    glyphs->SetScaleModeToScaleByMagnitude();
    glyphs->ScalingOn();
    glyphs->OrientOff();
    mapper = glyphs;
  }
  mapper->SetLookupTable(lut_);
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectColorArray("color_value");
  mapper->UseLookupTableScalarRangeOn();
  mapper->ScalarVisibilityOn();
  actor_->SetMapper(mapper);
  vtkProperty* prop = actor_->GetProperty();
  prop->SetOpacity(v.particle_opacity);
  prop->SetAmbient(0.15);
  prop->SetDiffuse(0.8);
  prop->SetSpecular(0.25);
  prop->SetSpecularPower(30.0);
}

}  // namespace caldem::scenes
