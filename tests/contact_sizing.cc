// The contact prediction behind 'Local refinement levels = auto' (issue 33
// item 6, contact/contact_sizing.h), against independent calculations:
//  - two steel spheres at 1 m/s: Hertz's a = sqrt(R* delta_max), delta_max
//    = (15 m* v^2 / (16 E* sqrt(R*)))^{2/5} (1e-9 relative);
//  - two J2 spheres at 100 m/s: the largest overlap of the rigid tier's
//    Thornton law (dem::normal_force, a separate implementation) integrated
//    as a one-degree-of-freedom impact with 2e5 steps (1e-4 relative);
//    below Thornton's yield speed (dem::thornton_yield_speed) the
//    prediction is Hertz's and not plastic;
//  - a disk on a rigid wall in plane strain at 3 m/s: the work of the line
//    contact force over the approach of Johnson's eq. 5.36, integrated
//    numerically (2e5 points), equals the kinetic energy (1e-6 relative);
//  - the first touch on straight paths: an oblique pair (centres offset by
//    R across the motion: t, normal, closing speed in closed form, 1e-12),
//    a sphere falling onto a wall, and a pair that misses (none found);
//  - the --check warning of a pair closing at more than 0.3 of the softer
//    body's bar-wave speed: none for steel at 100 m/s each, one against a
//    sphere with E / 100.
// Seen failing with the Thornton plastic stiffness halved in
// contact_sizing.cc.
#include <ricochet/contact/contact_sizing.h>
#include <ricochet/dem/contact_law.h>

#include <algorithm>
#include <cmath>

#include "test_tools.h"

using namespace ricochet;
using ricochet_test::check_below;

