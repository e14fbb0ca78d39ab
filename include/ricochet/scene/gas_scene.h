#ifndef ricochet_scene_gas_scene_h
#define ricochet_scene_gas_scene_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>

#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/scene/input.h>

#include <memory>

namespace ricochet
{
/**
 * A gas-only study (Gas/Model = compressible finite volume, no particles):
 * the verification cases of the finite-volume solver. Reads the parameter
 * file in the constructor; run() integrates to the end time and writes
 * timeseries.csv (conserved totals, time step, positivity fallbacks),
 * summary.json, cells.csv (every cell's centroid, rho, u, p at the end) and
 * VTU fields.
 */
template <int dim> class GasScene
{
public:
  GasScene (MPI_Comm comm, dealii::ParameterHandler &prm);

  void
  run ();

private:
  MPI_Comm                                 comm;
  dealii::ConditionalOStream               pcout;
  SimulationParameters                     simulation;
  typename CompressibleFV<dim>::Parameters gas_parameters;
  std::unique_ptr<CompressibleFV<dim>>     gas;
};
} // namespace ricochet

#endif
