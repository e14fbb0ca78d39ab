#include <ricochet/base/exceptions.h>
#include <ricochet/contact/contact_sizing.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace ricochet
{
namespace
{
constexpr double infinite = std::numeric_limits<double>::infinity ();

/// Thornton's yield pressure for nu = 0.3: p_y = 1.6 sigma_y (the rigid
/// tier's default Yield pressure factor).
constexpr double yield_pressure_factor = 1.6;

/// 1/x with 1/infinity = 0.
double
inverse (const double x)
{
  return std::isinf (x) ? 0. : 1. / x;
}

/// Smallest positive root x of the increasing f(x) = target, by doubling
/// and bisection (relative 1e-12).
template <typename F>
double
solve_increasing (const F &f, const double target, double high)
{
  while (f (high) < target)
    high *= 2;
  double low = 0;
  for (unsigned int i = 0; i < 200 && high - low > 1e-12 * high; ++i)
  {
    const double mid                = 0.5 * (low + high);
    (f (mid) < target ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

double
sphere_contact_radius (const double R,
                       const double m,
                       const double E,
                       const double p_y,
                       const double v,
                       bool        &plastic)
{
  const double kinetic    = 0.5 * m * v * v;
  const auto   hertz_work = [&] (const double d)
  { return 8. / 15. * E * std::sqrt (R) * std::pow (d, 2.5); };
  double delta = std::pow (kinetic / (8. / 15. * E * std::sqrt (R)), 0.4);
  plastic      = false;
  if (p_y > 0)
  {
    // Thornton (1997): yield where Hertz's peak pressure (2 E* / pi)
    // sqrt(delta / R*) reaches p_y.
    const double r       = M_PI * p_y / (2. * E);
    const double delta_y = R * r * r;
    if (delta > delta_y)
    {
      const double F_y  = 4. / 3. * E * std::sqrt (R) * std::pow (delta_y, 1.5);
      const double k    = M_PI * p_y * R;
      const double rest = kinetic - hertz_work (delta_y);
      delta   = delta_y + (-F_y + std::sqrt (F_y * F_y + 2. * k * rest)) / k;
      plastic = true;
    }
  }
  return std::sqrt (R * delta);
}

double
line_contact_half_width (const ContactBody &first,
                         const ContactBody &second,
                         const double       R,
                         const double       m,
                         const double       E,
                         const double       p_y,
                         const double       v,
                         bool              &plastic)
{
  const double kinetic = 0.5 * m * v * v;
  const double beta =
      (inverse (first.modulus) + inverse (second.modulus)) / M_PI;
  const auto half_width = [&] (const double P)
  { return std::sqrt (4. * P * R / (M_PI * E)); };
  const auto approach = [&] (const double P)
  {
    double delta = 0;
    // A rigid wall (infinite modulus) adds nothing.
    for (const auto *body : {&first, &second})
      if (!std::isinf (body->modulus))
        delta += P / (M_PI * body->modulus) *
                 (2. * std::log (4. * body->radius / half_width (P)) - 1.);
    return delta;
  };
  const auto work = [&] (const double P)
  { return 0.5 * P * approach (P) - 0.25 * beta * P * P; };
  const double b = half_width (
      solve_increasing (work, kinetic, std::max (1e-30, E * R * 1e-6)));
  plastic = false;
  if (p_y > 0)
  {
    const double delta =
        std::pow (3. * kinetic / (4. * p_y * std::sqrt (R)), 2. / 3.);
    const double b_plastic = std::sqrt (R * delta);
    if (b_plastic > b)
    {
      plastic = true;
      return b_plastic;
    }
  }
  return b;
}

template <int dim>
ContactBody
body_of (const ParticleDescription<dim> &particle,
         const SolidMaterial            &material,
         const bool                      axisymmetric)
{
  const double nu = material.poissons_ratio;
  return {particle.radius,
          material.density * particle.body_volume (axisymmetric),
          material.youngs_modulus / (1. - nu * nu),
          material.plastic
              ? yield_pressure_factor *
                    material.plasticity.flow_curve.initial_yield_stress ()
              : 0.};
}

template <int dim>
void
keep_larger (PredictedContact<dim>       &kept,
             const PredictedContact<dim> &candidate)
{
  if (candidate.found &&
      (!kept.found || candidate.contact_radius > kept.contact_radius))
    kept = candidate;
}
} // namespace

double
contact_radius_at_speed (const ContactBody &first,
                         const ContactBody &second,
                         const double       closing_speed,
                         const bool         plane_strain,
                         bool              &plastic)
{
  const double R = 1. / (inverse (first.radius) + inverse (second.radius));
  const double m = 1. / (inverse (first.mass) + inverse (second.mass));
  const double E = 1. / (inverse (first.modulus) + inverse (second.modulus));
  // Yield begins in the softer of the plastic bodies.
  double p_y = 0;
  for (const auto *body : {&first, &second})
    if (body->yield_pressure > 0)
      p_y =
          p_y > 0 ? std::min (p_y, body->yield_pressure) : body->yield_pressure;
  return plane_strain
             ? line_contact_half_width (
                   first, second, R, m, E, p_y, closing_speed, plastic)
             : sphere_contact_radius (R, m, E, p_y, closing_speed, plastic);
}

template <int dim>
std::vector<PredictedContact<dim>>
predict_touches (const std::vector<ParticleDescription<dim>> &particles,
                 const std::vector<SolidMaterial>            &materials,
                 const std::vector<RigidWall<dim>>           &walls,
                 const bool                                   particle_contact,
                 const bool                                   axisymmetric)
{
  using Shape = typename ParticleDescription<dim>::Shape;
  const bool                         plane_strain = dim == 2 && !axisymmetric;
  const auto                         n            = particles.size ();
  std::vector<PredictedContact<dim>> result;
  for (unsigned int i = 0; i < n; ++i)
  {
    if (particles[i].shape != Shape::ball)
      continue;
    const ContactBody body = body_of (particles[i], materials[i], axisymmetric);
    for (unsigned int j = i + 1; particle_contact && j < n; ++j)
    {
      if (particles[j].shape != Shape::ball)
        continue;
      // First touch of |d0 + w t| = R_i + R_j on straight paths.
      const auto   d0 = particles[j].center - particles[i].center;
      const auto   w  = particles[j].velocity - particles[i].velocity;
      const double S  = particles[i].radius + particles[j].radius;
      const double a = w * w, b = d0 * w, c = d0 * d0 - S * S;
      const double discriminant = b * b - a * c;
      if (a == 0 || b >= 0 || discriminant < 0)
        continue;
      PredictedContact<dim> contact;
      contact.time          = (-b - std::sqrt (discriminant)) / a;
      const auto normal     = (d0 + contact.time * w) / S;
      contact.closing_speed = -(w * normal);
      if (contact.closing_speed <= 0)
        continue;
      contact.found          = true;
      contact.contact_radius = contact_radius_at_speed (
          body,
          body_of (particles[j], materials[j], axisymmetric),
          contact.closing_speed,
          plane_strain,
          contact.plastic);
      contact.particle  = i;
      contact.partner   = j;
      contact.direction = normal;
      result.push_back (contact);
    }
    for (unsigned int k = 0; k < walls.size (); ++k)
    {
      const auto  &wall = walls[k];
      const double gap  = (particles[i].center - wall.point) * wall.normal -
                         particles[i].radius;
      const double speed =
          -((particles[i].velocity - wall.velocity) * wall.normal);
      if (speed <= 0)
        continue;
      PredictedContact<dim> contact;
      contact.found         = true;
      contact.particle      = i;
      contact.partner       = n + k;
      contact.time          = std::max (gap, 0.) / speed;
      contact.closing_speed = speed;
      contact.direction     = -wall.normal;
      contact.contact_radius =
          contact_radius_at_speed (body,
                                   {infinite, infinite, infinite, 0.},
                                   speed,
                                   plane_strain,
                                   contact.plastic);
      result.push_back (contact);
    }
  }
  return result;
}

template <int dim>
std::vector<PredictedContact<dim>>
largest_contacts (const std::vector<PredictedContact<dim>> &touches,
                  const unsigned int                        n_particles)
{
  std::vector<PredictedContact<dim>> result (n_particles);
  for (auto contact : touches)
  {
    keep_larger (result[contact.particle], contact);
    if (contact.partner < n_particles)
    {
      // The pair seen from its partner.
      std::swap (contact.particle, contact.partner);
      contact.direction = -contact.direction;
      keep_larger (result[contact.particle], contact);
    }
  }
  return result;
}

template <int dim>
std::vector<PredictedContact<dim>>
predict_contacts (const std::vector<ParticleDescription<dim>> &particles,
                  const std::vector<SolidMaterial>            &materials,
                  const std::vector<RigidWall<dim>>           &walls,
                  const bool                                   particle_contact,
                  const bool                                   axisymmetric)
{
  return largest_contacts (
      predict_touches (
          particles, materials, walls, particle_contact, axisymmetric),
      particles.size ());
}

template <int dim>
void
size_contact_zones (std::vector<ParticleDescription<dim>>    &particles,
                    const std::vector<PredictedContact<dim>> &predicted,
                    const bool                                axisymmetric,
                    std::ostream                             &log)
{
  for (unsigned int i = 0; i < particles.size (); ++i)
  {
    auto &p = particles[i];
    if (!(p.auto_levels || p.auto_direction || p.auto_radius))
      continue;
    const auto        &c = predicted[i];
    std::ostringstream where;
    where << "Particles/Particle " << i;
    AssertThrow (
        c.found,
        ExcInputError (
            where.str () +
            ": 'auto' in its Local refinement entries needs a predicted "
            "contact, but on straight paths from the initial positions and "
            "velocities it meets no other sphere or disk and no wall (is it "
            "moving, and is Contact/Particle contact on?); give the levels, "
            "direction and radius as numbers"));
    if (p.auto_direction)
      p.local_refinement_direction = c.direction;
    if (p.auto_radius)
      p.local_refinement_radius =
          contact_zone_factor * c.contact_radius / p.radius;
    if (p.auto_levels)
      p.contact_element_size = c.contact_radius / p.elements_per_contact_radius;
    auto shown = p.local_refinement_direction; // no "-0" in the log
    for (unsigned int d = 0; d < dim; ++d)
      shown[d] += 0.;
    log << "  contact sizing, particle " << i << ": first touch with "
        << (c.partner < particles.size () ? "particle " : "wall ")
        << (c.partner < particles.size () ? c.partner
                                          : c.partner - particles.size ())
        << " at t = " << c.time << " s, closing speed " << c.closing_speed
        << " m/s, predicted contact "
        << (dim == 2 && !axisymmetric ? "half-width " : "radius ")
        << c.contact_radius << " m = " << c.contact_radius / p.radius << " R ("
        << (c.plastic ? "yielding" : "elastic") << ")\n    refined within "
        << p.local_refinement_radius << " R of the direction (" << shown << ")";
    if (p.auto_levels)
      log << " to surface elements <= " << p.contact_element_size << " m";
    log << "\n";
  }
}

template <int dim>
std::string
severity_warnings (const std::vector<ParticleDescription<dim>> &particles,
                   const std::vector<SolidMaterial>            &materials,
                   const std::vector<PredictedContact<dim>>    &touches,
                   const double                                 elastic_limit,
                   const double                                 plastic_limit)
{
  const auto bar_speed = [&] (const unsigned int i)
  { return std::sqrt (materials[i].youngs_modulus / materials[i].density); };
  std::ostringstream out;
  for (const auto &c : touches)
  {
    const unsigned int i      = c.particle;
    const bool         wall   = c.partner >= particles.size ();
    const unsigned int j      = wall ? i : c.partner;
    const unsigned int softer = bar_speed (j) < bar_speed (i) ? j : i;
    const bool         plastic =
        materials[i].plastic || (!wall && materials[j].plastic);
    const double severity = c.closing_speed / bar_speed (softer);
    const double limit    = plastic ? plastic_limit : elastic_limit;
    if (severity <= limit)
      continue;
    out << "WARNING: particle " << i << " and "
        << (wall ? "wall " : "particle ")
        << (wall ? c.partner - particles.size () : c.partner)
        << " are predicted to meet at " << c.closing_speed << " m/s, "
        << severity
        << " of the bar-wave speed sqrt(E / rho) = " << bar_speed (softer)
        << " m/s of particle " << softer << "; scripts/stability-sweep saw "
        << (plastic ? "J2" : "elastic")
        << " finite-element pairs stop beyond about " << limit
        << " (inverted elements or energy created, doc/trade-study.md): "
           "expect the run to stop, or use rigid particles\n";
  }
  return out.str ();
}

template struct PredictedContact<2>;
template struct PredictedContact<3>;
#define RICOCHET_INSTANTIATE(dim)                                              \
  template std::vector<PredictedContact<dim>> predict_touches (                \
      const std::vector<ParticleDescription<dim>> &,                           \
      const std::vector<SolidMaterial> &,                                      \
      const std::vector<RigidWall<dim>> &,                                     \
      bool,                                                                    \
      bool);                                                                   \
  template std::vector<PredictedContact<dim>> largest_contacts (               \
      const std::vector<PredictedContact<dim>> &, unsigned int);               \
  template std::vector<PredictedContact<dim>> predict_contacts (               \
      const std::vector<ParticleDescription<dim>> &,                           \
      const std::vector<SolidMaterial> &,                                      \
      const std::vector<RigidWall<dim>> &,                                     \
      bool,                                                                    \
      bool);                                                                   \
  template std::string severity_warnings (                                     \
      const std::vector<ParticleDescription<dim>> &,                           \
      const std::vector<SolidMaterial> &,                                      \
      const std::vector<PredictedContact<dim>> &,                              \
      double,                                                                  \
      double);                                                                 \
  template void size_contact_zones (                                           \
      std::vector<ParticleDescription<dim>> &,                                 \
      const std::vector<PredictedContact<dim>> &,                              \
      bool,                                                                    \
      std::ostream &);
RICOCHET_INSTANTIATE (2)
RICOCHET_INSTANTIATE (3)
#undef RICOCHET_INSTANTIATE
} // namespace ricochet
