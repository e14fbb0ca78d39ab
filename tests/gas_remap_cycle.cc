// The conservative remap of the rezone (issue 34 item 6), on its own: a
// smooth gas state in a closed box (parameter_files/gas-closed-box.prm with
// smooth initial fields, the interior vertices free to move) is remapped
// onto a mesh whose interior vertices are displaced by a smooth map of
// amplitude 0.019 that vanishes on the walls (0.3 cells at 16 per side, 1.2
// at 64), then back onto the
// original mesh
// (CompressibleFV::remap_to). Checked: the mass, momentum, energy and (2D,
// k-epsilon) turbulent kinetic energy totals after each remap equal the
// initial ones to 1e-13; every cell's volume equals that of its new shape
// to 1e-13; the L1 errors of the density after the remap there (against
// the density at the new centroids) and after the round trip (against the
// state before it) fall with the mesh size at order >= 1.8 (2D, 16-32-64
// cells per side; a first-order remap gives order 1); the 3D round trip
// (12^3 cells) conserves likewise.
#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/scene/input.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <array>
#include <fstream>
#include <sstream>

#include "test_tools.h"

using namespace dealii;
using namespace ricochet;

namespace
{
template <int dim>
std::array<double, 2>
round_trip (const std::string &study,
            const unsigned int n,
            const bool         turbulent)
{
  // The study as a 2D or 3D box of n cells per side.
  std::ifstream     in (study);
  std::stringstream text;
  text << in.rdbuf ();
  std::string prm_text = text.str ();
  auto        replace  = [&] (const std::string &a, const std::string &b)
  {
    const auto at = prm_text.find (a);
    AssertThrow (at != std::string::npos, ExcMessage ("no '" + a + "'"));
    prm_text.replace (at, a.size (), b);
  };
  if (dim == 3)
  {
    replace ("set Dimension = 2", "set Dimension = 3");
    replace ("set Lower corner = -0.5, -0.5",
             "set Lower corner = -0.5, -0.5, -0.5");
    replace ("set Upper corner = 0.5, 0.5", "set Upper corner = 0.5, 0.5, 0.5");
  }
  const std::string file = "remap_cycle_" + std::to_string (dim) + "d.prm";
  std::ofstream (file) << prm_text;

  ParameterHandler prm;
  declare_parameters (prm, read_input_layout (file));
  parse_input_file (prm, file);
  prm.enter_subsection ("Gas");
  const std::string s = std::to_string (n);
  prm.set ("Subdivisions", dim == 2 ? s + ", " + s : s + ", " + s + ", " + s);
  prm.set ("Initial density",
           "1 + 0.3 * sin(2 * pi * x + 0.5) * cos(2 * pi * y)");
  prm.set ("Initial velocity",
           dim == 2
               ? "0.3 * sin(pi * y); 0.2 * cos(pi * x)"
               : "0.3 * sin(pi * y); 0.2 * cos(pi * x); 0.1 * sin(pi * z)");
  prm.set ("Initial pressure", "1 + 0.2 * cos(2 * pi * x + 1)");
  if (turbulent)
  {
    prm.set ("Viscosity", "1e-3");
    prm.enter_subsection ("Turbulence");
    prm.set ("Model", "k-epsilon");
    prm.leave_subsection ();
  }
  // A motion that frees the interior vertices (it never runs: no step).
  prm.enter_subsection ("Mesh motion");
  prm.set ("Type", "random");
  prm.leave_subsection ();
  prm.leave_subsection ();
  typename CompressibleFV<dim>::Parameters parameters;
  parameters.parse_parameters (prm);
  CompressibleFV<dim> gas (MPI_COMM_WORLD, parameters);
  gas.setup ();

  const std::vector<double> X      = gas.reference_positions ();
  const auto                before = gas.conserved_totals ();
  const double              k0     = gas.turbulent_kinetic_energy ();
  const std::vector<double> U0     = gas.conserved_state ();
  // Interior vertices by up to 0.3 h of the coarsest mesh (n = 16; the
  // boundary's stay): the same smooth map on every mesh, over several
  // cells of the finest, so that a first-order remap's diffusion shows
  // (O(h) at a fixed displacement).
  const double        a = 0.3 / 16, pi = numbers::PI;
  std::vector<double> target = X;
  for (std::size_t v = 0; v < X.size () / dim; ++v)
  {
    const double *x        = &X[v * dim];
    bool          boundary = false;
    for (unsigned int d = 0; d < dim; ++d)
      boundary = boundary || std::abs (std::abs (x[d]) - 0.5) < 1e-12;
    if (boundary)
      continue;
    // Zero on the boundary (cos(pi x) cos(pi y) (cos(pi z))).
    double bump = 1;
    for (unsigned int d = 0; d < dim; ++d)
      bump *= std::cos (pi * x[d]);
    target[v * dim] += a * bump * std::sin (2 * pi * x[1] + 0.3);
    target[v * dim + 1] += a * bump * std::cos (2 * pi * x[0]);
    if (dim == 3)
      target[v * dim + 2] += a * bump * std::sin (2 * pi * (x[0] + x[1]));
  }
  const char *names[] = {"mass", "momentum x", "momentum y", "momentum z"};
  auto        check   = [&] (const std::string &when)
  {
    const auto after = gas.conserved_totals ();
    for (unsigned int c = 0; c < dim + 2; ++c)
    {
      // Momentum against the mass times the sound speed's order (1).
      const double scale =
          std::max (std::abs (before[c]), std::abs (before[0]));
      ricochet_test::check_below (std::to_string (dim) + "D, n = " + s + ", " +
                                      (c <= dim ? names[c] : "energy") +
                                      " after the remap " + when +
                                      " (relative change)",
                                  std::abs (after[c] - before[c]) / scale,
                                  1e-13);
    }
    if (turbulent)
      ricochet_test::check_below (
          std::to_string (dim) + "D, n = " + s +
              ", turbulent kinetic energy after the "
              "remap " +
              when + " (relative change)",
          std::abs (gas.turbulent_kinetic_energy () - k0) / k0,
          1e-13);
    ricochet_test::check_below (std::to_string (dim) + "D, n = " + s +
                                    ", cell volumes vs their shapes " + when,
                                gas.volume_error (),
                                1e-13);
  };
  gas.remap_to (target);
  check ("there");
  // The L1 density error of the remap there, against the density at the
  // new cells' centroids (which differs from their averages by O(h^2)): a
  // first-order remap's error is O(displacement) = O(h).
  double there = 0, volume_sum = 0;
  {
    const auto &U = gas.conserved_state ();
    const auto &V = gas.cell_volumes ();
    const auto &c = gas.cell_centroids ();
    for (std::size_t i = 0; i < V.size (); ++i)
    {
      const double rho = 1 + 0.3 * std::sin (2 * pi * c[i * dim] + 0.5) *
                                 std::cos (2 * pi * c[i * dim + 1]);
      there += std::abs (U[i * (dim + 2)] - rho) * V[i];
      volume_sum += V[i];
    }
    there = Utilities::MPI::sum (there, MPI_COMM_WORLD) /
            Utilities::MPI::sum (volume_sum, MPI_COMM_WORLD);
  }
  gas.remap_to (X);
  check ("back");
  // L1 density error of the round trip.
  const auto  &U      = gas.conserved_state ();
  const auto  &volume = gas.cell_volumes ();
  double       error = 0, total = 0;
  const double nc = dim + 2;
  for (std::size_t i = 0; i < volume.size (); ++i)
  {
    error += std::abs (U[i * nc] - U0[i * nc]) * volume[i];
    total += volume[i];
  }
  return {{there,
           Utilities::MPI::sum (error, MPI_COMM_WORLD) /
               Utilities::MPI::sum (total, MPI_COMM_WORLD)}};
}
} // namespace

