// Benchmark helper (scripts/bench sim --vs-liggghts, never a test): writes the inputs that let
// LIGGGHTS 3.8 run the very bed and drum tumble runs (bench/liggghts/drum.in reads them):
//   liggghts_inputs LOG.h5 DIR               the log's first run frame (the settled bed, at rest)
//   liggghts_inputs LOG.h5 DIR CHECKPOINT    the checkpoint's beads with their velocities and spins
// DIR/beads.data: a LAMMPS data file (atom_style granular; atom types 1 + species, the walls'
// types after them). DIR/{cylinder,baffles,front,rear}.stl: the drum's walls from the log's drum,
// its baffles at the state's drum angle theta_d.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>

#include "common/error.h"
#include "common/vec3.h"
#include "log/checkpoint_file.h"
#include "log/log_reader.h"

namespace {
using tumble::Vec3;

class Stl {
public:
  Stl(const std::string& path, const std::string& name) : out_(path), path_(path) {
    out_ << std::setprecision(12) << "solid " << name << "\n";
  }
  ~Stl() { out_ << "endsolid\n"; }
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = (b - a).cross(c - a).normalized();
    out_ << "facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n outer loop\n";
    for (const Vec3* p : {&a, &b, &c}) out_ << "  vertex " << p->x() << " " << p->y() << " " << p->z() << "\n";
    out_ << " endloop\nendfacet\n";
  }
  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) { triangle(a, b, c), triangle(a, c, d); }
  void check() const {
    if (!out_) throw tumble::InputError(path_ + ": cannot write");
  }

private:
  std::ofstream out_;
  std::string path_;
};

// The cylinder in 720 facets around (chord sagitta 1.4 um on a 0.15 m radius), the baffles as
// their inner face and two sides (radial, spanning the depth), the plates as squares.
void write_meshes(const tumble::DrumGeometry& d, const std::string& dir, double theta) {
  constexpr double two_pi = 6.28318530717958647692;
  const double r = d.inner_radius_m, depth = d.depth_m;
  {
    Stl s(dir + "/cylinder.stl", "cylinder");
    const int segments = 720;
    for (int k = 0; k < segments; ++k) {
      const double a0 = two_pi * k / segments, a1 = two_pi * (k + 1) / segments;
      const Vec3 p0(r * std::cos(a0), r * std::sin(a0), 0), p1(r * std::cos(a1), r * std::sin(a1), 0);
      s.quad(p0, p1, p1 + Vec3(0, 0, depth), p0 + Vec3(0, 0, depth));
    }
    s.check();
  }
  {
    Stl s(dir + "/baffles.stl", "baffles");
    for (int k = 0; k < d.baffle_count; ++k) {
      const double phi = theta + two_pi * k / d.baffle_count;
      const Vec3 u(std::cos(phi), std::sin(phi), 0), w(-std::sin(phi), std::cos(phi), 0), z(0, 0, depth);
      const double a0 = r - d.baffle_height_m, a1 = r + 0.0005, half = d.baffle_thickness_m / 2;
      const Vec3 in_l = a0 * u - half * w, in_r = a0 * u + half * w, out_l = a1 * u - half * w, out_r = a1 * u + half * w;
      s.quad(in_l, in_r, in_r + z, in_l + z);     // inner face
      s.quad(out_l, in_l, in_l + z, out_l + z);   // side -w
      s.quad(in_r, out_r, out_r + z, in_r + z);   // side +w
    }
    s.check();
  }
  for (const auto& [name, z] : {std::pair<const char*, double>{"rear", 0.0}, {"front", depth}}) {
    Stl s(dir + "/" + name + ".stl", name);
    const double e = r + 0.0005;
    s.quad(Vec3(-e, -e, z), Vec3(e, -e, z), Vec3(e, e, z), Vec3(-e, e, z));
    s.check();
  }
}
} // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: liggghts_inputs LOG.h5 DIR [CHECKPOINT]\n");
    return 2;
  }
  try {
    const tumble::LogReader log(argv[1]);
    const tumble::LogHeader& h = log.header();
    const std::size_t n = log.particle_count();
    std::vector<Vec3> x(n), v(n, Vec3::Zero()), w(n, Vec3::Zero());
    std::vector<std::int32_t> species = h.species_of;
    std::vector<double> radius = h.radius_m;
    double theta = 0;
    if (argc == 4) {
      const std::string path = argv[3];
      const auto r = tumble::read_checkpoint(path, tumble::checkpoint_size_bound(n));
      const auto px = tumble::record_as<Vec3>(r, "position", path), pv = tumble::record_as<Vec3>(r, "velocity", path),
                 pw = tumble::record_as<Vec3>(r, "angular_velocity", path);
      const auto ps = tumble::record_as<std::int32_t>(r, "species", path);
      std::vector<std::uint32_t> id(n);
      if (r.count("bead_id")) id = tumble::record_as<std::uint32_t>(r, "bead_id", path);
      else for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
      if (px.size() != n || id.size() != n) throw tumble::InputError(path + ": not a checkpoint of " + argv[1]);
      for (std::size_t i = 0; i < n; ++i) x[id[i]] = px[i], v[id[i]] = pv[i], w[id[i]] = pw[i], species[id[i]] = ps[i];
      theta = tumble::record_value<double>(r, "drum_angle", path);
    } else {
      std::vector<float> f;
      log.read_position(0, f);
      for (std::size_t i = 0; i < n; ++i) x[i] = Vec3(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
    }
    const int bead_types = static_cast<int>(h.species.size());
    const double radius_d = h.drum.inner_radius_m, depth = h.drum.depth_m;
    const std::string dir = argv[2];
    write_meshes(h.drum, dir, theta);
    std::ofstream out(dir + "/beads.data");
    out << std::setprecision(17);
    out << "tumble state of " << argv[1] << (argc == 4 ? std::string(" at ") + argv[3] : std::string(" (first run frame)"))
        << ", drum angle " << theta << " rad\n\n"
        << n << " atoms\n" << bead_types + 2 << " atom types\n\n"
        << -radius_d - 0.001 << " " << radius_d + 0.001 << " xlo xhi\n"
        << -radius_d - 0.001 << " " << radius_d + 0.001 << " ylo yhi\n"
        << -0.001 << " " << depth + 0.001 << " zlo zhi\n\nAtoms\n\n";
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = x[i];
      const double density = h.species[static_cast<std::size_t>(species[i])].density_kg_m3;
      out << i + 1 << " " << species[i] + 1 << " " << 2 * radius[i] << " " << density << " " << p.x() << " " << p.y() << " "
          << p.z() << "\n";
    }
    out << "\nVelocities\n\n";
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 &a = v[i], &b = w[i];
      out << i + 1 << " " << a.x() << " " << a.y() << " " << a.z() << " " << b.x() << " " << b.y() << " " << b.z() << "\n";
    }
    if (!out) throw tumble::InputError(dir + "/beads.data: cannot write");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "liggghts_inputs: %s\n", e.what());
    return 1;
  }
  return 0;
}
