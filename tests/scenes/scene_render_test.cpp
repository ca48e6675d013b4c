// Renders the lattice scene offscreen (no DISPLAY) and checks the pictures
// by their pixels: size, not blank, the colour map's colours, the force-chain
// colour, the camera presets, splats, bonds, and the layer caches.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>

#include <vtkActor.h>

#include "app/offscreen.h"
#include "scene_fixture.h"
#include "scenes/scene.h"

namespace caldem::scenes {
namespace {

using testing::count_pixels;
using testing::Image;
using testing::lattice_snapshot;
using testing::read_png;
using testing::temp_path;

vtkRenderWindow* window() { return testing::offscreen_window(); }

Image render(const SceneSnapshot& s, const RenderView& v, const std::string& name, int w = 400, int h = 300) {
  Scene scene;
  const std::string path = temp_path(name);
  render_png(scene, window(), s, v, w, h, path);
  return read_png(path);
}

bool is_background(unsigned char r, unsigned char g, unsigned char b) { return r > 245 && g > 245 && b > 245; }
// Viridis' ends, darkened by shading: dark purple (68, 1, 84) and yellow (253, 231, 37).
bool is_viridis_low(unsigned char r, unsigned char g, unsigned char b) { return b > g + 30 && r > g + 20 && g < 60; }
bool is_viridis_high(unsigned char r, unsigned char g, unsigned char b) { return r > 140 && g > 130 && b < r / 3; }
// The chain map: light orange to dark red.
bool is_chain(unsigned char r, unsigned char g, unsigned char b) { return r > 110 && r > g + 50 && r > b + 50; }

TEST(SceneRender, RunsWithoutDisplay) { EXPECT_EQ(std::getenv("DISPLAY"), nullptr); }

TEST(SceneRender, PngHasRequestedSizeAndIsNotBlank) {
  const Image im = render(lattice_snapshot(), RenderView{}, "size.png", 400, 300);
  EXPECT_EQ(im.width, 400);
  EXPECT_EQ(im.height, 300);
  const int drawn = im.width * im.height - count_pixels(im, is_background);
  EXPECT_GT(drawn, im.width * im.height / 10) << "the scene covers too little of the picture";
}

TEST(SceneRender, ColorMapColoursAppearForRadius) {
  RenderView v;
  v.color_by = ColorBy::radius;
  v.color_map = "viridis";
  v.layers.tools = false;
  const Image viridis = render(lattice_snapshot(), v, "radius_viridis.png");
  EXPECT_GT(count_pixels(viridis, is_viridis_low), 200) << "the smallest particles are not purple";
  EXPECT_GT(count_pixels(viridis, is_viridis_high), 200) << "the largest particles are not yellow";
  v.color_map = "grey";
  const Image grey = render(lattice_snapshot(), v, "radius_grey.png");
  EXPECT_LT(count_pixels(grey, is_viridis_high), 20) << "the colour map is ignored";
}

TEST(SceneRender, ForceChainLayerAddsPixelsOfItsColour) {
  RenderView v;
  v.layers.particles = false;
  v.layers.tools = false;
  v.chain_threshold = 0.0;
  const Image without = render(lattice_snapshot(), v, "chains_off.png");
  v.layers.force_chains = true;
  const Image with = render(lattice_snapshot(), v, "chains_on.png");
  EXPECT_LT(count_pixels(without, is_chain), 10);
  EXPECT_GT(count_pixels(with, is_chain), 500);
}

TEST(SceneRender, ChainThresholdDropsWeakContacts) {
  RenderView v;
  v.layers.particles = false;
  v.layers.tools = false;
  v.layers.force_chains = true;
  v.chain_threshold = 0.0;
  const Image all = render(lattice_snapshot(), v, "chains_all.png");
  v.chain_threshold = 1.0;
  const Image strong = render(lattice_snapshot(), v, "chains_strong.png");
  EXPECT_LT(count_pixels(strong, is_chain), 0.8 * count_pixels(all, is_chain));
  EXPECT_GT(count_pixels(strong, is_chain), 100);
}

TEST(SceneRender, CameraPresetChangesThePicture) {
  RenderView v;
  v.camera = CameraPreset::top;
  const Image top = render(lattice_snapshot(), v, "top.png");
  v.camera = CameraPreset::front;
  const Image front = render(lattice_snapshot(), v, "front.png");
  int differing = 0;
  for (size_t k = 0; k < top.rgb.size(); k += 3)
    if (std::abs(top.rgb[k] - front.rgb[k]) + std::abs(top.rgb[k + 1] - front.rgb[k + 1]) > 60) ++differing;
  EXPECT_GT(differing, top.width * top.height / 10);
}

TEST(SceneRender, SplatsDrawTheColourMapToo) {
  RenderView v;
  v.particle_style = ParticleStyle::splats;
  v.color_by = ColorBy::radius;
  v.layers.tools = false;
  const Image im = render(lattice_snapshot(), v, "splats.png");
  EXPECT_GT(count_pixels(im, is_viridis_low), 200);
  EXPECT_GT(count_pixels(im, is_viridis_high), 200);
}

// The bonds' colour (scenes/bonds_layer.h), shaded: dark teal.
bool is_bond(unsigned char r, unsigned char g, unsigned char b) {
  return g > r + 25 && b > r + 20 && std::abs(g - b) < 25 && g < 150;
}

TEST(SceneRender, BondsLayerDrawsIntactAndBrokenBonds) {
  SceneSnapshot s = lattice_snapshot();
  for (uint32_t k = 0; k + 1 < 6; ++k) s.bonds.push_back({k, k + 1, {0, 0}, 1.5e-6, true, {}});
  s.bonds.push_back({6, 7, {0, 0}, 1.5e-6, false, {15e-6, 15e-6, 6e-6}});
  RenderView v;
  v.layers.particles = false;
  v.layers.tools = false;
  v.layers.bonds = true;
  v.layers.color_bar = false;  // no legend: the swatches have the bonds' colours too
  Scene scene;
  render_png(scene, window(), s, v, 400, 300, temp_path("bonds.png"));
  EXPECT_EQ(scene.bonds().intact_drawn(), 5u);
  EXPECT_EQ(scene.bonds().broken_drawn(), 1u);
  const Image im = read_png(temp_path("bonds.png"));
  auto magenta = [](unsigned char r, unsigned char g, unsigned char b) { return r > 120 && b > 60 && g < 60; };
  EXPECT_GT(count_pixels(im, magenta), 20) << "the broken bond is not marked";
  EXPECT_GT(count_pixels(im, is_bond), 100) << "intact bonds are not drawn";
}

// Issue 36, item 10: 51 000 bonds drawn as tubes of the bond's radius buried
// the particles. Drawn at 0.3 of it they leave the particles to be seen, and
// the legend says what the colour is.
TEST(SceneRender, BondsAreThinBesideTheParticlesAndNamedInTheLegend) {
  SceneSnapshot s = lattice_snapshot();
  for (const ContactLine& c : s.contacts) {
    const double ri = s.radius[c.i], rj = s.radius[c.j];
    s.bonds.push_back({c.i, c.j, c.shift, ri * rj / (ri + rj), true, {}});
  }
  RenderView v;
  v.layers.bonds = true;
  v.layers.tools = false;
  v.layers.color_bar = false;
  auto bond_pixels = [&](double width, const char* name) {
    Scene scene;
    DisplayOptions d;
    d.bond_width = width;
    scene.set_display(d);
    render_png(scene, window(), s, v, 400, 300, temp_path(name));
    return count_pixels(read_png(temp_path(name)), is_bond);
  };
  const int thin = bond_pixels(DisplayOptions{}.bond_width, "bonds_thin.png");
  const int full = bond_pixels(1.0, "bonds_full.png");
  EXPECT_GT(thin, 50) << "the bonds are not seen between the particles";
  EXPECT_LT(thin, 0.5 * full) << "bonds of the default width cover as much as tubes of the bond's radius";

  v.layers.color_bar = true;
  Scene scene;
  scene.update(s, v);
  EXPECT_TRUE(scene.layer_legend().visible());
  EXPECT_EQ(scene.layer_legend().entry_text(0), "bonds: " + std::to_string(s.bonds.size()) + " intact");
}

// Issue 36, item 9: the force scale read "0.000777 mN". Forces of a few
// micronewtons read in micronewtons, on the chains' own bar.
TEST(SceneRender, ChainForceBarReadsInPrefixedUnits) {
  SceneSnapshot s = lattice_snapshot();
  for (ContactLine& c : s.contacts) c.force *= 1e-3;  // 1 to 6 uN
  derive_particle_contact_fields(s);
  RenderView v;
  v.layers.force_chains = true;
  v.color_by = ColorBy::contact_force;
  Scene scene;
  render_png(scene, window(), s, v, 640, 480, temp_path("chain_bar.png"));
  ASSERT_TRUE(scene.chain_color_bar()->GetVisibility());
  EXPECT_EQ(std::string(scene.chain_color_bar()->GetTitle()), "chain force [\u00b5N]");
  const double* range = scene.force_chains().lookup_table()->GetRange();
  EXPECT_NEAR(range[1], 6.0, 1e-9) << "the bar's top is the largest force, 6 uN";
  EXPECT_EQ(std::string(scene.color_bar()->GetTitle()), "contact force [\u00b5N]");
}

// Issue 36, item 11: black text straight on dark particles could not be
// read. The annotation and the colour bar's labels stand on light boxes.
TEST(SceneRender, TextIsReadableOverDarkParticles) {
  SceneSnapshot s = lattice_snapshot();
  for (double& r : s.radius) r = 6e-6;  // touching: the particles fill the picture
  RenderView v;
  v.camera = CameraPreset::custom;  // close above the bed: particles behind every pixel
  v.custom_camera.position = {30e-6, 30e-6, 100e-6};
  v.custom_camera.focal_point = {30e-6, 30e-6, 0.0};
  v.custom_camera.view_up = {0, 1, 0};
  v.color_by = ColorBy::radius;
  v.range = std::array<double, 2>{10e-6, 20e-6};  // all below the range: the map's darkest colour
  v.layers.tools = v.layers.cell_box = false;
  Scene scene;
  render_png(scene, window(), s, v, 400, 300, temp_path("text_on_dark.png"));
  const Image im = read_png(temp_path("text_on_dark.png"));
  // The annotation's block (top left) and the bar's labels (left of the bar
  // at the right), in pixels from the top left (the image's rows go bottom-up).
  auto light_share = [&](int x0, int x1, int top, int bottom) {
    int light = 0, all = 0;
    for (int y = im.height - bottom; y < im.height - top; ++y)
      for (int x = x0; x < x1; ++x, ++all) {
        const unsigned char* p = im.at(x, y);
        light += p[0] + p[1] + p[2] > 3 * 200;
      }
    return double(light) / all;
  };
  int dark = 0;  // the particles really are dark behind the text
  for (int x = 0; x < im.width; ++x) dark += im.at(x, 150)[0] + im.at(x, 150)[1] + im.at(x, 150)[2] < 3 * 120;
  ASSERT_GT(dark, 0.6 * im.width);
  EXPECT_GT(light_share(8, 150, 8, 40), 0.6) << "no light box behind the annotation";
  // Five labels of about 13 pixels in the 225 pixels of their column: ~30 %.
  EXPECT_GT(light_share(334, 355, 40, 265), 0.2) << "no light box behind the colour bar's labels";
}

// Picking (issue 36, item 17): the pixel at a particle's projected centre
// reads that particle when it is the nearest to the camera there.
TEST(ScenePick, PixelOverAParticleReadsIt) {
  const SceneSnapshot s = lattice_snapshot();
  RenderView v;
  v.camera = CameraPreset::top;  // every particle of the upper layer is seen whole from above
  Scene scene;
  render_png(scene, window(), s, v, 400, 300, temp_path("pick.png"));
  vtkRenderer* ren = scene.renderer();
  int checked = 0;
  for (uint32_t k = 0; k < s.size(); ++k) {
    if (s.position[k].z < 10e-6) continue;  // the lower layer, hidden below
    ren->SetWorldPoint(s.position[k].x * 1e6, s.position[k].y * 1e6, s.position[k].z * 1e6, 1.0);
    ren->WorldToDisplay();
    double d[3];
    ren->GetDisplayPoint(d);
    const auto hit = scene.pick(d[0], d[1]);
    ASSERT_TRUE(hit.has_value()) << "nothing under particle " << k;
    EXPECT_EQ(hit->index, k);
    EXPECT_EQ(hit->id, s.id[k]);
    ++checked;
  }
  EXPECT_EQ(checked, 36);
  EXPECT_FALSE(scene.pick(2, 2).has_value()) << "a corner of the background reads a particle";
}

TEST(SceneCache, ChainThresholdChangeRefillsOnlyTheChains) {
  const SceneSnapshot s = lattice_snapshot();
  RenderView v;
  v.layers.force_chains = true;
  Scene scene;
  scene.update(s, v);
  vtkMapper* particles = scene.particles().actor()->GetMapper();
  const int64_t particle_fills = scene.particles().refills(), chain_fills = scene.force_chains().refills();
  v.chain_threshold = 0.5;
  scene.update(s, v);
  EXPECT_EQ(scene.particles().refills(), particle_fills);
  EXPECT_EQ(scene.force_chains().refills(), chain_fills + 1);
  SceneSnapshot next = s;
  next.version = next_snapshot_version();
  scene.update(next, v);
  EXPECT_EQ(scene.particles().refills(), particle_fills + 1);
  // A new snapshot refills the arrays in place: the same mapper draws it.
  EXPECT_EQ(scene.particles().actor()->GetMapper(), particles);
}

TEST(SceneRender, ClipSlabKeepsOnlyParticlesInside) {
  RenderView v;
  v.clip = {true, 0, 0.0, 20e-6};
  Scene scene;
  scene.update(lattice_snapshot(), v);
  EXPECT_EQ(scene.particles().drawn(), 2u * 6 * 2);  // columns x = 5 and 15 um, 6 rows, 2 layers
}

TEST(SceneRender, AnnotationNamesScenarioTimeForceAndStrain) {
  const std::string text = Scene::annotation_text(lattice_snapshot());
  EXPECT_NE(text.find("lattice"), std::string::npos);
  EXPECT_NE(text.find("t = 1.5 us"), std::string::npos);
  EXPECT_NE(text.find("plate: F = 0.2 N"), std::string::npos);
  EXPECT_NE(text.find("strain 0.100"), std::string::npos);
}

// Pixels of one flat colour (2-D swatches are not shaded) in the legend's
// strip, the right fifth of the picture.
int legend_pixels(const Image& im, std::array<double, 3> rgb) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = im.width * 4 / 5; x < im.width; ++x) {
      const unsigned char* p = im.at(x, y);
      bool same = true;
      for (int c = 0; c < 3; ++c) same = same && std::abs(p[c] - rgb[c] * 255.0) < 4.0;
      n += same;
    }
  return n;
}