int
main (int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi (argc, argv, 1);
  AssertThrow (argc == 2, ExcMessage ("usage: test_gas_remap_cycle STUDY.prm"));
  // The L1 density errors of the remap there and of the round trip.
  std::vector<std::array<double, 2>> errors;
  for (const unsigned int n : {16u, 32u, 64u})
  {
    errors.push_back (round_trip<2> (argv[1], n, n == 32));
    std::cout << "2D, n = " << n << ": L1 density error of the remap there "
              << errors.back ()[0] << ", of the round trip "
              << errors.back ()[1] << std::endl;
  }
  const char *what[] = {"remap there", "round trip"};
  for (unsigned int k = 1; k < errors.size (); ++k)
    for (unsigned int e = 0; e < 2; ++e)
      ricochet_test::check_below (
          std::string ("minus the order of the L1 error of the ") + what[e] +
              ", n = " + std::to_string (8u << k) + " to " +
              std::to_string (16u << k),
          -std::log2 (errors[k - 1][e] / errors[k][e]),
          -1.8);
  const auto e3 = round_trip<3> (argv[1], 12, false);
  std::cout << "3D, n = 12: L1 density error of the remap there " << e3[0]
            << ", of the round trip " << e3[1] << std::endl;
  return ricochet_test::result ();
}
