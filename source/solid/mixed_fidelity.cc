#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/solid/mixed_fidelity.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace ricochet
{
using namespace dealii;

template <int dim>
void
MixedFidelity<dim>::Parameters::declare_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Mixed fidelity");
  prm.declare_entry (
      "Enabled",
      "false",
      Patterns::Bool (),
      "Finite-element particles move as rigid bodies while no other particle "
      "or wall is near, and as finite-element bodies from the switch gap on "
      "until they have separated and their vibration has settled "
      "(doc/mixed-fidelity.md). Momentum and angular momentum are kept "
      "exactly at every switch; the kinetic energy of the deformation at a "
      "switch to rigid is discarded and booked (discarded_energy). Vacuum "
      "scenes (no gas), no mass damping.");
  prm.declare_entry ("Switch gap",
                     "0",
                     Patterns::Double (),
                     "Smallest gap [m] (>= 0) between the spheres around two "
                     "particles' nodes, or between a particle's sphere and a "
                     "wall, at which both stay rigid; the larger of this and "
                     "the lead distance is used.");
  prm.declare_entry ("Lead steps",
                     "20",
                     Patterns::Integer (0),
                     "The automatic switch gap: the distance the pair closes "
                     "in this many solid steps at its current closing speed "
                     "(0: only Switch gap). A rigid-to-FE switch is exact, so "
                     "the lead only has to cover the steps between the gap "
                     "test and the contact.");
  prm.declare_entry ("Vibration energy fraction",
                     "0.05",
                     Patterns::Double (),
                     "A separated finite-element particle becomes rigid once "
                     "its vibration energy (kinetic energy relative to its "
                     "rigid motion plus strain energy) is at most this "
                     "fraction of the largest kinetic energy it had as a "
                     "finite-element body; in (0, 1].");
  prm.declare_entry ("Check interval",
                     "10",
                     Patterns::Integer (1),
                     "Steps between the tests of separated finite-element "
                     "particles for the switch back to rigid (each evaluates "
                     "the particles' energies).");
  prm.leave_subsection ();
}

template <int dim>
void
MixedFidelity<dim>::Parameters::parse_parameters (ParameterHandler &prm)
{
  const parameters::Subsection section (prm, "Mixed fidelity");
  const std::string           &where = section.path ();
  enabled                            = prm.get_bool ("Enabled");
  switch_gap                         = prm.get_double ("Switch gap");
  lead_steps                         = prm.get_integer ("Lead steps");
  vibration_fraction = prm.get_double ("Vibration energy fraction");
  check_interval     = prm.get_integer ("Check interval");
  parameters::require (switch_gap >= 0,
                       where,
                       "Switch gap",
                       prm.get ("Switch gap"),
                       "a gap >= 0 [m]");
  parameters::require (vibration_fraction > 0 && vibration_fraction <= 1,
                       where,
                       "Vibration energy fraction",
                       prm.get ("Vibration energy fraction"),
                       "a fraction in (0, 1]");
  parameters::require (!enabled || switch_gap > 0 || lead_steps > 0,
                       where,
                       "Lead steps",
                       prm.get ("Lead steps"),
                       "> 0 where Switch gap is 0 (otherwise particles would "
                       "touch as rigid bodies)");
}

template <int dim>
MixedFidelity<dim>::MixedFidelity (const Parameters         &parameters,
                                   const std::vector<Plane> &walls)
    : parameters (parameters), walls (walls)
{
}

