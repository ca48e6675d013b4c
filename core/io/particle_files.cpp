#include "core/io/particle_files.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "core/io/scenario.h"
#include "core/io/yaml_reader.h"

namespace caldem {
namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) {
    cell.erase(0, cell.find_first_not_of(" \t\r"));
    cell.erase(cell.find_last_not_of(" \t\r") + 1);
    out.push_back(cell);
  }
  return out;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

double to_number(const std::string& text, const std::string& file, int line, const std::string& column) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw ScenarioError(file, line, 0, column, "'" + text + "' is not a number");
  return v;
}

}  // namespace

std::vector<ParticleRecord> read_particle_csv(const std::string& file, double length_unit) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(file, 0, 0, "", "cannot open the particle file");
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    header = split_csv(line);
  }
  int cx = -1, cy = -1, cz = -1, cd = -1, cr = -1, cv = -1, cp = -1;
  for (size_t k = 0; k < header.size(); ++k) {
    const std::string h = lower(header[k]);
    const int col = static_cast<int>(k);
    if (h == "x") cx = col;
    else if (h == "y") cy = col;
    else if (h == "z") cz = col;
    else if (h == "diameter" || h == "d") cd = col;
    else if (h == "radius" || h == "r") cr = col;
    else if (h == "volume") cv = col;
    else if (h == "phase" || h == "material") cp = col;
  }
  if (cx < 0 || cy < 0 || cz < 0)
    throw ScenarioError(file, line_no, 0, "header", "needs columns x, y and z");
  if (cd < 0 && cr < 0 && cv < 0)
    throw ScenarioError(file, line_no, 0, "header", "needs a column diameter, radius or volume");

  std::vector<ParticleRecord> out;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = split_csv(line);
    auto cell = [&](int col, const char* name) -> const std::string& {
      if (col >= static_cast<int>(cells.size()))
        throw ScenarioError(file, line_no, 0, name, "missing value");
      return cells[col];
    };
    ParticleRecord p;
    p.position = {to_number(cell(cx, "x"), file, line_no, "x") * length_unit,
                  to_number(cell(cy, "y"), file, line_no, "y") * length_unit,
                  to_number(cell(cz, "z"), file, line_no, "z") * length_unit};
    if (cr >= 0) p.radius = to_number(cell(cr, "radius"), file, line_no, "radius") * length_unit;
    else if (cd >= 0) p.radius = 0.5 * to_number(cell(cd, "diameter"), file, line_no, "diameter") * length_unit;
    else {
      const double v = to_number(cell(cv, "volume"), file, line_no, "volume");
      p.radius = std::cbrt(3.0 * v / (4.0 * std::numbers::pi)) * length_unit;
    }
    if (!(p.radius > 0.0))
      throw ScenarioError(file, line_no, 0, cr >= 0 ? "radius" : (cd >= 0 ? "diameter" : "volume"),
                          "must be > 0");
    if (cp >= 0) p.phase = cell(cp, "phase");
    out.push_back(p);
  }
  return out;
}

std::vector<ParticleInit> read_run_particles(const std::string& file, const Scenario& s) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) throw ScenarioError(file, 1, 0, "", "empty file");
  std::map<std::string, size_t> column;
  const std::vector<std::string> header = split_csv(line);
  for (size_t c = 0; c < header.size(); ++c) column[header[c].substr(0, header[c].find(" ["))] = c;
  for (const char* need : {"id", "phase", "x", "y", "z", "radius"})
    if (!column.count(need)) throw ScenarioError(file, 1, 0, need, "no such column");
  std::vector<std::pair<long, ParticleInit>> rows;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split_csv(line);
    if (cells.size() < header.size()) throw ScenarioError(file, line_no, 0, "", "too few values");
    auto number = [&](const char* name) {
      const auto it = column.find(name);
      return it == column.end() ? 0.0 : to_number(cells[it->second], file, line_no, name);
    };
    ParticleInit p;
    p.position = {number("x"), number("y"), number("z")};
    p.radius = number("radius");
    p.velocity = {number("vx"), number("vy"), number("vz")};
    p.angular_velocity = {number("wx"), number("wy"), number("wz")};
    const std::string& phase = cells[column["phase"]];
    p.material = s.material_index(phase);
    if (p.material < 0)
      throw ScenarioError(file, line_no, 0, "phase", "'" + phase + "' is not a material of " + s.name);
    rows.emplace_back(static_cast<long>(number("id")), p);
  }
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<ParticleInit> out;
  out.reserve(rows.size());
  for (auto& r : rows) out.push_back(r.second);
  return out;
}

