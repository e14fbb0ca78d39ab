// Mixed fidelity (issue 33 item 4): a finite-element particle moving as a
// rigid body while nothing touches it, and back.
#include <ricochet/base/exceptions.h>
#include <ricochet/base/free_rotation.h>
#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace ricochet
{
using namespace dealii;

template <int dim>
void
ExplicitSolid<dim>::bounding_spheres (
    std::vector<BoundingSphere<dim>> &spheres) const
{
  const unsigned int     np    = particles.size ();
  constexpr unsigned int ns    = 2 * dim + 1;
  std::vector<double>   &radii = sphere_radii;
  radii.assign (np, 0.);
  std::vector<double> &sums = sphere_sums;
  sums.assign (np * ns, 0.);
  spheres.resize (np);
  const double *uu = u.begin ();
  const double *vv = v.begin ();
  const double *mm = mass.begin ();
  // A rigid body's sphere follows from its motion (below); only
  // finite-element bodies are passed over.
  for (unsigned int p = 0; p < np; ++p)
  {
    if (bodies[p].rigid)
      continue;
    double *s = &sums[p * ns];
    for (const unsigned int n : particle_nodes[p])
    {
      const double m  = mm[node_dofs[n][0]];
      double       r2 = 0;
      for (unsigned int d = 0; d < dim; ++d)
      {
        const double x = node_position[n][d] + uu[node_dofs[n][d]];
        const double r = x - spheres[p].reference[d];
        s[d] += m * x;
        s[dim + d] += m * vv[node_dofs[n][d]];
        r2 += r * r;
      }
      radii[p] = std::max (radii[p], r2);
      s[2 * dim] += m;
    }
  }
  Utilities::MPI::max (radii, comm, radii);
  Utilities::MPI::sum (sums, comm, sums);
  for (unsigned int p = 0; p < np; ++p)
  {
    auto            &sphere = spheres[p];
    const RigidBody &body   = bodies[p];
    if (body.rigid)
    {
      // The same on every rank: the body's radius about its centre, so
      // about the reference one distance more.
      sphere.radius   = body.radius + body.centre.distance (sphere.reference);
      sphere.centroid = body.centre;
      sphere.momentum = body.mass * body.velocity;
      continue;
    }
    for (unsigned int d = 0; d < dim; ++d)
    {
      sphere.centroid[d] = sums[p * ns + d] / sums[p * ns + 2 * dim];
      sphere.momentum[d] = sums[p * ns + dim + d];
    }
    sphere.radius = std::sqrt (radii[p]);
  }
}

template <int dim>
void
ExplicitSolid<dim>::freeze (const unsigned int        p,
                            const ParticleState<dim> &state)
{
  AssertThrow (parameters.batches_by_particle,
               ExcInternalError ("ExplicitSolid::freeze needs the kernel "
                                 "batches grouped by particle"));
  AssertThrow (p < particles.size () && !bodies[p].rigid,
               ExcInternalError ("ExplicitSolid::freeze: particle " +
                                 std::to_string (p) +
                                 " is not a finite-element body"));
  RigidBody &body = bodies[p];
  body.rigid      = true;
  body.centre     = state.centroid;
  body.velocity   = state.velocity;
  body.angle      = 0;
  body.rotation   = Tensor<2, dim> ();
  for (unsigned int d = 0; d < dim; ++d)
    body.rotation[d][d] = 1;
  // The rigid field of the lumped masses with the particle's momentum and
  // its angular momentum about the centroid, H_c = I_c omega (an axisym-
  // metric ring neither turns nor has any).
  body.angular_velocity = Tensor<1, 3> ();
  body.momentum         = Tensor<1, 3> ();
  if (!parameters.axisymmetric)
  {
    body.angular_velocity = state.angular_velocity;
    body.momentum         = state.inertia * state.angular_velocity;
  }
  if (dim == 2)
    body.principal_inertia[2] = state.inertia[2][2];
  else
  {
    const auto eigen = eigenvectors (state.inertia);
    for (unsigned int k = 0; k < 3; ++k)
    {
      body.principal_inertia[k] = eigen[k].first;
      for (unsigned int i = 0; i < 3; ++i)
        body.axes[i][k] = eigen[k].second[i];
    }
    if (determinant (body.axes) < 0)
      for (unsigned int i = 0; i < 3; ++i)
        body.axes[i][2] = -body.axes[i][2];
    body.axes_at_freeze = body.axes;
  }
  discarded_energy[p] += state.kinetic_energy -
                         0.5 * state.mass * state.velocity.norm_square () -
                         0.5 * body.momentum * body.angular_velocity;

  if (shape_at_freeze.size () == 0)
    shape_at_freeze.reinit (u);
  const double *uu      = u.begin ();
  double        largest = 0;
  for (const unsigned int n : particle_nodes[p])
  {
    double r2 = 0;
    for (unsigned int d = 0; d < dim; ++d)
    {
      const double r =
          node_position[n][d] + uu[node_dofs[n][d]] - body.centre[d];
      shape_at_freeze.local_element (node_dofs[n][d]) = r;
      r2 += r * r;
    }
    largest = std::max (largest, r2);
  }
  body.mass   = state.mass;
  body.radius = std::sqrt (Utilities::MPI::max (largest, comm));
  set_rigid_field (p);
  v.update_ghost_values ();
  distribute_constraints (v);

  if (elements.batch_active.empty ())
    elements.batch_active.assign (elements.n_batches, 1);
  for (const unsigned int b : particle_batches[p])
    elements.batch_active[b] = 0;
  any_rigid = true;
}

template <int dim>
void
ExplicitSolid<dim>::thaw (const unsigned int p)
{
  AssertThrow (p < particles.size () && bodies[p].rigid,
               ExcInternalError ("ExplicitSolid::thaw: particle " +
                                 std::to_string (p) + " is not rigid"));
  RigidBody &body = bodies[p];
  // The kept Cauchy stresses turn with the body: sigma <- R sigma R^T
  // (the current F is R times the F at freeze).
  constexpr unsigned int W  = kernel::simd_width;
  const unsigned int     nq = elements.n_q_points;
  const unsigned int     ns = elements.n_stress;
  const auto            &R  = body.rotation;
  for (const unsigned int b : particle_batches[p])
    for (unsigned int q = 0; q < nq; ++q)
      for (unsigned int l = 0; l < elements.n_lanes[b]; ++l)
      {
        double        *s = &stress[(std::size_t (b) * nq + q) * ns * W + l];
        Tensor<2, dim> S;
        S[0][0] = s[0];
        S[1][1] = s[W];
        S[0][1] = S[1][0] = s[3 * W];
        if constexpr (dim == 3)
        {
          S[2][2] = s[2 * W];
          S[1][2] = S[2][1] = s[4 * W];
          S[0][2] = S[2][0] = s[5 * W];
        }
        const Tensor<2, dim> T = R * S * transpose (R);
        s[0]                   = T[0][0];
        s[W]                   = T[1][1];
        s[3 * W]               = T[0][1];
        if constexpr (dim == 3)
        {
          s[2 * W] = T[2][2];
          s[4 * W] = T[1][2];
          s[5 * W] = T[0][2];
        }
      }
  body.rigid = false;
  any_rigid  = false;
  for (const auto &other : bodies)
    any_rigid = any_rigid || other.rigid;

  // f^n of the particle: its internal forces at this state, the kernel on
  // its batches alone with dt = 0 (no stress increment). Nothing touches
  // it, so there is no contact force; its entries of `force` are zero.
  std::vector<unsigned char> active (elements.batch_active);
  elements.batch_active.assign (elements.n_batches, 0);
  for (const unsigned int b : particle_batches[p])
    elements.batch_active[b] = 1;
  kernel::add_internal_forces (elements,
                               u.begin (),
                               v.begin (),
                               0.,
                               stress.data (),
                               plastic_state (),
                               force.begin ());
  for (const unsigned int b : particle_batches[p])
    active[b] = 1;
  elements.batch_active.swap (active);
  condense (force);
  force.compress (VectorOperation::add);
}

template <int dim>
void
ExplicitSolid<dim>::move_rigid_bodies (const double dt)
{
  for (unsigned int p = 0; p < bodies.size (); ++p)
  {
    RigidBody &body = bodies[p];
    if (!body.rigid)
      continue;
    body.centre += dt * body.velocity;
    if (!parameters.axisymmetric)
    {
      if constexpr (dim == 2)
      {
        body.angle += dt * body.angular_velocity[2];
        const double c = std::cos (body.angle), s = std::sin (body.angle);
        body.rotation[0][0] = c;
        body.rotation[0][1] = -s;
        body.rotation[1][0] = s;
        body.rotation[1][1] = c;
      }
      else
      {
        body.angular_velocity = free_rotation::step (
            body.axes, body.momentum, body.principal_inertia, dt);
        body.rotation = body.axes * transpose (body.axes_at_freeze);
      }
    }
    set_rigid_field (p);
  }
}

template <int dim>
void
ExplicitSolid<dim>::set_rigid_field (const unsigned int p)
{
  // Flat copies of the motion, so that the node loop is plain arithmetic.
  const RigidBody &body = bodies[p];
  double           R[dim][dim], c[dim], V[dim], w[3];
  for (unsigned int i = 0; i < dim; ++i)
  {
    for (unsigned int j = 0; j < dim; ++j)
      R[i][j] = body.rotation[i][j];
    c[i] = body.centre[i];
    V[i] = body.velocity[i];
  }
  for (unsigned int i = 0; i < 3; ++i)
    w[i] = body.angular_velocity[i];
  double       *uu = u.begin ();
  double       *vv = v.begin ();
  const double *r0 = shape_at_freeze.begin ();
  for (const unsigned int n : particle_nodes[p])
  {
    const auto &dofs = node_dofs[n];
    double      r[3] = {0, 0, 0};
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        r[i] += R[i][j] * r0[dofs[j]];
    // omega x r (2D: omega along z).
    const double spin[3] = {w[1] * r[2] - w[2] * r[1],
                            w[2] * r[0] - w[0] * r[2],
                            w[0] * r[1] - w[1] * r[0]};
    for (unsigned int d = 0; d < dim; ++d)
    {
      uu[dofs[d]] = c[d] + r[d] - node_position[n][d];
      vv[dofs[d]] = V[d] + spin[d];
    }
  }
}

template class ExplicitSolid<2>;
template class ExplicitSolid<3>;
} // namespace ricochet