namespace
{
constexpr double R = 1e-3, rho = 7850, E = 200e9, nu = 0.3;

double
relative (const double x, const double y)
{
  return std::abs (x - y) / std::abs (y);
}

SolidMaterial
steel (const bool plastic)
{
  SolidMaterial m;
  m.density                       = rho;
  m.youngs_modulus                = E;
  m.poissons_ratio                = nu;
  m.plastic                       = plastic;
  m.plasticity.flow_curve.law     = FlowCurve::Law::linear;
  m.plasticity.flow_curve.sigma_0 = 1.2e9;
  m.plasticity.flow_curve.H       = 2e9;
  return m;
}

ContactBody
sphere (const bool plastic)
{
  return {R,
          rho * 4. / 3. * M_PI * R * R * R,
          E / (1 - nu * nu),
          plastic ? 1.6 * 1.2e9 : 0.};
}

void
check_spheres ()
{
  const double m_star = 0.5 * sphere (false).mass, R_star = 0.5 * R;
  const double E_star = 0.5 * E / (1 - nu * nu), v = 1;
  bool         plastic = true;
  const double a       = contact_radius_at_speed (
      sphere (false), sphere (false), v, false, plastic);
  const double delta =
      std::pow (15 * m_star * v * v / (16 * E_star * std::sqrt (R_star)), 0.4);
  check_below ("Hertz spheres at 1 m/s: a against sqrt(R* delta_max)",
               relative (a, std::sqrt (R_star * delta)),
               1e-9);
  check_below ("Hertz spheres: not plastic", plastic ? 1 : 0, 0);

  // Thornton: the rigid tier's law as a 1-DOF impact (velocity Verlet).
  dem::PairProperties pair;
  pair.law            = dem::NormalLaw::thornton;
  pair.E_star         = E_star;
  pair.m_star         = m_star;
  pair.R_star         = R_star;
  pair.yield_pressure = 1.6 * 1.2e9;
  const double speed  = 100;
  const double a_J2   = contact_radius_at_speed (
      sphere (true), sphere (true), speed, false, plastic);
  check_below ("J2 spheres at 100 m/s: the Thornton estimate is plastic",
               plastic ? 0 : 1,
               0);
  dem::NormalHistory history;
  const double       dt = 2 * std::pow (a_J2, 2) / R_star / speed / 2e5;
  double             x = 0, u = speed, k = 0, elastic = 0;
  double force = dem::normal_force (pair.law, pair, x, u, history, k, elastic);
  while (u > 0)
  {
    u += 0.5 * dt * (-force / m_star);
    x += dt * u;
    force = dem::normal_force (pair.law, pair, x, u, history, k, elastic);
    u += 0.5 * dt * (-force / m_star);
  }
  check_below ("J2 spheres: a against sqrt(R* delta_max) of Thornton's law",
               relative (a_J2, std::sqrt (R_star * x)),
               1e-4);
  const double slow   = 0.5 * dem::thornton_yield_speed (pair);
  const double a_slow = contact_radius_at_speed (
      sphere (true), sphere (true), slow, false, plastic);
  check_below (
      "J2 spheres below the yield speed: Hertz's a",
      relative (a_slow,
                contact_radius_at_speed (
                    sphere (false), sphere (false), slow, false, plastic)),
      1e-12);
  check_below ("J2 spheres below the yield speed: not plastic", plastic, 0);
}

void
check_line_contact ()
{
  const double inf = std::numeric_limits<double>::infinity ();
  const double m = rho * M_PI * R * R, v = 3, Ep = E / (1 - nu * nu);
  bool         plastic = true;
  const double b       = contact_radius_at_speed (
      {R, m, Ep, 0.}, {inf, inf, inf, 0.}, v, true, plastic);
  // Back to the load, P = pi E* b^2 / (4 R*), and the work of P over the
  // approach delta(P) = P / (pi E') (2 ln(4 R / b(P)) - 1).
  const double P_max    = M_PI * Ep * b * b / (4 * R);
  const auto   approach = [&] (const double P)
  {
    if (P == 0)
      return 0.;
    const double width = std::sqrt (4 * P * R / (M_PI * Ep));
    return P / (M_PI * Ep) * (2 * std::log (4 * R / width) - 1);
  };
  const unsigned int n    = 200000;
  double             work = 0;
  for (unsigned int i = 0; i < n; ++i)
  {
    const double P0 = P_max * i / n, P1 = P_max * (i + 1) / n;
    work += 0.5 * (P0 + P1) * (approach (P1) - approach (P0));
  }
  check_below ("plane-strain disk on a wall at 3 m/s: work of the line "
               "contact over the approach against m v^2 / 2",
               relative (work, 0.5 * m * v * v),
               1e-6);
}

void
check_paths ()
{
  std::vector<ParticleDescription<3>> particles (2);
  for (auto &p : particles)
    p.radius = R;
  particles[0].velocity[0] = 10;
  particles[1].center      = dealii::Point<3> (5 * R, R, 0);
  const std::vector<SolidMaterial> materials (2, steel (false));
  std::vector<RigidWall<3>>        walls;
  auto         c = predict_contacts (particles, materials, walls, true, false);
  const double t = (5 - std::sqrt (3.)) * R / 10;
  check_below ("oblique pair: found", c[0].found && c[1].found ? 0 : 1, 0);
  check_below (
      "oblique pair: time of first touch", relative (c[0].time, t), 1e-12);
  check_below ("oblique pair: closing speed 10 cos 30 deg",
               relative (c[0].closing_speed, 10 * std::sqrt (3.) / 2),
               1e-12);
  check_below ("oblique pair: direction of particle 0 (sqrt 3 / 2, 1 / 2, 0)",
               std::hypot (c[0].direction[0] - std::sqrt (3.) / 2,
                           c[0].direction[1] - 0.5,
                           c[0].direction[2]),
               1e-12);
  check_below ("oblique pair: particle 1 faces the other way",
               (c[0].direction + c[1].direction).norm (),
               1e-12);

  // A sphere 2 R above the plane z = 0, falling at 5 m/s; the pair misses
  // (offset 3 R across the motion).
  particles[1].center = dealii::Point<3> (5 * R, 3 * R, 0);
  RigidWall<3> floor;
  floor.point     = dealii::Point<3> (0, 0, -3 * R);
  floor.normal[2] = 1;
  walls.push_back (floor);
  particles[1].velocity[2] = -5;
  c = predict_contacts (particles, materials, walls, true, false);
  check_below ("missing pair: particle 0 has no contact", c[0].found, 0);
  check_below ("falling sphere: found, the wall",
               c[1].found && c[1].partner == 2 ? 0 : 1,
               0);
  check_below ("falling sphere: time 2 R / 5 m/s",
               relative (c[1].time, 2 * R / 5),
               1e-12);
  check_below ("falling sphere: direction (0, 0, -1)",
               (c[1].direction - dealii::Tensor<1, 3> ({0, 0, -1})).norm (),
               1e-12);
}
void
check_severity ()
{
  // Steel at 100 m/s each: 200 / 5048 m/s = 0.04, no warning; against a
  // second sphere with E / 100 (bar-wave speed 504.8 m/s): 0.396 > 0.3.
  std::vector<ParticleDescription<2>> particles (2);
  for (auto &p : particles)
    p.radius = R;
  particles[0].center[0]   = -1.0005e-3;
  particles[1].center[0]   = 1.0005e-3;
  particles[0].velocity[0] = 100;
  particles[1].velocity[0] = -100;
  std::vector<SolidMaterial>      materials (2, steel (false));
  const std::vector<RigidWall<2>> walls;
  const auto warnings = [&] (const std::vector<RigidWall<2>> &w)
  {
    return severity_warnings (
        particles,
        materials,
        predict_touches (particles, materials, w, true, true));
  };
  check_below (
      "steel pair at 100 m/s each: no warning", warnings (walls).size (), 0);
  materials[1].youngs_modulus = E / 100;
  const auto text             = warnings (walls);
  std::cout << text;
  check_below ("steel against E / 100 at 100 m/s each: one warning naming "
               "0.396 of 504.8 m/s",
               std::count (text.begin (), text.end (), '\n') == 1 &&
                       text.find ("0.396") != std::string::npos &&
                       text.find ("504.7") != std::string::npos
                   ? 0
                   : 1,
               0);

  // Every predicted touch is judged (predict_touches), each once: with a
  // rigid wall that particle 1 (E / 100) meets at 100 m/s (0.198 of its
  // bar-wave speed, below 0.3), the largest contact of particle 1, the
  // pair (now 200 m/s relative) still gives the one warning.
  std::vector<RigidWall<2>> wall (1);
  wall[0].point[0]         = 2.0e-3 + 2e-4;
  wall[0].normal[0]        = -1;
  particles[1].velocity[0] = 100;
  particles[0].velocity[0] = 300;
  const auto largest       = largest_contacts (
      predict_touches (particles, materials, wall, true, true), 2);
  check_below ("particle 1's largest contact is the wall (2)",
               largest[1].partner == 2 ? 0 : 1,
               0);
  const auto all = warnings (wall);
  std::cout << all;
  check_below ("one warning, the pair 0-1 at 200 m/s (0.396 of 504.8 m/s)",
               std::count (all.begin (), all.end (), '\n') == 1 &&
                       all.find ("particle 0 and particle 1") !=
                           std::string::npos &&
                       all.find ("0.396") != std::string::npos
                   ? 0
                   : 1,
               0);
}
} // namespace

int
main ()
{
  check_spheres ();
  check_line_contact ();
  check_paths ();
  check_severity ();
  return ricochet_test::result ();
}