std::vector<BondRecord> read_bond_csv(const std::string& file, double length_unit) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(file, 0, 0, "", "cannot open the bond file");
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line[0] != '#') header = split_csv(line);
  }
  int ca = -1, cb = -1, cr = -1;
  for (size_t k = 0; k < header.size(); ++k) {
    std::string h = lower(header[k]);
    h = h.substr(0, h.find(' '));
    const int col = static_cast<int>(k);
    if (h == "id_a" || h == "a" || h == "i") ca = col;
    else if (h == "id_b" || h == "b" || h == "j") cb = col;
    else if (h == "radius" || h == "bond_radius") cr = col;
  }
  if (ca < 0 || cb < 0 || cr < 0)
    throw ScenarioError(file, line_no, 0, "header", "needs columns id_a, id_b and radius");
  std::vector<BondRecord> out;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = split_csv(line);
    const int need = std::max({ca, cb, cr});
    if (static_cast<int>(cells.size()) <= need) throw ScenarioError(file, line_no, 0, "row", "missing values");
    BondRecord r;
    const double a = to_number(cells[ca], file, line_no, "id_a"), b = to_number(cells[cb], file, line_no, "id_b");
    if (a < 0 || b < 0 || a != std::floor(a) || b != std::floor(b))
      throw ScenarioError(file, line_no, 0, "id_a", "ids must be whole numbers >= 0");
    r.a = static_cast<uint32_t>(a);
    r.b = static_cast<uint32_t>(b);
    r.radius = to_number(cells[cr], file, line_no, "radius") * length_unit;
    if (!(r.radius > 0.0)) throw ScenarioError(file, line_no, 0, "radius", "must be > 0");
    out.push_back(r);
  }
  return out;
}

LammpsData read_lammps_data(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(file, 0, 0, "", "cannot open the LAMMPS data file");
  LammpsData data;
  std::string line;
  int line_no = 0;
  long expected = -1;
  bool in_atoms = false;
  std::getline(in, line);  // the title line
  ++line_no;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string body = line.substr(0, line.find('#'));
    if (body.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream s(body);
    if (!in_atoms) {
      double a = 0, b = 0;
      std::string w1, w2;
      if (line.rfind("Atoms", 0) == 0) {
        if (line.find("sphere") == std::string::npos && line.find('#') != std::string::npos)
          throw ScenarioError(file, line_no, 0, "Atoms", "only atom_style sphere is supported");
        in_atoms = true;
        continue;
      }
      std::istringstream t(body);
      if (t >> a >> b >> w1 >> w2) {
        const int axis = w1 == "xlo" ? 0 : w1 == "ylo" ? 1 : w1 == "zlo" ? 2 : -1;
        if (axis >= 0) { data.lo[axis] = a; data.hi[axis] = b; }
        continue;
      }
      std::istringstream u(body);
      long n = 0;
      if (u >> n >> w1 && w1 == "atoms") expected = n;
      continue;
    }
    long id = 0;
    int type = 0;
    double diameter = 0, density = 0, x = 0, y = 0, z = 0;
    if (!(s >> id >> type >> diameter >> density >> x >> y >> z)) {
      if (std::isalpha(static_cast<unsigned char>(body[body.find_first_not_of(" \t")]))) break;  // next section
      throw ScenarioError(file, line_no, 0, "Atoms", "expected: id type diameter density x y z");
    }
    if (!(diameter > 0.0)) throw ScenarioError(file, line_no, 0, "diameter", "must be > 0");
    data.particles.push_back({{x, y, z}, 0.5 * diameter, std::to_string(type)});
  }
  if (expected >= 0 && static_cast<long>(data.particles.size()) != expected)
    throw ScenarioError(file, line_no, 0, "atoms",
                        "header says " + std::to_string(expected) + " atoms, found " +
                            std::to_string(data.particles.size()));
  return data;
}

}  // namespace caldem
