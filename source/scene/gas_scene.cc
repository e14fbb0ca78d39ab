#include <ricochet/base/exceptions.h>
#include <ricochet/base/progress.h>
#include <ricochet/postprocess/output_writers.h>
#include <ricochet/scene/gas_scene.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace ricochet
{
using namespace dealii;

template <int dim>
GasScene<dim>::GasScene (MPI_Comm comm, ParameterHandler &prm)
    : comm (comm),
      pcout (std::cout, Utilities::MPI::this_mpi_process (comm) == 0)
{
  simulation.parse_parameters (prm);
  gas_parameters.parse_parameters (prm);
  AssertThrow (!gas_parameters.holes_from_particles,
               ExcBadParameter ("Gas",
                                "Hole centers",
                                "particles",
                                "hole centres (points separated by ';'): "
                                "'particles' needs particles (a coupled "
                                "study)"));
}

template <int dim>
void
GasScene<dim>::run ()
{
  const auto wall_start = std::chrono::steady_clock::now ();
  const bool root       = Utilities::MPI::this_mpi_process (comm) == 0;
  gas = std::make_unique<CompressibleFV<dim>> (comm, gas_parameters);
  gas->setup ();
  // Only after the mesh is built: an input error found there leaves no
  // output behind.
  if (root)
    std::filesystem::create_directories (simulation.output_directory);
  MPI_Barrier (comm);
  pcout << "Ricochet gas: " << dim << "D, " << gas->n_cells () << " cells, "
        << Utilities::MPI::n_mpi_processes (comm) << " MPI rank(s), order "
        << gas_parameters.order << ", " << gas_parameters.runge_kutta
        << "-stage SSP Runge-Kutta, CFL " << gas_parameters.cfl << ", "
        << (gas_parameters.viscosity > 0
                ? std::string ("Navier-Stokes (") +
                      (gas_parameters.viscosity_law ==
                               fv::ViscosityLaw::sutherland
                           ? "Sutherland, "
                           : "constant ") +
                      "viscosity " + std::to_string (gas_parameters.viscosity) +
                      " Pa s, Prandtl " +
                      std::to_string (gas_parameters.prandtl) + ")"
                : std::string ("Euler (inviscid)"))
        << std::endl;

  const char              *axes[3] = {"x", "y", "z"};
  std::vector<std::string> columns{"step", "time", "dt", "mass"};
  for (unsigned int d = 0; d < dim; ++d)
    columns.push_back (std::string ("momentum_") + axes[d]);
  columns.push_back ("energy");
  // Energy the gas gave away through its boundaries (work on moving walls,
  // enthalpy through open ends): energy + boundary_work stays constant.
  columns.push_back ("boundary_work");
  // Gap closure: the area of the closed cells' walls.
  columns.push_back ("closed_area");
  columns.push_back ("fallback_faces");
  // Gas loads on the reported boundaries and on every hole of a channel
  // with holes (at the start of the step): force, then moment.
  auto load_columns = [&] (const std::string &name)
  {
    for (unsigned int d = 0; d < dim; ++d)
      columns.push_back ("force_" + name + "_" + axes[d]);
    if (dim == 2)
      columns.push_back ("moment_" + name);
    else
      for (unsigned int d = 0; d < dim; ++d)
        columns.push_back ("moment_" + name + "_" + axes[d]);
  };
  const auto &names = CompressibleFV<dim>::boundary_names ();
  for (const auto slot : gas_parameters.force_slots)
    load_columns (names[slot]);
  const unsigned int n_holes = gas->n_holes ();
  for (unsigned int h = 0; h < n_holes; ++h)
    load_columns ("hole" + std::to_string (h + 1));
  TimeSeriesWriter series (
      simulation.output_directory + "/timeseries.csv", columns, root);
  const auto initial         = gas->conserved_totals ();
  double     max_mass_change = 0, max_energy_change = 0;
  double     max_energy_balance_error = 0, max_closed_area = 0;
  // Moving mesh: cell volumes (advanced by the swept volumes) against the
  // exact volumes of the moved vertices, largest relative difference.
  double max_volume_error = 0;
  auto   write_row        = [&] (const double dt)
  {
    const auto          totals = gas->conserved_totals ();
    std::vector<double> row{double (gas->n_steps ()), gas->time (), dt};
    for (const auto t : totals)
      row.push_back (t);
    const double work = gas->boundary_work ();
    row.push_back (work);
    const double closed = gas->closed_area ();
    max_closed_area     = std::max (max_closed_area, closed);
    row.push_back (closed);
    row.push_back (double (gas->n_fallbacks ()));
    for (const auto slot : gas_parameters.force_slots)
      for (const double v : gas->boundary_load (slot))
        row.push_back (v);
    for (unsigned int h = 0; h < n_holes; ++h)
      for (const double v : gas->hole_load (h))
        row.push_back (v);
    series.write_row (row);
    max_volume_error  = std::max (max_volume_error, gas->volume_error ());
    max_mass_change   = std::max (max_mass_change,
                                std::abs (totals[0] - initial[0]) / initial[0]);
    max_energy_change = std::max (
        max_energy_change,
        std::abs (totals[dim + 1] - initial[dim + 1]) / initial[dim + 1]);
    max_energy_balance_error =
        std::max (max_energy_balance_error,
                  std::abs (totals[dim + 1] + work - initial[dim + 1]) /
                      initial[dim + 1]);
  };
  std::vector<std::pair<double, std::string>> pvd;
  unsigned int                                field_index  = 0;
  auto                                        write_fields = [&] ()
  {
    const std::string pvtu = gas->write_fields (simulation.output_directory,
                                                field_index++,
                                                simulation.write_vtu,
                                                simulation.write_hdf5);
    if (!simulation.write_vtu)
      return;
    pvd.emplace_back (gas->time (), pvtu);
    if (root)
    {
      std::ofstream out (simulation.output_directory + "/gas.pvd");
      DataOutBase::write_pvd_record (out, pvd);
    }
  };

  write_row (0);
  if (simulation.field_output_interval > 0)
    write_fields ();
  std::ostream     no_output (nullptr);
  ProgressReporter progress (root ? std::cout : no_output,
                             simulation.progress_interval);
  double min_dt = std::numeric_limits<double>::max ();
  while (gas->time () < simulation.end_time * (1 - 1e-12))
  {
    double dt = 0;
    try
    {
      dt = gas->advance (simulation.end_time - gas->time ());
    }
    catch (const ExcSolverFailure &failure)
    {
      // The last good state (the gas keeps it when a step fails) for
      // ParaView and the failure's description beside it.
      gas->write_cells_csv (simulation.output_directory + "/cells.csv");
      write_fields ();
      if (root)
        std::ofstream (simulation.output_directory + "/failure.txt")
            << failure.what ();
      throw;
    }
    min_dt          = std::min (min_dt, dt);
    const bool last = gas->time () >= simulation.end_time * (1 - 1e-12);
    if (gas->n_steps () % simulation.time_series_interval == 0 || last)
      write_row (dt);
    if (simulation.field_output_interval > 0 &&
        (gas->n_steps () % simulation.field_output_interval == 0 || last))
      write_fields ();
    progress.update (gas->n_steps (), gas->time (), dt, simulation.end_time);
  }
  gas->write_cells_csv (simulation.output_directory + "/cells.csv");

  const double wall = std::chrono::duration<double> (
                          std::chrono::steady_clock::now () - wall_start)
                          .count ();
  const auto totals = gas->conserved_totals ();
  Summary    summary;
  summary.add ("dimension", double (dim));
  summary.add ("n_cells", double (gas->n_cells ()));
  summary.add ("n_mpi_ranks", double (Utilities::MPI::n_mpi_processes (comm)));
  summary.add ("end_time", gas->time ());
  summary.add ("n_steps", double (gas->n_steps ()));
  summary.add ("min_time_step", min_dt);
  summary.add ("wall_time", wall);
  summary.add ("initial_mass", initial[0]);
  summary.add ("final_mass", totals[0]);
  for (unsigned int d = 0; d < dim; ++d)
  {
    summary.add (std::string ("initial_momentum_") + axes[d], initial[1 + d]);
    summary.add (std::string ("final_momentum_") + axes[d], totals[1 + d]);
  }
  summary.add ("initial_energy", initial[dim + 1]);
  summary.add ("final_energy", totals[dim + 1]);
  summary.add ("max_relative_mass_change", max_mass_change);
  summary.add ("max_relative_energy_change", max_energy_change);
  summary.add ("max_relative_energy_balance_error", max_energy_balance_error);
  summary.add ("boundary_work", gas->boundary_work ());
  summary.add ("max_mesh_volume_error", max_volume_error);
  summary.add ("moving_cell_fraction", gas->moving_cell_fraction ());
  {
    const auto cost = gas->mesh_motion_solver_cost ();
    summary.add ("mesh_motion_solves", cost[0]);
    summary.add ("mesh_motion_cg_iterations", cost[1]);
    summary.add ("mesh_motion_solve_seconds", cost[2]);
  }
  summary.add ("max_closed_area", max_closed_area);
  summary.add ("min_scaled_jacobian", gas->mesh_quality ().first);
  summary.add ("max_aspect_ratio", gas->mesh_quality ().second);
  summary.add ("fallback_faces", double (gas->n_fallbacks ()));
  for (const auto slot : gas_parameters.force_slots)
  {
    const auto load = gas->boundary_load (slot);
    for (unsigned int d = 0; d < dim; ++d)
      summary.add ("final_force_" + names[slot] + "_" + axes[d], load[d]);
  }
  for (unsigned int h = 0; h < n_holes; ++h)
  {
    const auto load = gas->hole_load (h);
    for (unsigned int d = 0; d < dim; ++d)
      summary.add ("final_force_hole" + std::to_string (h + 1) + "_" + axes[d],
                   load[d]);
  }
  const double ns = gas->ns_per_cell_stage ();
  summary.add ("ns_per_cell_stage", ns);
  if (root)
    summary.write (simulation.output_directory + "/summary.json");
  pcout << "Done: " << gas->n_steps () << " steps in " << wall
        << " s wall time (" << ns
        << " ns per cell and Runge-Kutta stage); the second-order "
           "reconstruction fell back to "
           "first order at "
        << gas->n_fallbacks () << " face evaluations (positivity)\n"
        << "  relative change of total mass " << max_mass_change
        << ", of total energy " << max_energy_change << "\n"
        << "  results in " << simulation.output_directory << "/" << std::endl;
}

template class GasScene<2>;
template class GasScene<3>;
} // namespace ricochet
