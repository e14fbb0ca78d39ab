// The moving-mesh interface the coupling uses (issue 14):
// CompressibleFV::set_position_source, set_stage_hook, stable_step and the
// step-averaged loads. A cylinder in a closed box (the plate-with-hole study
// parameter_files/gas-oscillating-cylinder.prm) whose whole mesh translates
// by d(t) = (2 mm, 1 mm) sin(2 pi 2000 t), given once as the study's mesh
// motion (Type = function) and once by an external position source that
// computes the same positions in C++: the two runs agree to 1e-12 (mass,
// momentum, energy, the hole's step-averaged force); the stage hook is
// called once per stage at the SSP-RK3 stage times t, t + dt, t + dt/2;
// advance(stable_step()) takes exactly that step; the step-averaged force
// is sum_k b_k F_k (1/6, 1/6, 2/3) of the stage forces the hook recorded,
// and the per-face step forces of the hole sum to it.
#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/scene/input.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include "test_tools.h"

using namespace dealii;
using namespace ricochet;

namespace
{
constexpr unsigned int n_steps = 40;
const char *motion = "0.002 * sin(2 * pi * 2000 * t); 0.001 * sin(2 * pi * "
                     "2000 * t)";

struct Run
{
  std::array<double, 4> totals;
  std::vector<double>   force;
};

Run
run (const std::string &prm_file, const bool external)
{
  ParameterHandler prm;
  const auto       layout = read_input_layout (prm_file);
  declare_parameters (prm, layout);
  parse_input_file (prm, prm_file);
  prm.enter_subsection ("Gas");
  prm.enter_subsection ("Mesh motion");
  prm.set ("Type", external ? "none" : "function");
  prm.set ("Displacement", motion);
  prm.leave_subsection ();
  prm.leave_subsection ();
  CompressibleFV<2>::Parameters parameters;
  parameters.parse_parameters (prm);
  CompressibleFV<2> gas (MPI_COMM_WORLD, parameters);
  if (external)
    gas.set_position_source (
        [&gas] (const double t, std::vector<double> &x)
        {
          const auto  &X = gas.reference_positions ();
          const double s = std::sin (2 * numbers::PI * 2000 * t);
          for (std::size_t v = 0; v < X.size () / 2; ++v)
          {
            x[2 * v]     = X[2 * v] + 0.002 * s;
            x[2 * v + 1] = X[2 * v + 1] + 0.001 * s;
          }
        });
  std::vector<std::pair<unsigned int, double>> stages;
  std::vector<std::vector<double>>             stage_force;
  gas.set_stage_hook (
      [&] (const unsigned int stage, const double time)
      {
        stages.emplace_back (stage, time);
        stage_force.push_back (gas.hole_load (0));
      });
  gas.setup ();
  double worst_time = 0, worst_step = 0, worst_average = 0;
  for (unsigned int n = 0; n < n_steps; ++n)
  {
    stages.clear ();
    stage_force.clear ();
    const double t0     = gas.time ();
    const double wanted = gas.stable_step ();
    const double dt     = gas.advance (wanted);
    worst_step          = std::max (worst_step, std::abs (dt - wanted) / dt);
    const double tau[]  = {0, 1, 0.5};
    if (stages.size () != 3)
    {
      std::cout << "FAIL: the stage hook ran " << stages.size ()
                << " times in a step, not 3" << std::endl;
      ++ricochet_test::failures;
      break;
    }
    for (unsigned int k = 0; k < 3; ++k)
      worst_time =
          std::max (worst_time,
                    std::abs (stages[k].second - (t0 + tau[k] * dt)) / dt +
                        (stages[k].first != k));
    const auto average =
        gas.hole_load (0, CompressibleFV<2>::Load::step_average);
    const double b[] = {1. / 6, 1. / 6, 2. / 3};
    for (unsigned int d = 0; d < 2; ++d)
    {
      double sum = 0;
      for (unsigned int k = 0; k < 3; ++k)
        sum += b[k] * stage_force[k][d];
      worst_average =
          std::max (worst_average,
                    std::abs (sum - average[d]) /
                        std::max (1e-30,
                                  std::abs (stage_force[0][0]) +
                                      std::abs (stage_force[0][1])));
    }
  }
  ricochet_test::check_below (
      std::string ("stage hook times vs t + tau_k dt (relative to dt, ") +
          (external ? "source" : "prm") + ")",
      worst_time,
      1e-12);
  ricochet_test::check_below (
      "advance(stable_step()) takes that step", worst_step, 1e-15);
  ricochet_test::check_below (
      "step-averaged force = sum b_k F_k of the hook's stage forces",
      worst_average,
      1e-13);
  // The per-face step forces of the hole (slot hole) sum to its step load.
  {
    const auto faces  = gas.boundary_faces ();
    double     sum[2] = {0, 0};
    for (unsigned int f = 0; f < faces.n_faces (); ++f)
      if (faces.slot (f) == BoundarySlot::hole)
        for (unsigned int d = 0; d < 2; ++d)
          sum[d] += faces.step_force (f)[d];
    const auto average =
        gas.hole_load (0, CompressibleFV<2>::Load::step_average);
    ricochet_test::check_below (
        "per-face step forces of the hole sum to its step-averaged load "
        "(relative)",
        std::hypot (sum[0] - average[0], sum[1] - average[1]) /
            std::hypot (average[0], average[1]),
        1e-13);
  }
  Run result;
  result.totals = gas.conserved_totals ();
  result.force  = gas.hole_load (0, CompressibleFV<2>::Load::step_average);
  return result;
}
} // namespace

int
main (int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi (argc, argv, 1);
  AssertThrow (argc == 2,
               ExcMessage ("usage: test_gas_position_source STUDY.prm"));
  const Run   from_prm = run (argv[1], false);
  const Run   external = run (argv[1], true);
  const char *names[]  = {"mass", "momentum x", "momentum y", "energy"};
  for (unsigned int c = 0; c < 4; ++c)
  {
    const double scale = std::max (std::abs (from_prm.totals[c]),
                                   std::abs (from_prm.totals[0]) * 347.);
    ricochet_test::check_below (
        std::string ("position source vs prm motion: ") + names[c] +
            " (relative)",
        std::abs (external.totals[c] - from_prm.totals[c]) / scale,
        1e-12);
  }
  const double f = std::hypot (from_prm.force[0], from_prm.force[1]);
  ricochet_test::check_below ("the translating box loads the hole (> 1 N)",
                              1. / std::max (f, 1e-30),
                              1.);
  ricochet_test::check_below (
      "position source vs prm motion: step-averaged hole force (relative)",
      std::hypot (external.force[0] - from_prm.force[0],
                  external.force[1] - from_prm.force[1]) /
          f,
      1e-12);
  return ricochet_test::result ();
}
