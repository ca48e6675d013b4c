#include "scenes/scene.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkPropCollection.h>
#include <vtkRendererCollection.h>
#include <vtkLookupTable.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include "core/io/atomic_file.h"

#include "scenes/camera.h"

namespace caldem::scenes {

Scene::Scene()
    : renderer_(vtkSmartPointer<vtkRenderer>::New()),
      annotation_(vtkSmartPointer<vtkTextActor>::New()),
      color_bar_(vtkSmartPointer<vtkScalarBarActor>::New()),
      legend_anchor_(vtkSmartPointer<vtkCoordinate>::New()),
      legend_title_(vtkSmartPointer<vtkTextActor>::New()) {
  renderer_->SetBackground(1.0, 1.0, 1.0);  // white, like the figures of the papers
  renderer_->UseFXAAOn();
  renderer_->AddActor(particles_.actor());
  renderer_->AddActor(chains_.actor());
  renderer_->AddActor(bonds_.intact_actor());
  renderer_->AddActor(bonds_.broken_actor());
  renderer_->AddActor(tools_.cell_box());
  renderer_->AddViewProp(annotation_);
  renderer_->AddViewProp(color_bar_);

  vtkTextProperty* text = annotation_->GetTextProperty();
  text->SetColor(0.1, 0.1, 0.1);
  text->SetFontFamilyToArial();
  text->SetJustificationToLeft();
  text->SetVerticalJustificationToTop();
  annotation_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  annotation_->GetPositionCoordinate()->SetValue(0.015, 0.975);

  color_bar_->SetOrientationToVertical();
  color_bar_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  color_bar_->GetPositionCoordinate()->SetValue(0.86, 0.12);
  color_bar_->SetWidth(0.07);
  color_bar_->SetHeight(0.76);
  color_bar_->SetNumberOfLabels(5);
  color_bar_->SetLabelFormat("%-#6.3g");
  color_bar_->UnconstrainedFontSizeOn();
  color_bar_->SetTextPositionToPrecedeScalarBar();  // labels left of the bar, inside the picture
  color_bar_->AnnotationTextScalingOff();
  for (vtkTextProperty* p : {color_bar_->GetTitleTextProperty(), color_bar_->GetLabelTextProperty(),
                             color_bar_->GetAnnotationTextProperty()}) {
    p->SetColor(0.1, 0.1, 0.1);
    p->SetFontFamilyToArial();
    p->ShadowOff();
    p->BoldOff();
    p->ItalicOff();
  }

  // The legend's block starts where the colour bar's title would be.
  legend_anchor_->SetCoordinateSystemToNormalizedViewport();
  legend_anchor_->SetValue(0.82, 0.93);
  legend_title_->SetInput("phase");
  legend_title_->GetPositionCoordinate()->SetCoordinateSystemToDisplay();
  legend_title_->GetPositionCoordinate()->SetReferenceCoordinate(legend_anchor_);
  vtkTextProperty* title = legend_title_->GetTextProperty();
  title->SetColor(0.1, 0.1, 0.1);
  title->SetFontFamilyToArial();
  title->SetJustificationToLeft();
  title->SetVerticalJustificationToTop();
  legend_title_->SetVisibility(false);
  renderer_->AddViewProp(legend_title_);
}

std::string Scene::annotation_text(const SceneSnapshot& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%s\nt = %.4g us   step %lld   %zu particles", s.scenario_name.c_str(), s.time * 1e6,
                static_cast<long long>(s.step), s.size());
  std::string text = buf;
  for (const WallPlane& w : s.walls) {
    if (w.normal_sign > 0) continue;
    const double area = s.box_x * s.box_y;
    std::snprintf(buf, sizeof buf, "\n%s: F = %.3g N   p = %.3g MPa   strain %.3f", w.name.c_str(),
                  std::abs(w.force_z), area > 0 ? std::abs(w.force_z) / area * 1e-6 : 0.0, s.strain);
    text += buf;
  }
  for (const ToolShape& t : s.tools) {
    if (t.kind == ToolSpec::Kind::roll)
      std::snprintf(buf, sizeof buf, "\n%s: F = %.3g N   axis at x = %.4g um", t.name.c_str(), std::abs(t.force.z),
                    t.axis_x * 1e6);
    else
      std::snprintf(buf, sizeof buf, "\n%s: F = %.3g N   face at z = %.4g um", t.name.c_str(), std::abs(t.force.z),
                    t.z * 1e6);
    text += buf;
  }
  return text;
}

void Scene::update(const SceneSnapshot& s, const RenderView& v) {
  const LayerSet& on = v.layers;
  particles_.actor()->SetVisibility(on.particles);
  if (on.particles) particles_.update(s, v);
  chains_.actor()->SetVisibility(on.force_chains);
  if (on.force_chains) chains_.update(s, v);
  bonds_.intact_actor()->SetVisibility(on.bonds);
  bonds_.broken_actor()->SetVisibility(on.bonds);
  if (on.bonds) bonds_.update(s, v);

  tools_.update(s);
  tools_.cell_box()->SetVisibility(on.cell_box);
  // Wall and tool actors are rebuilt per snapshot; swap them in the renderer.
  vtkPropCollection* props = renderer_->GetViewProps();
  for (auto& kept : tool_actors_) props->RemoveItem(kept);
  tool_actors_.clear();
  if (on.tools)
    for (const auto* actors : {&tools_.walls(), &tools_.tools()})
      for (const auto& a : *actors) {
        renderer_->AddActor(a);
        tool_actors_.push_back(a);
      }

  annotation_->SetVisibility(on.annotation);
  annotation_->SetInput(annotation_text(s).c_str());
  const bool bar = on.color_bar && on.particles && particles_.lookup_table();
  const bool categories = bar && v.color_by == ColorBy::phase;
  color_bar_->SetVisibility(bar && !categories);
  if (bar && !categories) {
    color_bar_->SetLookupTable(particles_.lookup_table());
    color_bar_->SetTitle(particles_.scalar_title().c_str());
    color_bar_->SetDrawAnnotations(false);
    color_bar_->SetNumberOfLabels(5);
  }
  update_phase_legend(categories);
}

