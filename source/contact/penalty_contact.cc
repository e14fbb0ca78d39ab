#include <ricochet/base/exceptions.h>
#include <ricochet/contact/penalty_contact.h>
#include <ricochet/contact/penalty_law.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>

namespace ricochet
{
using namespace dealii;

template <int dim>
PenaltyContact<dim>::PenaltyContact (MPI_Comm                 comm,
                                     const ContactParameters &parameters,
                                     const std::vector<RigidWall<dim>> &walls,
                                     const bool         between_particles,
                                     const unsigned int n_particles,
                                     const unsigned int degree,
                                     const bool         axisymmetric)
    : comm (comm), parameters (parameters), walls (walls),
      between_particles (between_particles), n_particles (n_particles),
      degree (degree), axisymmetric (axisymmetric)
{
}

template <int dim>
void
PenaltyContact<dim>::initialize (const SurfacePoints &surface_points,
                                 const SurfaceFaces  &faces)
{
  points = surface_points;
  points.stiffness.resize (points.size ());
  for (unsigned int q = 0; q < points.size (); ++q)
    points.stiffness[q] = penalty_stiffness (
        parameters.penalty_factor, points.modulus[q], points.face_size[q]);
  SurfaceFaces stiff_faces = faces;
  stiff_faces.stiffness.resize (faces.size ());
  for (unsigned int f = 0; f < faces.size (); ++f)
    stiff_faces.stiffness[f] = penalty_stiffness (
        parameters.penalty_factor, faces.modulus[f], faces.face_size[f]);
  if (!walls.empty ())
  {
    wall_contact = std::make_unique<WallContact<dim>> (walls, n_particles);
    wall_contact->initialize (SurfacePoints (points));
  }
  // Particle pairs need two particles.
  if (between_particles && n_particles > 1)
  {
    particle_contact = std::make_unique<ParticleContact<dim>> (
        parameters, n_particles, degree, comm);
    particle_contact->initialize (points, std::move (stiff_faces));
  }
}

template <int dim>
void
PenaltyContact<dim>::add_spring_stiffness (VectorType &stiffness) const
{
  // Lumped: always positive (N >= 0 at the Gauss points for Q1; |N| bounds
  // it for Q2). In the order of the points (face, point, node, component).
  const unsigned int nn = points.nodes_per_face;
  for (unsigned int q = 0; q < points.size (); ++q)
    for (unsigned int a = 0; a < nn; ++a)
    {
      const double N = points.shape[std::size_t (q) * nn + a];
      for (unsigned int d = 0; d < dim; ++d)
        stiffness.local_element (
            points.dof_index[(std::size_t (q) * nn + a) * dim + d]) +=
            points.stiffness[q] * std::abs (N) * points.weight[q];
    }
}

template <int dim>
void
PenaltyContact<dim>::add_forces (const State &state, VectorType &force)
{
  const double *X    = state.reference_position.begin ();
  const double *u    = state.displacement.begin ();
  const double *v    = state.velocity.begin ();
  double       *ff   = force.begin ();
  double       *heat = friction_heat ? friction_heat->begin () : nullptr;
  if (wall_contact)
    wall_contact->add_forces (X, u, v, state.time, state.dt, ff, heat);
  if (particle_contact)
    particle_contact->add_forces (X, u, v, state.dt, ff, heat);
}

template <int dim>
void
PenaltyContact<dim>::set_friction_heat (VectorType                &heat,
                                        const std::vector<double> &weights)
{
  friction_heat = &heat;
  if (particle_contact)
    particle_contact->set_heat_partition (weights);
}

template <int dim>
typename PenaltyContact<dim>::Energy
PenaltyContact<dim>::energy (const unsigned int p) const
{
  Energy e;
  for (const ContactEnergies *c :
       {wall_contact ? &wall_contact->energies () : nullptr,
        particle_contact ? &particle_contact->energies () : nullptr})
    if (c)
    {
      e.absorbed += c->absorbed[p];
      e.stored += c->stored[p];
      e.boundary_work += c->boundary_work[p];
      e.damping += c->damping[p];
    }
  return e;
}

template <int dim>
double
PenaltyContact<dim>::spring_frequency_multiplier () const
{
  // Between two particles the penalty spring joins two moving nodes:
  // omega^2 = k (1/m_a + 1/m_b) <= 2 max_a K_a/m_a. (Without this factor the
  // two-sphere study at 23k cells went unstable: energy error 8 %.)
  return particle_contact ? 2. : wall_contact ? 1. : 0.;
}

template <int dim>
double
PenaltyContact<dim>::damping_ratio () const
{
  double ratio = 0;
  if (particle_contact)
    ratio = parameters.normal_damping_ratio;
  if (wall_contact)
    for (const auto &wall : walls)
      ratio = std::max (ratio, wall.friction.normal_damping_ratio);
  return ratio;
}

template <int dim>
const typename PenaltyContact<dim>::Totals &
PenaltyContact<dim>::totals () const
{
  static const std::vector<Tensor<1, dim>> no_forces;
  static const std::vector<double>         no_areas;
  const auto                              &pair_forces =
      particle_contact ? particle_contact->pair_forces () : no_forces;
  const auto &pair_areas =
      particle_contact ? particle_contact->pair_areas () : no_areas;
  const auto &wall_forces =
      wall_contact ? wall_contact->wall_forces () : no_forces;
  const auto &wall_areas =
      wall_contact ? wall_contact->contact_areas () : no_areas;
  // This rank's values in one flat buffer, one sum over the ranks.
  summed_flat.clear ();
  for (const auto *forces : {&pair_forces, &wall_forces})
    for (const auto &f : *forces)
      for (unsigned int d = 0; d < dim; ++d)
        summed_flat.push_back (f[d]);
  summed_flat.insert (
      summed_flat.end (), pair_areas.begin (), pair_areas.end ());
  summed_flat.insert (
      summed_flat.end (), wall_areas.begin (), wall_areas.end ());
  if (!summed_flat.empty ())
    MPI_Allreduce (MPI_IN_PLACE,
                   summed_flat.data (),
                   summed_flat.size (),
                   MPI_DOUBLE,
                   MPI_SUM,
                   comm);
  // The radial components of ring forces cancel around the axis: only the
  // axial part of an axisymmetric force is a force on the body.
  const double *x      = summed_flat.data ();
  auto          unpack = [&] (const std::size_t n, auto &forces)
  {
    forces.resize (n);
    for (auto &f : forces)
      for (unsigned int d = 0; d < dim; ++d, ++x)
        f[d] = axisymmetric && d == dim - 1 ? 0. : *x;
  };
  unpack (pair_forces.size (), summed.pair_forces);
  unpack (wall_forces.size (), summed.wall_forces);
  summed.pair_areas.assign (x, x + pair_areas.size ());
  x += pair_areas.size ();
  summed.wall_areas.assign (x, x + wall_areas.size ());
  return summed;
}

template <int dim>
std::vector<Tensor<1, dim>>
PenaltyContact<dim>::particle_pair_forces () const
{
  return totals ().pair_forces;
}

template <int dim>
std::vector<double>
PenaltyContact<dim>::particle_pair_areas () const
{
  return totals ().pair_areas;
}

template <int dim>
std::vector<Tensor<1, dim>>
PenaltyContact<dim>::wall_forces () const
{
  return totals ().wall_forces;
}

template <int dim>
std::vector<double>
PenaltyContact<dim>::wall_contact_areas () const
{
  return totals ().wall_areas;
}

template <int dim>
double
PenaltyContact<dim>::max_penetration () const
{
  return Utilities::MPI::max (
      std::max (wall_contact ? wall_contact->max_penetration () : 0.,
                particle_contact ? particle_contact->max_penetration () : 0.),
      comm);
}

template <int dim>
void
PenaltyContact<dim>::write_contact_points (const std::string &file_name) const
{
  std::vector<double> local;
  if (wall_contact)
    local = wall_contact->active_points ();
  if (particle_contact)
    local.insert (local.end (),
                  particle_contact->active_points ().begin (),
                  particle_contact->active_points ().end ());
  const auto all = Utilities::MPI::gather (comm, local, 0);
  if (Utilities::MPI::this_mpi_process (comm) != 0)
    return;
  std::ofstream out (file_name);
  AssertThrow (out.good (),
               ExcInputError ("cannot write the file <" + file_name + ">"));
  const char *axes[3] = {"x", "y", "z"};
  out << "body,other";
  for (unsigned int d = 0; d < dim; ++d)
    out << "," << axes[d];
  out << ",gap,pressure,tangential_traction\n";
  out << std::setprecision (12);
  const unsigned int size = contact_point_record_size (dim);
  for (const auto &records : all)
    for (std::size_t r = 0; r + size <= records.size (); r += size)
    {
      for (unsigned int c = 0; c < size; ++c)
        out << (c > 0 ? "," : "") << records[r + c];
      out << "\n";
    }
}

template class PenaltyContact<2>;
template class PenaltyContact<3>;
} // namespace ricochet
