#ifndef ricochet_contact_particle_contact_h
#define ricochet_contact_particle_contact_h

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>
#include <deal.II/fe/fe_q.h>

#include <ricochet/contact/contact_types.h>
#include <ricochet/solid/surface_load.h>

#include <array>
#include <vector>

namespace ricochet
{
class CheckpointArchive;

/**
 * Element-to-element penalty contact between the surfaces of different
 * particles. Every surface quadrature point of particle p near particle q
 * is projected onto the closest face of q (closest-point projection onto the
 * actual face, bilinear or biquadratic, by Gauss–Newton); with the gap
 * g = (x - y) . n_q < 0 the traction of the penalty law (penalty_law.h) acts
 * on the point and its reaction on the face's nodes at the projection, so
 * linear and angular momentum are conserved exactly. Both surfaces are
 * tested (two passes) with half the stiffness each.
 *
 * Parallel: per-particle bounding boxes are reduced every step; where two
 * particles' boxes overlap, the faces in the overlap are gathered on every
 * rank (positions and velocities), searched through an R-tree, and the
 * reactions on faces of other ranks are summed back. Nothing is exchanged
 * while no boxes overlap.
 */
template <int dim> class ParticleContact
{
public:
  ParticleContact (const ContactParameters &parameters,
                   unsigned int             n_particles,
                   unsigned int             degree,
                   MPI_Comm                 comm);

  void
  initialize (const SurfacePoints &points, SurfaceFaces &&faces);

  /// Adds the contact forces at t_{n+1} (positions X + u, velocities
  /// v_{n+1/2}) to `force` and accumulates the contact work per particle.
  void
  add_forces (const double *reference_position,
              const double *u,
              const double *v,
              double        dt,
              double       *force,
              double       *heat = nullptr);

  /// Where add_forces gets `heat`: each particle's share weight of the
  /// friction heat made between two surfaces (its thermal effusivity
  /// sqrt(k rho c), Blok's partition; equal weights halve it).
  void
  set_heat_partition (const std::vector<double> &weights)
  {
    heat_weight = weights;
  }

  /// Per particle: the energy booked by particle contact (this rank;
  /// boundary_work stays zero).
  const ContactEnergies &
  energies () const
  {
    return energy;
  }

  /// [p * n_particles + q]: force of q on p in the last call (this rank).
  const std::vector<dealii::Tensor<1, dim>> &
  pair_forces () const
  {
    return forces;
  }

  /// [p * n_particles + q]: contact area (mean of both surfaces, this rank).
  const std::vector<double> &
  pair_areas () const
  {
    return areas;
  }

  double
  max_penetration () const
  {
    return deepest;
  }

  /// Active contact points of the last call on this rank (see
  /// contact_point_record_size).
  const std::vector<double> &
  active_points () const
  {
    return active;
  }

  /// Writes or reads the contact history a restart needs (issue 35).
  void
  checkpoint (CheckpointArchive &archive);

private:
  struct Projection
  {
    double                 distance2 = 0;
    double                 xi[2]     = {0, 0};
    dealii::Point<dim>     y;
    dealii::Tensor<1, dim> normal;
  };

  /// Values and gradients of the face's shape functions at xi (nodes in
  /// FE_Q<dim-1> order), from 1D Lagrange polynomials: no virtual calls.
  void
  face_shape (const double *xi, double *phi, double (*grad)[2]) const;

  /// Closest point of shared face `f` to x.
  Projection
  project (unsigned int f, const dealii::Point<dim> &x) const;

  ContactParameters parameters;
  unsigned int      n_particles;
  MPI_Comm          comm;
  unsigned int      degree;
  /// [node]: lexicographic position (i, j) of each face node.
  std::vector<std::array<unsigned int, 2>> lexicographic;
  const SurfacePoints                     *points = nullptr;
  SurfaceFaces                             faces;

  // Per point: tangential traction, sliding flag, last traction, its
  // damping part and the partner face's velocity at the projection.
  std::vector<dealii::Tensor<1, dim>> tangential, previous, previous_damping,
      face_velocity;
  std::vector<unsigned char> sliding;
  /// [point]: stick-spring stiffness of its last contact (friction heat
  /// when it ends), and the particles' heat share weights.
  std::vector<double> last_kt, heat_weight;

  /// Packed face record: particle, owner rank, local face, orientation,
  /// stiffness, mass per area, then node positions and node velocities.
  static constexpr unsigned int header_size = 6;

  /**
   * Step 3 of add_forces: every rank states, per pair and side, the box
   * of its surface points inside the pair's overlap ("need") and the box
   * of its faces there widened as in the search tree ("have"; one
   * all-gather of these boxes). A face goes to exactly the ranks whose
   * need box of the partner particle its widened box meets, point to
   * point; `shared` then holds the faces this rank's points can touch,
   * ordered by owner rank. Both sides find the partners from the same
   * gathered boxes, so every message is expected.
   */
  void
  exchange_faces (const double *X, const double *u, const double *v);
  /// Step 6: each shared face's reactions (and heat) back to its owner,
  /// which adds them to `force` (and `heat`) in rank order.
  void
  return_reactions (std::size_t stride, double *force, double *heat);

  // Work arrays, kept between calls.
  std::vector<double> boxes;  // [particle][2 dim] (-min, max)
  std::vector<double> shared; // packed faces this rank's points can touch
  std::vector<double> reaction;
  /// [pair][side][need, have][2 dim] of this rank, and of every rank.
  std::vector<double> local_boxes, all_boxes;
  /// Ranks this one sends faces to, and receives faces from (increasing).
  std::vector<unsigned int> send_to, receive_from;
  /// [send_to entry]: packed faces, their local indices, the reactions
  /// that come back.
  std::vector<std::vector<double>>       outgoing, returned;
  std::vector<std::vector<unsigned int>> sent_faces;
  /// [receive_from entry]: first shared face from that rank; last: end.
  std::vector<unsigned int> received_start;
  std::vector<MPI_Request>  requests;
  /// [point]: its position at this call (step 3; step 5 reads it).
  std::vector<dealii::Point<dim>> point_position;
  /// Local faces in an overlap: index, widened box [-min, max] (2 dim).
  std::vector<unsigned int> near_faces;
  std::vector<double>       near_boxes;
  /// The search tree's leaves (shared faces' widened boxes) and one
  /// query's hits (step 4 and 5; kept so that no step allocates them).
  std::vector<std::pair<dealii::BoundingBox<dim>, unsigned int>> leaves, hits;

public:
  /// The exchange's traffic since the start (this rank): calls, messages
  /// and bytes sent point to point (faces and reactions), bytes received
  /// in the all-gather of the boxes, and the wall time spent in the
  /// exchange's MPI calls (waiting for the other ranks to arrive included:
  /// the part of the contact time that is not this rank's own work).
  struct ExchangeStatistics
  {
    unsigned long calls = 0, messages = 0;
    double        bytes = 0, box_bytes = 0, mpi_seconds = 0;
  };
  const ExchangeStatistics &
  exchange_statistics () const
  {
    return traffic;
  }

private:
  ExchangeStatistics                                 traffic;
  std::vector<std::pair<unsigned int, unsigned int>> pairs;
  std::vector<dealii::BoundingBox<dim>>              overlap;

  ContactEnergies                     energy;
  std::vector<double>                 areas;
  std::vector<dealii::Tensor<1, dim>> forces;
  double                              deepest = 0;
  std::vector<double>                 active;
  unsigned int                        record_size = 0;
};
} // namespace ricochet

#endif
