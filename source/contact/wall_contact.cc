#include <ricochet/contact/penalty_law.h>
#include <ricochet/contact/wall_contact.h>

#include <algorithm>
#include <cmath>

namespace ricochet
{
using namespace dealii;

template <int dim>
WallContact<dim>::WallContact (const std::vector<RigidWall<dim>> &walls,
                               const unsigned int                 n_particles)
    : walls (walls), n_particles (n_particles), energy (n_particles),
      forces (n_particles * walls.size ()),
      areas (n_particles * walls.size (), 0.)
{
}

template <int dim>
void
WallContact<dim>::initialize (SurfacePoints &&surface)
{
  points              = std::move (surface);
  const std::size_t n = std::size_t (points.size ()) * walls.size ();
  tangential.assign (n, Tensor<1, dim> ());
  previous_traction.assign (n, Tensor<1, dim> ());
  previous_damping.assign (n, Tensor<1, dim> ());
  sliding.assign (n, 0);
}

template <int dim>
void
WallContact<dim>::add_forces (const double *reference_position,
                              const double *u,
                              const double *v,
                              const double  time,
                              const double  dt,
                              double       *force,
                              double       *heat)
{
  const unsigned int nw = walls.size ();
  const unsigned int nn = points.nodes_per_face;
  std::fill (forces.begin (), forces.end (), Tensor<1, dim> ());
  std::fill (areas.begin (), areas.end (), 0.);
  std::fill (energy.stored.begin (), energy.stored.end (), 0.);
  deepest = 0;
  active.clear ();

  for (unsigned int q = 0; q < points.size (); ++q)
  {
    const unsigned int *id = &points.dof_index[std::size_t (q) * nn * dim];
    const double       *N  = &points.shape[std::size_t (q) * nn];
    Point<dim>          x;
    Tensor<1, dim>      vq;
    for (unsigned int a = 0; a < nn; ++a)
      for (unsigned int d = 0; d < dim; ++d)
      {
        const unsigned int i = id[a * dim + d];
        x[d] += N[a] * (reference_position[i] + u[i]);
        vq[d] += N[a] * v[i];
      }
    const double       w = points.weight[q];
    const double       k = points.stiffness[q];
    const unsigned int p = points.particle[q];

    Tensor<1, dim> traction;
    for (unsigned int wi = 0; wi < nw; ++wi)
    {
      const auto       &wall = walls[wi];
      const std::size_t s    = std::size_t (q) * nw + wi;
      const double      gap =
          (x - (wall.point + time * wall.velocity)) * wall.normal;
      Tensor<1, dim>       t, damping;
      const Tensor<1, dim> tau_old = tangential[s];
      if (gap < 0)
      {
        // The wall is rigid: the point's own surface layer on the spring.
        const double c = normal_damping (
            wall.friction.normal_damping_ratio, k, points.mass_per_area[q]);
        double point_energy = 0, damping_pressure = 0;
        t       = penalty_traction<dim> (wall.friction,
                                   k,
                                   c,
                                   gap,
                                   wall.normal,
                                   vq - wall.velocity,
                                   dt,
                                   tangential[s],
                                   sliding[s],
                                   point_energy,
                                   damping_pressure);
        damping = damping_pressure * wall.normal;
        energy.stored[p] += w * point_energy;
        areas[p * nw + wi] += w;
        deepest = std::max (deepest, -gap);
        record_contact_point (
            active, p, n_particles + wi, x, gap, t, wall.normal, 1.);
      }
      else
      {
        tangential[s] = Tensor<1, dim> ();
        sliding[s]    = 0;
      }
      if (heat != nullptr &&
          tau_old.norm_square () + tangential[s].norm_square () > 0)
      {
        const double h =
            w * friction_heat<dim> (tangential[s],
                                    tau_old,
                                    vq - wall.velocity,
                                    dt,
                                    wall.friction.tangential_penalty_ratio * k);
        for (unsigned int a = 0; a < nn; ++a)
          heat[id[a * dim]] += N[a] * h;
      }
      // Work taken out of the particle over the step (trapezoidal rule).
      energy.absorbed[p] -= 0.5 * dt * w * ((t + previous_traction[s]) * vq);
      energy.boundary_work[p] +=
          0.5 * dt * w * ((t + previous_traction[s]) * wall.velocity);
      energy.damping[p] -=
          0.5 * dt * w *
          ((damping + previous_damping[s]) * (vq - wall.velocity));
      previous_traction[s] = t;
      previous_damping[s]  = damping;
      forces[p * nw + wi] += w * t;
      traction += t;
    }
    if (traction.norm_square () == 0)
      continue;
    for (unsigned int a = 0; a < nn; ++a)
      for (unsigned int d = 0; d < dim; ++d)
        force[id[a * dim + d]] += N[a] * w * traction[d];
  }
}

template class WallContact<2>;
template class WallContact<3>;
} // namespace ricochet
