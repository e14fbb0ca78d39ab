#include <ricochet/base/checkpoint_archive.h>
#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/fluid/laplacian_mesh_motion.h>

namespace ricochet
{
namespace
{
// What a moving mesh changes of the kernel's mesh (positions, the
// geometry that follows the GCL, closed cells) and the per-face data of
// the last step; the connectivity is rebuilt from the input.
void
checkpoint_mesh (CheckpointArchive &archive, fv::Mesh &mesh)
{
  archive.expect ("gas_mesh/owned_cells", mesh.n_owned);
  archive.io ("gas_mesh/volume", mesh.volume);
  archive.io ("gas_mesh/centroid", mesh.centroid);
  archive.io ("gas_mesh/meridian_area", mesh.meridian_area);
  archive.io ("gas_mesh/normal", mesh.normal);
  archive.io ("gas_mesh/area", mesh.area);
  archive.io ("gas_mesh/face_centroid", mesh.face_centroid);
  archive.io ("gas_mesh/boundary_normal", mesh.boundary_normal);
  archive.io ("gas_mesh/boundary_area", mesh.boundary_area);
  archive.io ("gas_mesh/boundary_face_centroid", mesh.boundary_face_centroid);
  archive.io ("gas_mesh/conditions", mesh.conditions);
  archive.io ("gas_mesh/boundary_voidage", mesh.boundary_voidage);
  archive.io ("gas_mesh/boundary_traction", mesh.boundary_traction);
  archive.io ("gas_mesh/boundary_energy_flux", mesh.boundary_energy_flux);
  archive.io ("gas_mesh/boundary_heat_flux", mesh.boundary_heat_flux);
  archive.io ("gas_mesh/boundary_wall_temperature",
              mesh.boundary_wall_temperature);
  archive.io ("gas_mesh/lsq_inverse", mesh.lsq_inverse);
  archive.io ("gas_mesh/venkatakrishnan_threshold",
              mesh.venkatakrishnan_threshold);
  archive.io ("gas_mesh/rate", mesh.rate);
  archive.io ("gas_mesh/per_wave_cell", mesh.per_wave_cell);
  archive.io ("gas_mesh/face_mass_flux", mesh.face_mass_flux);
  archive.io ("gas_mesh/boundary_mass_flux", mesh.boundary_mass_flux);
  archive.io ("gas_mesh/wall_y_star", mesh.wall_y_star);
  archive.io ("gas_mesh/vertex_position", mesh.vertex_position);
  archive.io ("gas_mesh/face_speed", mesh.face_speed);
  archive.io ("gas_mesh/boundary_speed", mesh.boundary_speed);
  archive.io ("gas_mesh/boundary_wall_velocity", mesh.boundary_wall_velocity);
  archive.io ("gas_mesh/face_swept", mesh.face_swept);
  archive.io ("gas_mesh/boundary_swept", mesh.boundary_swept);
  archive.io ("gas_mesh/cell_swept", mesh.cell_swept);
  archive.io ("gas_mesh/moving_vertex", mesh.moving_vertex);
  archive.io ("gas_mesh/moving_cell", mesh.moving_cell);
  archive.io ("gas_mesh/moving_face", mesh.moving_face);
  archive.io ("gas_mesh/moving_boundary_face", mesh.moving_boundary_face);
  archive.io ("gas_mesh/moving_lsq_cell", mesh.moving_lsq_cell);
  archive.io ("gas_mesh/closed", mesh.closed);
  archive.io ("gas_mesh/closed_face", mesh.closed_face);
  archive.io ("gas_mesh/closed_face_energy_flux", mesh.closed_face_energy_flux);
  archive.io ("gas_mesh/closed_face_area", mesh.closed_face_area);
}
} // namespace

template <int dim>
void
LaplacianMeshMotion<dim>::checkpoint (CheckpointArchive &archive)
{
  // The last solution is the next solve's initial guess.
  for (auto &component : displacement)
  {
    std::vector<double> local (component.begin (), component.end ());
    archive.io ("laplacian/displacement", local);
    AssertThrow (local.size () == component.locally_owned_size (),
                 ExcCheckpointMismatch ("laplacian/displacement: another "
                                        "gas mesh or partition"));
    std::copy (local.begin (), local.end (), component.begin ());
  }
  archive.io ("laplacian/n_solves", n_solves);
  archive.io ("laplacian/n_iterations", n_iterations);
}

template <int dim>
void
CompressibleFV<dim>::checkpoint (CheckpointArchive &archive)
{
  archive.expect ("gas/cells", triangulation.n_global_active_cells ());
  checkpoint_mesh (archive, mesh);
  archive.io ("gas/U", U);
  archive.io ("gas/U0", U0);
  archive.io ("gas/residual", residual);
  archive.io ("gas/W", W);
  archive.io ("gas/gradient", gradient);
  archive.io ("gas/limiter_factor", limiter_factor);
  archive.io ("gas/shock_flags", shock_flags);
  archive.io ("gas/wide_flags", wide_flags);
  archive.io ("gas/turbulence_state", turbulence_state);
  archive.io ("gas/step_face_flux", step_face_flux);
  archive.io ("gas/step_boundary_flux", step_boundary_flux);
  archive.io ("gas/turbulence_next", turbulence_next);
  archive.io ("gas/turbulence_work", turbulence_work);
  archive.io ("gas/mass_before", mass_before);
  archive.io ("gas/mass_after", mass_after);
  archive.io ("gas/step_force", step_force);
  archive.io ("gas/step_power", step_power);
  archive.io ("gas/boundary_work_done", boundary_work_done);
  archive.io ("gas/step_heat", step_heat);
  archive.io ("gas/boundary_heat_done", boundary_heat_done);
  archive.io ("gas/step_normal_stress", step_normal_stress);
  archive.io ("gas/step_tangential_force", step_tangential_force);
  archive.io ("gas/mass_outflow", mass_outflow);
  archive.io ("gas/momentum_outflow", momentum_outflow);
  archive.io ("gas/step_closed_power", step_closed_power);
  archive.io ("gas/closed_wall_work", closed_wall_work);
  archive.io ("gas/time", current_time);
  archive.io ("gas/steps", step_count);
  archive.io ("gas/fallbacks", fallback_count);
  archive.io ("gas/first_order_cells", first_order_cells);
  archive.io ("gas/first_order_flag", first_order_flag);
  archive.io ("gas/retry_allowed", retry_allowed);
  archive.io ("gas/retried_step", retried_step);
  archive.io ("gas/retried_steps", retried_steps);
  archive.io ("gas/retried_cells", retried_cells);
  archive.io ("gas/stages", stage_count);
  archive.io ("gas/old_position", old_position);
  archive.io ("gas/new_position", new_position);
  archive.io ("gas/volume0", volume0);
  archive.io ("gas/rate_estimate", rate_estimate);
  archive.io ("gas/worst_jacobian", worst_jacobian);
  archive.io ("gas/worst_aspect", worst_aspect);
  archive.io ("gas/source_closed_gap", source_closed_gap);
  archive.io ("gas/impulse", impulse);
  archive.io ("gas/impulse_pending", impulse_pending);
  archive.io ("gas/impulse_received", impulse_received);
  archive.io ("gas/base_volume", base_volume);
  archive.io ("gas/base_area", base_area);
  archive.io ("gas/base_boundary_area", base_boundary_area);
  if (cell_voidage.size () > 0)
    archive.io ("gas/cell_voidage", cell_voidage);
  archive.io ("gas/voidage_work", voidage_work_done);
  archive.io ("gas/rezone_offset", rezone_offset);
  archive.io ("gas/rezone_floor", rezone_floor);
  archive.io ("gas/rezone_statistics", rezone_stats);
  bool with_laplacian = laplacian != nullptr;
  archive.io ("gas/laplacian", with_laplacian);
  if (laplacian)
    laplacian->checkpoint (archive);
  archive.io ("gas/xdmf_entries", xdmf_entries);
}

template void
CompressibleFV<2>::checkpoint (CheckpointArchive &);
template void
CompressibleFV<3>::checkpoint (CheckpointArchive &);
template void
LaplacianMeshMotion<2>::checkpoint (CheckpointArchive &);
template void
LaplacianMeshMotion<3>::checkpoint (CheckpointArchive &);
} // namespace ricochet
