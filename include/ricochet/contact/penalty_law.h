#ifndef ricochet_contact_penalty_law_h
#define ricochet_contact_penalty_law_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <ricochet/contact/contact_types.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace ricochet
{
/**
 * Normal penalty stiffness per unit area [Pa/m] of a surface face (the law
 * of Contact/Penalty factor): k = factor E* / h, with E* = E / (1 - nu^2)
 * of the face's material and h its reference size (length in 2D, square
 * root of the area in 3D). A stiffness that scales with the element keeps
 * the penetration a fixed fraction of the surface cells under refinement.
 */
inline double
penalty_stiffness (const double factor, const double e_star, const double h)
{
  return factor * e_star / h;
}

/**
 * Normal damping coefficient per unit area [Pa s/m] of a contact point:
 * the fraction `ratio` of the critical damping 2 sqrt(k mu) of the surface
 * layer (mass per unit area mu) on its penalty spring (stiffness per unit
 * area k). For two deformable surfaces mu is the reduced mass per area.
 */
inline double
normal_damping (const double ratio, const double k, const double mu)
{
  return 2 * ratio * std::sqrt (k * mu);
}

/**
 * Traction at one contact point from the penalty law with Coulomb friction:
 * normal pressure p = max(0, k (-gap) - c v_n), with v_n the normal
 * relative velocity (negative while closing) and c the normal damping per
 * unit area (normal_damping()); tangential part updated incrementally from
 * the tangential relative velocity with the stick penalty k_t and limited
 * to mu_s p while sticking, mu_d p once sliding. `tangential` and `sliding`
 * are the point's state; `stored` gets the energy held by the two springs,
 * `damping_pressure` the part of p the damper carries (p minus the spring
 * pressure; it takes energy out at the rate -damping_pressure v_n >= 0).
 */
template <int dim>
inline dealii::Tensor<1, dim>
penalty_traction (const ContactParameters      &parameters,
                  const double                  k,
                  const double                  c,
                  const double                  gap,
                  const dealii::Tensor<1, dim> &normal,
                  const dealii::Tensor<1, dim> &relative_velocity,
                  const double                  dt,
                  dealii::Tensor<1, dim>       &tangential,
                  unsigned char                &sliding,
                  double                       &stored,
                  double                       &damping_pressure)
{
  // The damper may slow the separation down to zero pressure but never
  // pull the surfaces together (no adhesion). (Limiting it to the spring's
  // pressure as well, so that an arriving node meets no damper jump, made
  // the J2 histories spikier: doc/validation.md.)
  const double spring = -k * gap;
  const double pressure =
      std::max (0., spring - c * (relative_velocity * normal));
  damping_pressure            = pressure - spring;
  const double           kt   = parameters.tangential_penalty_ratio * k;
  dealii::Tensor<1, dim> slip = relative_velocity;
  slip -= (slip * normal) * normal;
  // Keep the stored traction tangential as the normal turns.
  tangential -= (tangential * normal) * normal;
  // The traction on the point opposes its sliding.
  const dealii::Tensor<1, dim> trial = tangential - kt * dt * slip;
  const double                 size  = trial.norm ();
  const double                 limit =
      (sliding ? parameters.dynamic_friction : parameters.static_friction) *
      pressure;
  if (size > limit)
  {
    tangential = parameters.dynamic_friction * pressure / size * trial;
    sliding    = 1;
  }
  else
  {
    tangential = trial;
    sliding    = 0;
  }
  stored = 0.5 * (-spring * gap + tangential.norm_square () / kt);
  return pressure * normal + tangential;
}

/**
 * Heat made by friction at one contact point over a step, per unit area:
 * the work of the tangential (stick-spring) traction on the relative
 * velocity, by the trapezoidal rule as the energy books take it, less the
 * change of the energy the stick spring holds,
 *   -dt/2 (tau^{n+1} + tau^n) . v_rel - (|tau^{n+1}|^2 - |tau^n|^2) / (2 k_t).
 * Zero while the point sticks on a plane that does not turn (tau^{n+1} =
 * tau^n - k_t dt v_rel), the Coulomb dissipation while it slides, and the
 * spring's energy when the point leaves the contact (tau^{n+1} = 0).
 */
template <int dim>
inline double
friction_heat (const dealii::Tensor<1, dim> &tau_new,
               const dealii::Tensor<1, dim> &tau_old,
               const dealii::Tensor<1, dim> &relative_velocity,
               const double                  dt,
               const double                  kt)
{
  if (!(kt > 0))
    return 0.;
  return -0.5 * dt * ((tau_new + tau_old) * relative_velocity) -
         (tau_new.norm_square () - tau_old.norm_square ()) / (2 * kt);
}

/// Appends one contact-point record (see contact_point_record_size).
template <int dim>
inline void
record_contact_point (std::vector<double>          &records,
                      const unsigned int            body,
                      const unsigned int            other,
                      const dealii::Point<dim>     &x,
                      const double                  gap,
                      const dealii::Tensor<1, dim> &traction,
                      const dealii::Tensor<1, dim> &normal,
                      const double                  passes)
{
  const double pressure = traction * normal;
  records.push_back (body);
  records.push_back (other);
  for (unsigned int d = 0; d < dim; ++d)
    records.push_back (x[d]);
  records.push_back (gap);
  records.push_back (passes * pressure);
  records.push_back (passes * (traction - pressure * normal).norm ());
}
} // namespace ricochet

#endif
