#ifndef ricochet_contact_penalty_contact_h
#define ricochet_contact_penalty_contact_h

#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>

#include <ricochet/contact/contact_types.h>
#include <ricochet/contact/particle_contact.h>
#include <ricochet/contact/wall_contact.h>
#include <ricochet/solid/surface_load.h>

#include <memory>
#include <string>
#include <vector>

namespace ricochet
{
/**
 * All penalty contact of a scene as one surface load of the solid
 * (SurfaceLoad): the particles against rigid walls (WallContact) and
 * against each other (ParticleContact), built on the solid's surface
 * points when the solid initializes its loads. It books its own energy
 * (penalty, friction, damping, moving walls' work), gives the solid the
 * penalty springs' share of the stable step, and reports what it measured:
 * forces and areas per particle pair and per particle-wall pair, the
 * deepest penetration and the active contact points (summed or gathered
 * over ranks: the query functions are collective).
 */
template <int dim> class PenaltyContact : public SurfaceLoad<dim>
{
public:
  using typename SurfaceLoad<dim>::State;
  using typename SurfaceLoad<dim>::VectorType;
  using typename SurfaceLoad<dim>::Energy;

  /// Walls (may be empty) and, with `between_particles`, contact between
  /// the particles (only with two or more). `axisymmetric`: forces are
  /// those of rings, only their axial part is reported.
  PenaltyContact (MPI_Comm                           comm,
                  const ContactParameters           &parameters,
                  const std::vector<RigidWall<dim>> &walls,
                  bool                               between_particles,
                  unsigned int                       n_particles,
                  unsigned int                       degree,
                  bool                               axisymmetric);

  void
  add_forces (const State &state, VectorType &force) override;

  /// From now on every add_forces adds each contact point's friction heat
  /// (penalty_law.h, friction_heat) [J] to the x entries of its nodes in
  /// `heat` (laid out like u; owned and ghost entries, not condensed),
  /// between particles split by `weights` (one per particle: the thermal
  /// effusivity), at walls all into the particle.
  void
  set_friction_heat (VectorType &heat, const std::vector<double> &weights);

  bool
  books_own_energy () const override
  {
    return true;
  }

  Energy
  energy (unsigned int particle) const override;

  bool
  has_springs () const override
  {
    return true;
  }

  /// Copies the surface and gives its points and faces the penalty
  /// stiffness penalty_stiffness (Penalty factor, E*, h).
  void
  initialize (const SurfacePoints &points, const SurfaceFaces &faces) override;

  void
  add_spring_stiffness (VectorType &stiffness) const override;

  double
  spring_frequency_multiplier () const override;

  double
  damping_ratio () const override;

  unsigned int
  n_walls () const
  {
    return walls.size ();
  }

  /// Force of particle q on particle p at the last step, [p * n_particles
  /// + q] (empty without particle contact; collective).
  std::vector<dealii::Tensor<1, dim>>
  particle_pair_forces () const;

  /// Contact area of each particle pair at the last step (collective).
  std::vector<double>
  particle_pair_areas () const;

  /// Force of each wall on each particle at the last step, [particle *
  /// n_walls + wall] (empty without walls; collective).
  std::vector<dealii::Tensor<1, dim>>
  wall_forces () const;

  /// Contact area of each particle-wall pair at the last step (collective).
  std::vector<double>
  wall_contact_areas () const;

  /// The four above at the last step, summed over the ranks in one
  /// reduction into buffers kept between calls (collective; what the
  /// contact statistics read every step).
  struct Totals
  {
    std::vector<dealii::Tensor<1, dim>> pair_forces, wall_forces;
    std::vector<double>                 pair_areas, wall_areas;
  };
  const Totals &
  totals () const;

  /// Deepest penetration into any wall or particle at the last step
  /// (collective).
  double
  max_penetration () const;

  /// Writes the active contact points of the last step (walls and
  /// particle pairs) as CSV on rank 0 (collective); see
  /// contact_point_record_size for the columns.
  void
  write_contact_points (const std::string &file_name) const;

  /// The face exchange's traffic between particles (zeros without
  /// particle contact; this rank).
  typename ParticleContact<dim>::ExchangeStatistics
  exchange_statistics () const
  {
    return particle_contact
               ? particle_contact->exchange_statistics ()
               : typename ParticleContact<dim>::ExchangeStatistics ();
  }

  /// Writes or reads the contact history a restart needs (issue 35).
  void
  checkpoint (CheckpointArchive &archive);

private:
  mutable Totals              summed;
  mutable std::vector<double> summed_flat;
  /// Friction heat output (set_friction_heat; null: none).
  VectorType                 *friction_heat = nullptr;
  MPI_Comm                    comm;
  ContactParameters           parameters;
  std::vector<RigidWall<dim>> walls;
  bool                        between_particles;
  unsigned int                n_particles;
  unsigned int                degree;
  bool                        axisymmetric;
  /// The solid's surface points (ParticleContact refers to them).
  SurfacePoints                         points;
  std::unique_ptr<WallContact<dim>>     wall_contact;
  std::unique_ptr<ParticleContact<dim>> particle_contact;
};
} // namespace ricochet

#endif
