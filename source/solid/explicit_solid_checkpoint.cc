#include <ricochet/base/checkpoint_archive.h>
#include <ricochet/solid/explicit_solid.h>
#include <ricochet/solid/mixed_fidelity.h>
#include <ricochet/solid/step_control.h>

namespace ricochet
{
// The solid's state between two steps (issue 35 item 1): what setup()
// derives from the mesh and the input (masses, reference geometry, kernel
// tables) is rebuilt by the restarted run; everything a step changes is
// here.
template <int dim>
void
ExplicitSolid<dim>::checkpoint (CheckpointArchive &archive)
{
  archive.expect ("solid/cells", triangulation.n_global_active_cells ());
  archive.io ("solid/u", u);
  archive.io ("solid/v", v);
  archive.io ("solid/force", force);
  archive.io ("solid/external_force", external_force);
  archive.io ("solid/penalty_stiffness", penalty_stiffness);
  archive.io ("solid/stress", stress);
  archive.io ("solid/plastic_strain", plastic_strain);
  archive.io ("solid/flow_stress", flow_stress);
  archive.io ("solid/plastic_work", plastic_work);
  archive.io ("solid/thermal_softening", thermal_softening);
  archive.io ("solid/min_det_per_lane", min_det_per_lane);
  archive.io ("solid/point_det", point_det);
  archive.io ("solid/record_point_det", record_point_det);
  archive.io ("solid/internal_energy", internal_energy_local);
  archive.io ("solid/damping_work", damping_work_local);
  archive.io ("solid/external_work", external_work_local);
  archive.io ("solid/time", current_time);
  archive.io ("solid/steps", step_count);
  archive.io ("solid/omega_per_wave_rate", omega_per_wave_rate);
  archive.io ("solid/omega_penalty_square", omega_penalty_square);
  archive.io ("solid/bodies", bodies);
  archive.io ("solid/any_rigid", any_rigid);
  archive.io ("solid/discarded_energy", discarded_energy);
  archive.io ("solid/batch_active", elements.batch_active);
  // Laid out like u from the first freeze on.
  bool frozen_once = shape_at_freeze.size () > 0;
  archive.io ("solid/frozen_once", frozen_once);
  if (frozen_once)
  {
    if (shape_at_freeze.size () == 0)
      shape_at_freeze.reinit (u);
    archive.io ("solid/shape_at_freeze", shape_at_freeze);
  }
}

template <int dim>
void
SolidStepControl<dim>::checkpoint (CheckpointArchive &archive)
{
  archive.io ("step_control/current", current);
  archive.io ("step_control/smallest", smallest);
  archive.io ("step_control/reported", reported);
  archive.io ("step_control/next_update", next_update);
}

template <int dim>
void
EnergyCreationMonitor<dim>::checkpoint (CheckpointArchive &archive)
{
  archive.io ("energy_monitor/max_created", max_created);
  archive.io ("energy_monitor/instability", instability);
}

template <int dim>
void
MixedFidelity<dim>::checkpoint (CheckpointArchive &archive)
{
  archive.io ("fidelity/need", need);
  archive.io ("fidelity/near", near);
  archive.io ("fidelity/cause", cause);
  archive.io ("fidelity/spheres", spheres);
  archive.io ("fidelity/mass", mass);
  archive.io ("fidelity/largest_energy", largest_energy);
  archive.io ("fidelity/last_gap", last_gap);
  archive.io ("fidelity/last_time", last_time);
  archive.io ("fidelity/steps_since_check", steps_since_check);
  archive.io ("fidelity/to_deformable", to_deformable);
  archive.io ("fidelity/to_rigid", to_rigid);
  archive.io ("fidelity/deformable_steps", deformable_steps);
  archive.io ("fidelity/particle_steps", particle_steps);
}

template void
ExplicitSolid<2>::checkpoint (CheckpointArchive &);
template void
ExplicitSolid<3>::checkpoint (CheckpointArchive &);
template void
SolidStepControl<2>::checkpoint (CheckpointArchive &);
template void
SolidStepControl<3>::checkpoint (CheckpointArchive &);
template void
EnergyCreationMonitor<2>::checkpoint (CheckpointArchive &);
template void
EnergyCreationMonitor<3>::checkpoint (CheckpointArchive &);
template void
MixedFidelity<2>::checkpoint (CheckpointArchive &);
template void
MixedFidelity<3>::checkpoint (CheckpointArchive &);
} // namespace ricochet