TEST(PhaseLegend, OnePhaseIsOneSwatchNotABar) {
  SceneSnapshot s = lattice_snapshot();
  for (auto& m : s.material) m = 0;
  RenderView v;
  v.color_by = ColorBy::phase;
  const Image im = render(s, v, "legend_one_phase.png", 400, 300);
  // Font 12 px at this height (render_png), swatch 0.95 of it: about 130
  // pixels. The old colour bar filled a 28 x 228 pixel block with the colour.
  const int blue = legend_pixels(im, {0.30, 0.47, 0.74});
  EXPECT_GT(blue, 60);
  EXPECT_LT(blue, 400);
}

TEST(PhaseLegend, EachPhaseHasItsSwatch) {
  RenderView v;
  v.color_by = ColorBy::phase;
  const Image im = render(lattice_snapshot(), v, "legend_two_phases.png", 800, 600);  // 14 px font: ~170 px a swatch
  for (const auto& rgb : {std::array<double, 3>{0.30, 0.47, 0.74}, std::array<double, 3>{0.89, 0.55, 0.20}}) {
    const int n = legend_pixels(im, rgb);
    EXPECT_GT(n, 100) << "a phase has no swatch";
    EXPECT_LT(n, 1200) << "a swatch is a bar";
  }
}

TEST(PhaseLegend, OtherQuantitiesKeepTheColourBar) {
  RenderView v;
  v.color_by = ColorBy::phase;
  Scene scene;
  scene.update(lattice_snapshot(), v);
  v.color_by = ColorBy::radius;
  scene.update(lattice_snapshot(), v);
  const Image im = render(lattice_snapshot(), v, "legend_radius.png", 400, 300);
  EXPECT_EQ(legend_pixels(im, {0.30, 0.47, 0.74}), 0);
}

}  // namespace
}  // namespace caldem::scenes