// One entry per annotated value of the phase table (scenes/color_map.h).
void Scene::update_phase_legend(bool show) {
  vtkScalarsToColors* lut = show ? particles_.lookup_table() : nullptr;
  const int n = lut ? static_cast<int>(lut->GetNumberOfAnnotatedValues()) : 0;
  legend_title_->SetVisibility(n > 0);
  for (int k = 0; k < n || k < static_cast<int>(legend_.size()); ++k) {
    if (k >= static_cast<int>(legend_.size())) {
      LegendEntry e{vtkSmartPointer<vtkActor2D>::New(), vtkSmartPointer<vtkTextActor>::New()};
      auto mapper = vtkSmartPointer<vtkPolyDataMapper2D>::New();
      mapper->SetInputData(vtkSmartPointer<vtkPolyData>::New());
      e.swatch->SetMapper(mapper);
      for (vtkActor2D* a : {e.swatch.Get(), static_cast<vtkActor2D*>(e.name.Get())}) {
        a->GetPositionCoordinate()->SetCoordinateSystemToDisplay();
        a->GetPositionCoordinate()->SetReferenceCoordinate(legend_anchor_);
      }
      vtkTextProperty* text = e.name->GetTextProperty();
      text->SetColor(0.1, 0.1, 0.1);
      text->SetFontFamilyToArial();
      text->SetJustificationToLeft();
      text->SetVerticalJustificationToCentered();
      renderer_->AddViewProp(e.swatch);
      renderer_->AddViewProp(e.name);
      legend_.push_back(e);
    }
    LegendEntry& e = legend_[k];
    const bool used = k < n;
    e.swatch->SetVisibility(used);
    e.name->SetVisibility(used);
    if (!used) continue;
    const vtkVariant value = lut->GetAnnotatedValue(k);
    double rgba[4];
    lut->GetIndexedColor(lut->GetAnnotatedValueIndex(value), rgba);
    e.swatch->GetProperty()->SetColor(rgba[0], rgba[1], rgba[2]);
    e.name->SetInput(lut->GetAnnotation(k).c_str());
  }
  layout_phase_legend();
}

void Scene::layout_phase_legend() {
  const double px = font_pixels_;
  const double title = 1.5 * px, line = 1.45 * px, side = 0.95 * px;
  legend_title_->GetTextProperty()->SetFontSize(font_pixels_);
  legend_title_->GetPositionCoordinate()->SetValue(0.0, 0.0);
  for (size_t k = 0; k < legend_.size(); ++k) {
    const double centre = -(title + (k + 0.5) * line);
    auto square = vtkSmartPointer<vtkPoints>::New();
    for (auto [x, y] : {std::pair{0.0, 0.0}, {side, 0.0}, {side, side}, {0.0, side}}) square->InsertNextPoint(x, y, 0.0);
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    const vtkIdType corners[4] = {0, 1, 2, 3};
    cells->InsertNextCell(4, corners);
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(square);
    poly->SetPolys(cells);
    static_cast<vtkPolyDataMapper2D*>(legend_[k].swatch->GetMapper())->SetInputData(poly);
    legend_[k].swatch->GetPositionCoordinate()->SetValue(0.0, centre - side / 2);
    legend_[k].name->GetTextProperty()->SetFontSize(font_pixels_ * 9 / 10);
    legend_[k].name->GetPositionCoordinate()->SetValue(side + 0.5 * px, centre);
  }
}

void Scene::set_font_size(int pixels) {
  annotation_->GetTextProperty()->SetFontSize(pixels);
  color_bar_->GetTitleTextProperty()->SetFontSize(pixels);
  color_bar_->GetLabelTextProperty()->SetFontSize(pixels * 9 / 10);
  color_bar_->GetAnnotationTextProperty()->SetFontSize(pixels * 9 / 10);
  font_pixels_ = pixels;
  layout_phase_legend();
}

void Scene::reset_camera(const SceneSnapshot& s, const RenderView& v) {
  apply_camera(renderer_, v, scene_bounds(s));
}

void write_window_png(vtkRenderWindow* window, const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path());
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  const std::string tmp = temporary_path(path);  // unique per process: two renders into one folder do not collide
  auto png = vtkSmartPointer<vtkPNGWriter>::New();
  png->SetFileName(tmp.c_str());
  png->SetInputConnection(grab->GetOutputPort());
  png->Write();
  if (png->GetErrorCode() != 0 || !fs::exists(tmp)) throw std::runtime_error("cannot write " + path);
  fs::rename(tmp, path);
}

void render_png(Scene& scene, vtkRenderWindow* window, const SceneSnapshot& s, const RenderView& v, int width,
                int height, const std::string& path) {
  window->SetSize(width, height);
  if (!window->HasRenderer(scene.renderer())) {
    vtkRendererCollection* all = window->GetRenderers();
    while (all->GetNumberOfItems() > 0) window->RemoveRenderer(all->GetFirstRenderer());
    window->AddRenderer(scene.renderer());
  }
  scene.update(s, v);
  scene.reset_camera(s, v);
  // Text sizes follow the picture, so a 4k figure reads like a 1k one.
  const int font = std::max(12, height / 42);
  scene.set_font_size(font);
  window->Render();
  write_window_png(window, path);
}

}  // namespace caldem::scenes
