#ifndef ricochet_contact_contact_sizing_h
#define ricochet_contact_contact_sizing_h

#include <deal.II/base/tensor.h>

#include <ricochet/contact/contact_types.h>
#include <ricochet/geometry/particle_description.h>
#include <ricochet/material/solid_material.h>

#include <ostream>
#include <string>
#include <vector>

namespace ricochet
{
/**
 * The largest contact a particle is predicted to make, from the initial
 * motion: every pair of spheres or disks and every sphere–wall pair is
 * followed on straight paths (no gravity, gas or earlier collision) to its
 * first touch, and the contact radius at the closing speed then comes from
 * the contact law of the two materials (contact_radius_at_speed).
 */
template <int dim> struct PredictedContact
{
  bool         found          = false;
  unsigned int particle       = 0; ///< whose contact this is
  unsigned int partner        = 0; ///< a particle, or n_particles + wall index
  double       time           = 0; ///< of the first touch [s]
  double       closing_speed  = 0; ///< normal relative speed then [m/s]
  double       contact_radius = 0; ///< a [m] (plane strain: half-width)
  bool         plastic        = false; ///< the yield estimate decided a
  /// Unit vector from the particle's center to the contact point.
  dealii::Tensor<1, dim> direction;
};

/**
 * One body of a predicted contact: radius (infinite: a wall), mass
 * (a wall: infinite; plane strain: per metre), plane-strain modulus
 * E / (1 - nu^2) (a rigid wall: infinite) and yield pressure p_y
 * (0: elastic).
 */
struct ContactBody
{
  double radius, mass, modulus, yield_pressure;
};

/**
 * Largest contact radius [m] of two bodies meeting at closing speed v.
 * Spheres (3D and axisymmetric): Hertz, a = sqrt(R* delta_max) with
 * delta_max from (8/15) E* sqrt(R*) delta^{5/2} = m* v^2 / 2; with a
 * yield pressure, Thornton's (1997) elastic–perfectly plastic loading
 * (Hertz up to delta_y, then F = F_y + pi p_y R* (delta - delta_y)),
 * still a = sqrt(R* delta). Plane strain (cylinders): the Hertz line
 * contact, half-width b = sqrt(4 P R* / (pi E*)), with the approach of the
 * centres delta = sum_k P / (pi E'_k) (2 ln(4 R_k / b) - 1) (Johnson 1985,
 * Contact Mechanics, eq. 5.36) and the work W = P delta / 2 - P^2 / 4
 * sum_k 1 / (pi E'_k) set to m* v^2 / 2; yielding: the larger of that and
 * the flattened half-width with mean pressure p_y, b = sqrt(R* delta),
 * (4/3) p_y sqrt(R*) delta^{3/2} = m* v^2 / 2. `plastic` says which won.
 */
double
contact_radius_at_speed (const ContactBody &first,
                         const ContactBody &second,
                         double             closing_speed,
                         bool               plane_strain,
                         bool              &plastic);

/// Every predicted first touch: each pair of spheres or disks that
/// closes (particle < partner) and each sphere–wall pair that closes.
template <int dim>
std::vector<PredictedContact<dim>>
predict_touches (const std::vector<ParticleDescription<dim>> &particles,
                 const std::vector<SolidMaterial>            &materials,
                 const std::vector<RigidWall<dim>>           &walls,
                 bool                                         particle_contact,
                 bool                                         axisymmetric);

/// Per particle of n_particles, its touch (of `touches`) with the largest
/// contact radius, seen from it (found = false: none).
template <int dim>
std::vector<PredictedContact<dim>>
largest_contacts (const std::vector<PredictedContact<dim>> &touches,
                  unsigned int                              n_particles);

/// largest_contacts (predict_touches (...)).
template <int dim>
std::vector<PredictedContact<dim>>
predict_contacts (const std::vector<ParticleDescription<dim>> &particles,
                  const std::vector<SolidMaterial>            &materials,
                  const std::vector<RigidWall<dim>>           &walls,
                  bool                                         particle_contact,
                  bool                                         axisymmetric);

/**
 * Resolves the 'auto' refinement entries of every particle from its
 * predicted contact (largest_contacts): the direction toward it, a zone of
 * `zone_factor` contact radii, and surface elements of at most a / N
 * (N = Elements per contact radius). One line per such particle goes to
 * `log`; a particle with an 'auto' entry and no predicted contact is an
 * ExcInputError that says so.
 */
template <int dim>
void
size_contact_zones (std::vector<ParticleDescription<dim>>    &particles,
                    const std::vector<PredictedContact<dim>> &predicted,
                    bool                                      axisymmetric,
                    std::ostream                             &log);

/**
 * Warnings (one line each, empty if none) for the predicted touches
 * (predict_touches: every one, not only each particle's largest) whose
 * closing speed exceeds `elastic_limit` (J2 materials: `plastic_limit`) of
 * the softer body's bar-wave speed sqrt(E / rho): beyond the range where
 * scripts/stability-sweep saw finite-element pairs run (doc/trade-study.md).
 */
template <int dim>
std::string
severity_warnings (const std::vector<ParticleDescription<dim>> &particles,
                   const std::vector<SolidMaterial>            &materials,
                   const std::vector<PredictedContact<dim>>    &touches,
                   double elastic_limit = 0.3,
                   double plastic_limit = 0.15);

/// The zone of 'Local refinement radius = auto': this many contact radii.
constexpr double contact_zone_factor = 3;
} // namespace ricochet

#endif
