#ifndef ricochet_contact_contact_types_h
#define ricochet_contact_contact_types_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <string>
#include <vector>

namespace ricochet
{
/// The penalty law and Coulomb friction shared by all contact pairs.
struct ContactParameters
{
  /// k = factor * E* / h: normal penalty stiffness per unit area.
  double penalty_factor = 20.;
  /// Normal contact damping as a fraction of the critical damping of the
  /// surface layer on its penalty spring (penalty_law.h, normal_damping).
  double normal_damping_ratio = 0.5;
  /// Tangential (stick) penalty as a fraction of the normal one.
  double tangential_penalty_ratio = 1.;
  double static_friction          = 0.;
  /// Contact between the particles' surfaces (walls are separate).
  bool   particle_contact = true;
  double dynamic_friction = 0.;
  /// Time constant of the contact-force filter [s]; < 0: automatic.
  double force_filter_time = -1;

  static void
  declare_parameters (dealii::ParameterHandler &prm);
  /// Reads subsection Contact.
  void
  parse_parameters (dealii::ParameterHandler &prm);
};

/**
 * The active contact points of the last step as flat records of
 * `contact_point_record_size (dim)` numbers: body (particle id), other body
 * (a particle id, or n_particles + wall index), position (dim), gap,
 * normal pressure and tangential traction magnitude [Pa]. For particle
 * pairs the pressure counts both passes (twice the point's own pass).
 */
inline unsigned int
contact_point_record_size (const unsigned int dim)
{
  return 5 + dim;
}

/// A rigid plane: particles stay on the side the normal points to.
template <int dim> struct RigidWall
{
  dealii::Point<dim>     point;
  dealii::Tensor<1, dim> normal;
  dealii::Tensor<1, dim> velocity;
  /// The penalty law of this wall: Contact's, with the wall's own friction
  /// coefficients where the .prm gives them.
  ContactParameters friction;

  static void
  declare_parameters (dealii::ParameterHandler &prm);
  void
  parse_parameters (dealii::ParameterHandler &prm, const std::string &where);
  /// Reads the wall's Static/Dynamic friction ('inherit' = from `contact`).
  void
  parse_friction (dealii::ParameterHandler &prm,
                  const std::string        &where,
                  const ContactParameters  &contact);
};

/**
 * Per particle, the energy a contact law has booked on this rank: the work
 * it took out of the particle (penalty energy plus dissipation, the
 * trapezoidal rule of the solid's internal work), the energy held in its
 * springs now, the work moving walls did on the particle through the
 * contact tractions (zero between particles and for fixed walls) and the
 * part of the absorbed work dissipated by the normal damping.
 * absorbed + boundary_work - stored is the work of friction and damping.
 */
struct ContactEnergies
{
  explicit ContactEnergies (const unsigned int n_particles)
      : absorbed (n_particles, 0.), stored (n_particles, 0.),
        boundary_work (n_particles, 0.), damping (n_particles, 0.)
  {
  }
  std::vector<double> absorbed, stored, boundary_work, damping;
};

} // namespace ricochet

#endif
