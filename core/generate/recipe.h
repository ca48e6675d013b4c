// An electrode recipe: what a user knows about a real coating (box, thickness,
// porosity, phases with mass fractions, densities and size distributions) and
// how caldem should build it (growth packing, finish, bonds). Plain data; the
// loader (io/electrode_loader.h) fills it and generate/electrode_builder.h
// turns it into a packing. Lengths in m, densities in kg/m3.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace caldem {

// One size class: a representative diameter and its share of the phase volume.
struct SizeClass {
  double diameter = 0.0;
  double volume_fraction = 0.0;  // of the phase's particle volume; the classes sum to 1
};

// Quantiles of the volume distribution (x10,3, x50,3, x90,3), through which a
// two-piece log-normal passes exactly, cut into `classes` equal-volume classes
// (five in gimenez2018 §3.2) with diameters by `class_diameter`
// (generate/size_distribution.h).
struct QuantileSpec {
  double x10 = 0.0, x50 = 0.0, x90 = 0.0;
  int classes = 5;
  enum class ClassDiameter { volume_median, number_preserving };
  ClassDiameter class_diameter = ClassDiameter::volume_median;
  // exact: the two-piece log-normal through the three quantiles; log_normal:
  // the least-squares log-normal (caldem's rule before, with number_preserving
  // the classes of the documented ge2022 and schreiner2023 runs).
  enum class Fit { exact, log_normal };
  Fit fit = Fit::exact;
};

// The classes of a quantile recipe (generate/size_distribution.cpp).
std::vector<SizeClass> classes_of(const QuantileSpec& q);

struct PhaseRecipe {
  std::string name;
  int material = 0;            // index into Scenario::materials (density, elastic constants)
  double mass_fraction = 0.0;  // of the dry coating
  // Explicit phases are particles; implicit ones (a binder) exist only as bond volume.
  bool implicit_in_bonds = false;
  bool binder = false;             // a carbon-binder phase (explicit CBD spheres, schreiner2023 §5.1, or implicit)
  double density = 0.0;            // kg/m3, of an implicit phase (explicit ones use their material's)
  std::vector<SizeClass> classes;  // measured, or from `quantiles`
  std::optional<QuantileSpec> quantiles;  // what the classes were fitted from
};

// Growth packing, gimenez2018 §3.2: insert at a fraction of full size without
// contact, grow to full size while the engine relaxes the overlaps.
struct GrowthRecipe {
  double initial_size_fraction = 0.5;
  int64_t growth_steps = 2000;      // engine steps from the initial to the full size (at most one growth per step)
  double max_overlap = 0.03;        // of the pair's smaller radius: growth pauses while an overlap is larger
  int64_t max_pause_steps = 2000;   // a longer pause (a locally jammed spot) resumes the growth anyway
  double final_overlap = 0.005;     // of the pair's smaller radius: relaxation target after growth
  int64_t max_relax_steps = 20000;  // cap on the relaxation steps after growth
  double restitution = 0.1;         // of the relaxation contacts
  double friction = 0.0;            // of the relaxation contacts
  double velocity_damping = 0.005;  // fraction of every velocity removed per step
  double rayleigh_fraction = 0.2;   // time step, of the smallest full-size particle's Rayleigh time
  double min_gap_fraction = 0.02;   // insertion gap, of the smallest initial diameter
};

// How the packing is brought to the coating thickness.
enum class Finish {
  plate,   // grow between the collector and a plate at the coating thickness
  cutoff,  // grow a taller bed, then remove particles above the thickness (schreiner2023 §5.1)
};

enum class BondCriterion {
  gimenez2018,  // L_ij < (r_i + r_j)(1 + f_b), r_b = r_i r_j / (r_i + r_j)   (eqs. 6-7)
  ge2022,       // ||P_A - P_B|| <= zeta_b (R_A + R_B), R_b = lambda_b min(R_A, R_B)   (eqs. 27-28)
};

// The bond's radius, in its volume and its mechanics.
enum class BondRadius {
  reduced,     // r_i r_j / (r_i + r_j): gimenez2018 eq. 7
  lambda_min,  // lambda min(r_i, r_j): ge2022 eq. 28, and the bond_gran code of the
               // LIGGGHTS-WITH-BONDS lineage (Potyondy and Cundall's lambda; docs/validation.md)
};

struct BondRecipe {
  BondCriterion criterion = BondCriterion::gimenez2018;
  // Without it, the criterion's own: reduced for gimenez2018, lambda_min for ge2022.
  std::optional<BondRadius> radius;
  // The distance factor (f_b or zeta_b). Without it, it is calibrated so the bond
  // volume equals the volume of the implicit phases (gimenez2018 §3.1).
  std::optional<double> factor;
  // Probability that a pair meeting the criterion is bonded: gimenez2018 §3.1
  // "reduce[s] the likelihood of bond formation without modifying this
  // condition and still balancing the binder content". With a given factor
  // and no probability, the probability is calibrated to the binder volume.
  std::optional<double> probability;
  double radius_multiplier = 0.5;  // lambda_b of ge2022 eq. 28, for the lambda_min radius
  // Length of the bond cylinder in its volume pi r_b^2 L: the surface gap
  // L_ij - r_i - r_j, or the centre distance L_ij (see docs/validation.md:
  // only the gap reading is consistent with gimenez2018's f_b and binder content).
  bool volume_from_centre_distance = false;
};

// A measured particle list (x, y, z, diameter or volume, phase) instead of a
// generated packing (ge2022 §2.1), cropped to the box from `origin`.
struct ImportRecipe {
  std::string csv;           // resolved path
  double length_unit = 1.0;  // m per file unit
  double origin[3] = {0, 0, 0};
  std::vector<std::pair<std::string, int>> phase_materials;  // file phase -> material
};

struct ElectrodeRecipe {
  double box_x = 0.0, box_y = 0.0;
  double thickness = 0.0;
  double porosity = 0.0;  // of the particle packing; implicit phases are bond volume, not packing volume
  std::vector<PhaseRecipe> phases;
  GrowthRecipe growth;
  Finish finish = Finish::plate;
  double cutoff_extra_height = 0.0;  // m grown above the thickness before the cutoff; 0: one largest diameter
  std::optional<BondRecipe> bonds;
  std::optional<ImportRecipe> import;
  // Copies of the generated volume element along x: a long bed for the roll
  // (schreiner2023 §5.2 builds its 9 mm bed from 18 copies of a 500 um one).
  int repeat_x = 1;
  // Measurement resolution.
  double grid_spacing = 0.0;  // m; 0: a tenth of the smallest particle diameter
  int64_t monte_carlo_points = 2000000;
  int profile_slices = 20;
  int thickness_buckets = 0;  // 0: as many as fit two largest diameters each
};

}  // namespace caldem
