#ifndef ricochet_scene_gas_part_h
#define ricochet_scene_gas_part_h

#include <deal.II/base/parameter_handler.h>

#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/geometry/particle_description.h>
#include <ricochet/scene/input.h>
#include <ricochet/scene/scene_part.h>

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace ricochet
{
/**
 * The gas of a study: its input (subsection Gas, read and checked in the
 * constructor), the finite-volume solver and the gas's output: conserved
 * totals, boundary work, closed-cell area, positivity fallbacks and the
 * loads on the reported boundaries and the holes; summary entries of the
 * conservation and the mesh. With particles in the study (a coupled scene)
 * every column and summary key carries the prefix gas_ (gas_mass,
 * gas_n_steps, ...); alone it has none (mass, n_steps, force_hole1_x).
 */
template <int dim> class GasPart : public ScenePart
{
public:
  /// `particles`: the study's finite element particles (nullptr: none),
  /// which `Gas/Hole centers = particles` places the holes at;
  /// `with_particles`: the study has particles of another tier (rigid).
  GasPart (MPI_Comm                                     comm,
           dealii::ParameterHandler                    &prm,
           const SimulationParameters                  &simulation,
           const std::vector<ParticleDescription<dim>> *particles,
           bool                                         with_particles = false);

  const typename CompressibleFV<dim>::Parameters &
  parameters () const
  {
    return gas_parameters;
  }

  /// Builds the solver; setup() follows (after a coupling registered).
  void
  build () override;
  void
  setup () override;
  /// After setup(): the initial totals (the balances of the rows start
  /// from them; again after a hold, whose rows' statistics are then
  /// dropped); the opening line on `log` when the gas is alone (a coupled
  /// scene's is the coupling's).
  void
  start (std::ostream &log) override;

  /// Before a hold's rows (CouplingPart::hold): the totals its balances
  /// start from.
  void
  begin_hold ()
  {
    initial = model->conserved_totals ();
  }

  CompressibleFV<dim> &
  gas ()
  {
    return *model;
  }
  const CompressibleFV<dim> &
  gas () const
  {
    return *model;
  }

  /// Books the gas step `dt` just taken (smallest step, closed area) and
  /// warns once on `log` when the step collapses below 1e-2 of the first;
  /// `at_end`: the step was cut to reach the End time (no warning, and not
  /// the smallest step).
  void
  after_step (double dt, std::ostream &log, bool at_end = false);

  void
  add_row (TimeSeriesRow &row) override;
  void
  write_fields (const std::string &directory, unsigned int index) override;
  double
  field_values () const override;
  /// cells.csv: every cell's centroid, rho, u, p (the last good state: the
  /// gas keeps it when a step fails).
  void
  write_failure_state (const std::string &directory) override;
  void
  add_summary (Summary &summary) const override;
  void
  report (std::ostream &out) const override;
  std::string
  checkpoint_limitation () const override
  {
    return point_particles ? "rigid point particles in the gas have no "
                             "checkpoint yet"
                           : "";
  }
  void
  checkpoint (CheckpointArchive &archive) override;

  /// cells.csv at the end of a run.
  void
  write_cells (const std::string &directory) const;

private:
  MPI_Comm                                 comm;
  SimulationParameters                     simulation;
  std::string                              prefix;
  typename CompressibleFV<dim>::Parameters gas_parameters;
  std::unique_ptr<CompressibleFV<dim>>     model;
  std::array<double, dim + 2>              initial{};
  double                                   max_mass_change = 0;
  /// The mass balance at the last row (change and net inflow, relative to
  /// the initial mass) and its largest error over the rows.
  double last_mass_change = 0, last_mass_inflow = 0, max_mass_balance_error = 0;
  double max_energy_change = 0;
  double max_balance_error = 0;
  double max_closed_area   = 0;
  double max_volume_error  = 0;
  double min_dt            = std::numeric_limits<double>::max ();
  /// The first step, and whether the collapse warning was given.
  double                                      first_dt          = 0;
  bool                                        warned_small_step = false;
  std::vector<std::pair<double, std::string>> pvd;
  /// The gas of rigid point particles (no checkpoint yet).
  bool point_particles = false;
};
} // namespace ricochet

#endif