template <int dim>
void
MixedFidelity<dim>::update (ExplicitSolid<dim> &solid,
                            const double        dt,
                            std::ostream       &log)
{
  const unsigned int n     = solid.n_particles ();
  const unsigned int nw    = walls.size ();
  const double       t     = solid.time ();
  const bool         first = largest_energy.empty ();
  if (first)
  {
    largest_energy.assign (n, 0.);
    last_gap.assign (n * n + n * nw, -std::numeric_limits<double>::infinity ());
    const auto states = solid.particle_states ();
    for (const auto &s : states)
      mass.push_back (s.mass);
    steps_since_check = parameters.check_interval;
  }
  else
  {
    particle_steps += n;
    for (unsigned int p = 0; p < n; ++p)
      deformable_steps += solid.is_rigid (p) ? 0 : 1;
  }
  solid.bounding_spheres (spheres);
  if (first)
  {
    // The spheres about the centroids (the first call's are about 0).
    for (auto &sphere : spheres)
      sphere.reference = sphere.centroid;
    solid.bounding_spheres (spheres);
  }
  const double elapsed = t - last_time;
  last_time            = t;

  // need: within the switch gap of something; near: within twice that
  // (or touching), so not yet allowed back to rigid.
  need.assign (n, 0);
  near.assign (n, 0);
  for (auto &c : cause)
    c.clear ();
  cause.resize (n);
  // Pair p, q (q = n + w: wall w).
  // approach: the closing speed of the centroids; speed: their relative
  // speed (a pair that has just separated must first move apart by twice
  // the lead distance at it before it may be rigid again).
  const auto test = [&] (const unsigned int index,
                         const double       gap,
                         const double       approach,
                         const double       speed,
                         const unsigned int p,
                         const unsigned int q)
  {
    const double shrink  = std::isfinite (last_gap[index]) && elapsed > 0
                               ? std::max (0., (last_gap[index] - gap) / elapsed)
                               : 0.;
    last_gap[index]      = gap;
    const double closing = std::max (approach, shrink);
    const double threshold =
        std::max (parameters.switch_gap, parameters.lead_steps * dt * closing);
    for (const unsigned int i : {p, q})
    {
      if (i >= n)
        continue;
      // Only a rigid particle's switch is logged.
      if (gap < threshold && solid.is_rigid (i) && cause[i].empty ())
      {
        const unsigned int other = i == p ? q : p;
        std::ostringstream s;
        s << (other < n ? "particle " : "wall ")
          << (other < n ? other : other - n) << " at a gap of " << gap
          << " m, closing at " << closing << " m/s";
        cause[i] = s.str ();
      }
      need[i] |= gap < threshold;
      near[i] |=
          gap <= 0 ||
          gap < 2 * std::max (threshold, parameters.lead_steps * dt * speed);
    }
  };
  for (unsigned int p = 0; p < n; ++p)
  {
    const Tensor<1, dim> vp = spheres[p].momentum / mass[p];
    for (unsigned int q = p + 1; q < n; ++q)
    {
      const Tensor<1, dim> d  = spheres[q].centroid - spheres[p].centroid;
      const Tensor<1, dim> dv = spheres[q].momentum / mass[q] - vp;
      const double         approach =
          d.norm () > 0 ? std::max (0., -dv * d / d.norm ()) : dv.norm ();
      // The gap between the spheres around the nodes: a lower bound of the
      // particles' distance, exact for balls.
      test (p * n + q,
            spheres[p].reference.distance (spheres[q].reference) -
                spheres[p].radius - spheres[q].radius,
            approach,
            dv.norm (),
            p,
            q);
    }
    for (unsigned int w = 0; w < nw; ++w)
    {
      const auto      &wall = walls[w];
      const Point<dim> at   = wall.point + t * wall.velocity;
      test (n * n + p * nw + w,
            (spheres[p].reference - at) * wall.normal - spheres[p].radius,
            std::max (0., -(vp - wall.velocity) * wall.normal),
            std::abs ((vp - wall.velocity) * wall.normal),
            p,
            n + w);
    }
  }

  // The next spheres about today's centroids (tight: a step moves little).
  for (auto &sphere : spheres)
    sphere.reference = sphere.centroid;

  // A switch changes how a particle's sphere is measured (nodes or rigid
  // motion): its gaps start afresh, so that the change is not taken for
  // a closing speed.
  const auto forget_gaps = [&] (const unsigned int p)
  {
    for (unsigned int q = 0; q < n; ++q)
      last_gap[std::min (p, q) * n + std::max (p, q)] =
          -std::numeric_limits<double>::infinity ();
    for (unsigned int w = 0; w < nw; ++w)
      last_gap[n * n + p * nw + w] = -std::numeric_limits<double>::infinity ();
  };
  for (unsigned int p = 0; p < n; ++p)
    if (solid.is_rigid (p) && need[p])
    {
      forget_gaps (p);
      solid.thaw (p);
      largest_energy[p] = 0.5 * spheres[p].momentum.norm_square () / mass[p];
      ++to_deformable;
      log << "  t = " << t << " s: particle " << p
          << " becomes a finite-element body (" << cause[p] << ")" << std::endl;
    }

  bool candidates = false;
  for (unsigned int p = 0; p < n; ++p)
    candidates = candidates || (!solid.is_rigid (p) && !near[p]);
  if (!candidates || ++steps_since_check < parameters.check_interval)
    return;
  steps_since_check = 0;
  const auto states = solid.particle_states ();
  for (unsigned int p = 0; p < n; ++p)
  {
    if (solid.is_rigid (p))
      continue;
    const auto &s     = states[p];
    largest_energy[p] = std::max (largest_energy[p], s.kinetic_energy);
    if (near[p])
      continue;
    const double rigid_energy =
        0.5 * s.mass * s.velocity.norm_square () +
        0.5 * s.angular_velocity * (s.inertia * s.angular_velocity);
    const double vibration = s.kinetic_energy - rigid_energy + s.strain_energy;
    if (vibration > parameters.vibration_fraction * largest_energy[p])
      continue;
    forget_gaps (p);
    solid.freeze (p, s);
    ++to_rigid;
    if (t > 0)
      log << "  t = " << t << " s: particle " << p
          << " becomes a rigid body (vibration energy " << vibration
          << " J, kinetic energy of the deformation discarded "
          << s.kinetic_energy - rigid_energy << " J)" << std::endl;
  }
}

template <int dim>
double
MixedFidelity<dim>::deformable_fraction () const
{
  return particle_steps > 0 ? deformable_steps / particle_steps : 1.;
}

template class MixedFidelity<2>;
template class MixedFidelity<3>;
} // namespace ricochet
