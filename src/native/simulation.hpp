#pragma once
// The native DEM system: particles, walls (base plane, side cylinder, piston plane, the
// vertical planes of a box and inclined strips), an optional period along z, gravity, and the LAMMPS/LIGGGHTS velocity-Verlet step
// (fix nve/sphere), or, for rigid clumps, that of fix rigid / fix multisphere
// (native/rigid_bodies.hpp).
#include <cstdint>
#include <vector>

#include "native/contact.hpp"
#include "native/neighbor_list.hpp"
#include "core/pair_coefficients.hpp"
#include "native/pair_kernel.hpp"
#include "native/particles.hpp"
#include "native/rigid_bodies.hpp"

namespace graincal::native {

// A horizontal plane z = z_m whose face points along +z (facing = +1, the base) or -z
// (facing = -1, the piston), moving vertically at velocity_z_m_s.
struct PlaneWall {
  bool active = false;
  double z_m = 0;
  double facing = 1;
  double velocity_z_m_s = 0;
  PairCoefficients coefficients;
};

// The inside of a vertical cylinder on the z axis (unbounded in z).
struct CylinderWall {
  bool active = false;
  double radius_m = 0;
  PairCoefficients coefficients;
};

// A vertical plane wall of a box (the cuboid chamber's sides): the points whose horizontal
// position (x, y) satisfies (x, y) . normal = offset_m, from bottom_z_m up, with its face
// towards +normal (the inside). A grain whose centre is below the bottom edge touches the edge
// (a line) instead of the plane. The wall moves along its normal at velocity_m_s (> 0: inwards;
// a servo-controlled wall of a triaxial cell sets it every step).
struct VerticalWall {
  double normal_x = 1, normal_y = 0;  // unit, horizontal
  double offset_m = 0;
  double bottom_z_m = -1e30;
  PairCoefficients coefficients;
  double velocity_m_s = 0;
};

// A plane strip parallel to the y axis (a baffle of the dryer channel): the points whose (x, z)
// lie on the segment from (x0, z0) to (x1, z1), for every y. It has no thickness: a sphere
// touches the segment's nearest point, on either face or at an edge. Where z is periodic the
// sphere's image nearest the strip's midpoint is the one that touches.
struct StripWall {
  double x0_m = 0, z0_m = 0, x1_m = 0, z1_m = 0;
  PairCoefficients coefficients;
};

// Totals of one force evaluation: forces exerted BY each wall ON the particles.
struct WallLoads {
  Vec3 base_n, side_n, piston_n;
  double side_radial_n = 0;  // sum of the radial (normal) force magnitudes on the side wall
  std::vector<Vec3> vertical_n;  // one per Simulation::vertical_walls
  std::vector<Vec3> strip_n;     // one per Simulation::strip_walls
};

class Simulation {
 public:
  Simulation(double timestep_s, double skin_m) : dt_s(timestep_s), neighbors(skin_m) {}

  double dt_s;
  double gravity_z_m_s2 = -9.81;
  Particles particles;
  // Rigid clumps: empty, every particle is a free sphere; otherwise every particle is a member
  // of one of them (add_rigid_body), and the bodies are what is integrated.
  RigidBodies bodies;
  PairCoefficients particle_particle;
  PlaneWall base, piston;
  CylinderWall side;
  // Plane side walls (a box); the cylinder and these may be used together.
  std::vector<VerticalWall> vertical_walls;
  std::vector<StripWall> strip_walls;
  NeighborList neighbors;
  // Threads of the pair forces (OpenMP); the results are the same bits for any count.
  int threads = 1;
  // The plain pair loop instead of the batched passes (same bits; a benchmark's baseline).
  bool plain_pair_loop = false;

  void step();                // one velocity-Verlet step (forces must be current: call init)
  void compute_forces();      // also call once before the first step
  void remove(const std::vector<char>& keep);  // delete particles with keep[i] == 0

  // Periodic along z over [low_m, low_m + length_m): what leaves through the bottom comes back
  // at the top. Positions are brought back into the period whenever the pair list is rebuilt
  // (a body as a whole, by its centre of mass); periodic_images counts, per body (or per free
  // sphere), the periods it has been moved by: z + images x length is where it would be
  // without the period.
  void set_periodic_z(double low_m, double length_m);
  const std::vector<std::int64_t>& periodic_images() const { return periodic_images_; }

  const WallLoads& loads() const { return loads_; }
  double time_s() const { return time_s_; }
  double step_max_overlap_ratio() const { return max_overlap_ratio_; }
  double translational_kinetic_energy_j() const;  // of the bodies where there are clumps
  // Mean overlap / min radius over the touching pairs and wall contacts now.
  double mean_overlap_ratio() const;
  // Contacts (touching pairs and walls) of each particle.
  std::vector<int> coordination() const;
  // Top of the highest particle (max z + r); 0 with no particles.
  double bed_top_m() const;

 private:
  void wall_contacts();
  void resize_wall_history();
  void step_rigid_bodies();
  void move_walls();
  void update_wall_candidates();
  void wrap_periodic();

  double time_s_ = 0;
  WallLoads loads_;
  double max_overlap_ratio_ = 0;
  // History of each particle's contact with each wall (reset when the contact opens).
  std::vector<ContactHistory> base_history_, side_history_, piston_history_;
  std::vector<std::vector<ContactHistory>> vertical_history_;  // [wall][particle]
  std::vector<std::vector<ContactHistory>> strip_history_;     // [strip][particle]
  std::vector<std::int64_t> periodic_images_;
  PairForceScratch pair_scratch_;
  // The particles that may touch each wall before the next rebuild (gap below the skin when
  // built), rebuilt with the pair list and whenever a plane wall has moved half the skin.
  struct WallCandidates {
    std::vector<std::uint32_t> base, side, piston;
    std::vector<std::vector<std::uint32_t>> vertical, strip;
    std::size_t list_build = static_cast<std::size_t>(-1);
    double piston_z_m = 0, base_z_m = 0;
    std::vector<double> vertical_offset_m;
    bool piston_active = false;
  } wall_candidates_;
};

}  // namespace graincal::native
