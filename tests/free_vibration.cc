// Free radial vibration of an elastic disk (2D plane strain) and sphere (3D)
// started with the fundamental radial mode shape as velocity.
//  - Frequency against the analytic root (within 2 %):
//      disk   (lambda + 2 mu) x J0(x) = 2 mu J1(x),
//      sphere x cot x = 1 - (lambda + 2 mu) x^2 / (4 mu),
//    omega = x c_p / b (from u = J1(kr) or j1(kr) and sigma_rr(b) = 0).
//  - Energy drift of the disk below 0.1 % over 10^4 steps.
#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/mpi.h>

#include "test_tools.h"

#include <cmath>

using namespace dealii;
using namespace ricochet;

namespace
{
double
bisect (const std::function<double (double)> &f, double a, double b)
{
  for (int i = 0; i < 200; ++i)
  {
    const double m               = 0.5 * (a + b);
    (f (a) * f (m) <= 0 ? b : a) = m;
  }
  return 0.5 * (a + b);
}

template <int dim> class RadialMode : public Function<dim>
{
public:
  RadialMode (const double k, const double b, const double amplitude)
      : Function<dim> (dim), k (k), b (b), amplitude (amplitude)
  {
  }
  double
  value (const Point<dim> &p, const unsigned int c) const override
  {
    const double r = p.norm ();
    if (r == 0)
      return 0;
    return amplitude * shape (k * r) / shape (k * b) * p[c] / r;
  }
  static double
  shape (const double x)
  {
    return dim == 2 ? std::cyl_bessel_j (1., x) : std::sph_bessel (1, x);
  }
  const double k, b, amplitude;
};
} // namespace

template <int dim>
void
vibrate (const unsigned int degree,
         const unsigned int refinement,
         const unsigned int drift_steps)
{
  const double        b = 1e-3;
  const SolidMaterial steel;
  const double        l = steel.lame_lambda (), mu = steel.shear_modulus ();
  const double        x =
      dim == 2 ? bisect (
                     [&] (double x)
                     {
                       return (l + 2 * mu) * x * std::cyl_bessel_j (0., x) -
                              2 * mu * std::cyl_bessel_j (1., x);
                     },
                     0.5,
                     2.404)
                      : bisect (
                     [&] (double x)
                     {
                       return (l + 2 * mu) * x * x * std::sin (x) -
                              4 * mu * (std::sin (x) - x * std::cos (x));
                     },
                     0.5,
                     M_PI);
  const double omega_exact = x * steel.p_wave_speed () / b;

  std::vector<ParticleDescription<dim>> particles (1);
  particles[0].radius            = b;
  particles[0].global_refinement = refinement;
  typename ExplicitSolid<dim>::Parameters parameters;
  parameters.degree = degree;
  ExplicitSolid<dim> solid (MPI_COMM_WORLD, parameters, particles, {steel});
  solid.setup ();
  solid.set_velocity (RadialMode<dim> (x / b, b, 1.0));
  const double dt = solid.compute_time_step ().step ();

  // Kinetic energy ~ cos^2(omega t): its minima are pi / omega apart.
  const unsigned int n_steps = std::max (
      drift_steps, static_cast<unsigned int> (6.5 * M_PI / omega_exact / dt));
  std::vector<double> ke (1, solid.particle_states ()[0].kinetic_energy),
      minima;
  const double e0        = ke[0];
  double       max_drift = 0;
  for (unsigned int n = 1; n <= n_steps; ++n)
  {
    solid.step (dt);
    const auto s = solid.particle_states ()[0];
    ke.push_back (s.kinetic_energy);
    max_drift = std::max (
        max_drift, std::abs (s.kinetic_energy + s.internal_energy - e0) / e0);
    if (n >= 2 && ke[n - 1] < ke[n - 2] && ke[n - 1] <= ke[n])
    {
      // Parabola through the three samples around the minimum.
      const double a = ke[n - 2], c = ke[n - 1], d = ke[n];
      minima.push_back ((n - 1 + 0.5 * (a - d) / (a - 2 * c + d)) * dt);
    }
  }
  const std::string tag =
      std::to_string (dim) + "D Q" + std::to_string (degree) + ": ";
  AssertThrow (minima.size () >= 3,
               ExcMessage ("too few oscillations recorded"));
  const double spacing =
      (minima.back () - minima.front ()) / (minima.size () - 1);
  const double omega_measured = M_PI / spacing;
  std::cout << tag << "x = " << x << ", " << solid.n_cells ()
            << " cells, dt = " << dt << std::endl;
  ricochet_test::check_close (tag + "radial-mode frequency / analytic",
                              omega_measured / omega_exact,
                              1.,
                              0.02);
  if (drift_steps > 0)
    ricochet_test::check_below (tag + "max relative energy drift over " +
                                    std::to_string (n_steps) + " steps",
                                max_drift,
                                1e-3);
}

int
main (int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi (argc, argv, 1);
  vibrate<2> (2, 3, 0);
  vibrate<2> (1, 4, 10000);
  vibrate<3> (2, 2, 0);
  return ricochet_test::result ();
}
