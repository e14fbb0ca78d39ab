#include <ricochet/base/checkpoint_archive.h>
#include <ricochet/base/choice.h>
#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/coupling/particle_gas_coupling.h>
#include <ricochet/fluid/gas_mesh.h>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_accessor.h>
#include <deal.II/fe/fe.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace ricochet
{
using namespace dealii;

template <int dim>
ParticleGasCoupling<dim>::ParticleGasCoupling (
    MPI_Comm                                     comm,
    const Parameters                            &parameters,
    const std::vector<ParticleDescription<dim>> &particles,
    const std::vector<double>                   &densities,
    ExplicitSolid<dim>                          &solid,
    CompressibleFV<dim>                         &gas)
    : comm (comm), parameters (parameters), particles (particles),
      solid (solid), gas (gas), motion_map (1e-6, true),
      particle_density (densities), load_map (1e-6, true)
{
  for (const auto &particle : particles)
    particle_radii.push_back (particle.radius);
  // Only the vertices in a blend zone move (the rest of the gas mesh keeps
  // its metrics): the rule of the motion map (setup).
  gas.set_position_source (
      [this] (const double t, std::vector<double> &x) { gas_positions (t, x); },
      [this] (const Point<dim> &x)
      {
        for (unsigned int p = 0; p < this->particles.size (); ++p)
          if (blend_weight (x, p) >= 0)
            return true;
        return false;
      });
  if (parameters.minimum_gap > 0)
    gas.set_gap_source ([this] (const double *x) { return gap (x); },
                        parameters.closed_gap);
  solid.add_surface_load (std::make_shared<TractionFunction<dim>> (
      [this] (const double t, const VectorType &u, VectorType &f)
      { surface_load (t, u, f); }));
}

template <int dim>
double
ParticleGasCoupling<dim>::blend_weight (const Point<dim>  &x,
                                        const unsigned int p) const
{
  const double R  = particles[p].radius;
  const double r  = x.distance (particles[p].center);
  const double r1 = parameters.rigid_zone_ratio * R,
               r2 = parameters.blend_zone_ratio * R;
  if (r >= r2)
    return -1;
  return r <= r1 ? 1. : (r2 - r) / (r2 - r1);
}

namespace
{
// Where the ray from c along the unit direction e meets the face with
// vertices x (deal.II order; 2D a segment, 3D a bilinear quadrilateral):
// the distance along the ray, or -1 if it misses the face.
template <int dim>
double
ray_face_distance (const Point<dim>     &c,
                   const Tensor<1, dim> &e,
                   const Point<dim>     *x)
{
  if constexpr (dim == 2)
  {
    // c + l e = x0 + s (x1 - x0).
    const Tensor<1, 2> a = x[1] - x[0], b = x[0] - c;
    const double       det = e[0] * (-a[1]) - e[1] * (-a[0]);
    if (std::abs (det) < 1e-300)
      return -1;
    const double l = (b[0] * (-a[1]) - b[1] * (-a[0])) / det;
    const double s = (e[0] * b[1] - e[1] * b[0]) / det;
    return (s >= -1e-12 && s <= 1 + 1e-12 && l > 0) ? l : -1.;
  }
  else
  {
    // Newton on B(s, t) - c - l e = 0.
    double s = 0.5, t = 0.5, l = (0.25 * (x[0] + x[1] + x[2] + x[3]) - c) * e;
    // Only faces facing the ray (their centre within 60 degrees of it).
    if (l < 0.5 * (0.25 * (x[0] + x[1] + x[2] + x[3]) - c).norm ())
      return -1;
    bool converged = false;
    for (unsigned int it = 0; it < 30 && !converged; ++it)
    {
      const Tensor<1, 3> B = (1 - s) * (1 - t) * x[0] + s * (1 - t) * x[1] +
                             (1 - s) * t * x[2] + s * t * x[3] - c - l * e;
      const Tensor<1, 3> Bs = (1 - t) * (x[1] - x[0]) + t * (x[3] - x[2]);
      const Tensor<1, 3> Bt = (1 - s) * (x[2] - x[0]) + s * (x[3] - x[1]);
      Tensor<2, 3>       J;
      for (unsigned int d = 0; d < 3; ++d)
      {
        J[d][0] = Bs[d];
        J[d][1] = Bt[d];
        J[d][2] = -e[d];
      }
      if (std::abs (determinant (J)) < 1e-300)
        return -1;
      const Tensor<1, 3> step = invert (J) * B;
      s -= step[0];
      t -= step[1];
      l -= step[2];
      converged = std::abs (step[0]) + std::abs (step[1]) < 1e-13 &&
                  std::abs (step[2]) < 1e-13 * std::abs (l);
    }
    return (converged && s >= -1e-9 && s <= 1 + 1e-9 && t >= -1e-9 &&
            t <= 1 + 1e-9 && l > 0)
               ? l
               : -1.;
  }
}
} // namespace

template <int dim>
void
ParticleGasCoupling<dim>::check_scene (
    const std::vector<ParticleDescription<dim>>    &particles,
    const typename CompressibleFV<dim>::Parameters &gp)
{
  const unsigned int np = particles.size ();
  // A Gmsh mesh's holes are checked against the particles when it is read
  // (fit_holes_to_spheres): they must be Hole centers = particles.
  const bool         gmsh    = gp.gmsh && gp.holes_from_particles;
  const unsigned int n_holes = gp.channel_with_holes ? gp.hole_centers.size ()
                               : gmsh                ? gp.hole_ids.size ()
                                                     : 0;
  AssertThrow (n_holes == np,
               ExcInputError ("a coupled scene (particles with Gas/Model = "
                              "compressible finite volume) needs Gas/Domain = "
                              "channel with holes, or gmsh with Hole centers = "
                              "particles, with one hole per particle (hole p "
                              "around particle p): " +
                              std::to_string (np) + " particle(s), " +
                              std::to_string (n_holes) + " hole(s)"));
  for (unsigned int p = 0; p < np; ++p)
  {
    const auto  &particle = particles[p];
    const double R        = particle.radius;
    AssertThrow (particle.shape == ParticleDescription<dim>::Shape::ball,
                 ExcInputError ("a coupled scene needs ball particles (a "
                                "disk or sphere in its hole); particle " +
                                std::to_string (p) + " is not"));
    const double hole_r = gp.hole_radii[p];
    if (particle.center.distance (gp.hole_centers[p]) > 1e-9 * R ||
        std::abs (hole_r - R) > 1e-9 * R)
    {
      std::ostringstream message;
      message << "gas hole " << p << " (center " << gp.hole_centers[p]
              << ", radius " << hole_r << ") must be particle " << p
              << " (center " << particle.center << ", radius " << R
              << "): set Gas/Hole centers and Hole radius to the "
                 "particles'";
      AssertThrow (false, ExcInputError (message.str ()));
    }
  }
}

template <int dim>
void
ParticleGasCoupling<dim>::setup ()
{
  const unsigned int np = particles.size ();
  check_scene (particles, gas.get_parameters ());
  // Each particle's smallest cell size (the added-mass ratio).
  particle_cell_size.assign (np, std::numeric_limits<double>::max ());
  for (const auto &cell : solid.get_triangulation ().active_cell_iterators ())
    if (cell->is_locally_owned ())
      particle_cell_size[cell->material_id ()] =
          std::min (particle_cell_size[cell->material_id ()],
                    cell->minimum_vertex_distance ());
  Utilities::MPI::min (particle_cell_size, comm, particle_cell_size);
  constexpr unsigned int holes = slot_index (BoundarySlot::hole);
  check_body_added_mass (gas.max_boundary_impedance_and_density (holes)[1]);

  // The hole faces of this rank and their vertices.
  const auto faces = gas.boundary_faces ();
  // A face on a hole (faces.hole says which).
  auto on_a_hole = [&] (const unsigned int f)
  { return faces.slot (f) == BoundarySlot::hole; };
  const auto            &X               = gas.reference_positions ();
  constexpr unsigned int nfv             = 1 << (dim - 1);
  const unsigned int     n_v             = X.size () / dim;
  auto                   reference_point = [&] (const unsigned int v)
  {
    Point<dim> x;
    for (unsigned int d = 0; d < dim; ++d)
      x[d] = X[v * dim + d];
    return x;
  };
  hole_face.clear ();

  std::vector<Point<dim>> load_points;
  // Every hole face's reference vertices, gathered on all ranks (the rays
  // of the motion map meet them).
  std::vector<double> local_faces;
  for (unsigned int f = 0; f < faces.n_faces (); ++f)
    if (on_a_hole (f))
    {
      hole_face.push_back (f);

      local_faces.push_back (faces.hole (f));
      for (unsigned int k = 0; k < nfv; ++k)
      {
        const auto x = reference_point (faces.vertex (f, k));
        load_points.push_back (x);
        for (unsigned int d = 0; d < dim; ++d)
          local_faces.push_back (x[d]);
      }
    }
  std::vector<std::vector<Point<dim>>> faces_of (np);
  for (const auto &chunk : Utilities::MPI::all_gather (comm, local_faces))
    for (std::size_t i = 0; i < chunk.size (); i += 1 + nfv * dim)
      for (unsigned int k = 0; k < nfv; ++k)
      {
        Point<dim> x;
        for (unsigned int d = 0; d < dim; ++d)
          x[d] = chunk[i + 1 + k * dim + d];
        faces_of[unsigned (chunk[i])].push_back (x);
      }

  // The motion map: every vertex within a blend zone, the weight of its
  // body and the point where the ray from the body's centre meets the
  // hole surface (a hole vertex: itself).
  std::vector<unsigned char> on_hole (n_v, 0);
  for (const unsigned int f : hole_face)
    for (unsigned int k = 0; k < nfv; ++k)
      on_hole[faces.vertex (f, k)] = 1;
  // Vertices of the fixed boundaries, which the motion must not reach; the
  // axis of an axisymmetric gas is not one of them (its vertices slide
  // along it: CompressibleFV keeps them at y = 0).
  const bool axisymmetric = gas.get_parameters ().axisymmetric;
  auto       on_axis      = [&] (const unsigned int f)
  {
    if (!axisymmetric)
      return false;
    for (unsigned int k = 0; k < nfv; ++k)
      if (X[faces.vertex (f, k) * dim + 1] != 0)
        return false;
    return true;
  };
  std::vector<unsigned char> on_other_boundary (n_v, 0);
  for (unsigned int f = 0; f < faces.n_faces (); ++f)
    if (!on_a_hole (f) && !on_axis (f))
      for (unsigned int k = 0; k < nfv; ++k)
        on_other_boundary[faces.vertex (f, k)] = 1;
  moving.clear ();
  vertex_weight_sum.assign (n_v, 0.);
  std::vector<Point<dim>> motion_points;
  for (unsigned int v = 0; v < n_v; ++v)
  {
    const Point<dim> x       = reference_point (v);
    unsigned int     n_rigid = 0;
    for (unsigned int p = 0; p < np; ++p)
    {
      const double w = blend_weight (x, p);
      if (w < 0)
        continue;
      const double r = x.distance (particles[p].center);
      n_rigid += (w == 1.);
      if (on_other_boundary[v] && !on_hole[v])
      {
        std::ostringstream message;
        message << "the gas boundary vertex at (" << x
                << ") lies within the blend zone of particle " << p
                << " (Coupling/Blend zone ratio x radius = "
                << parameters.blend_zone_ratio * particles[p].radius
                << " m) and would be moved: keep the channel's walls "
                   "farther from the particles or lower the ratio";
        AssertThrow (false, ExcInputError (message.str ()));
      }
      Point<dim> xi = x;
      if (!on_hole[v])
      {
        const Tensor<1, dim> e = (x - particles[p].center) / r;
        double               l = -1;
        for (std::size_t i = 0; i < faces_of[p].size () && l < 0; i += nfv)
          l = ray_face_distance<dim> (particles[p].center, e, &faces_of[p][i]);
        AssertThrow (l > 0,
                     ExcInternalError ("a ray from a particle's centre "
                                       "missed its gas hole"));
        xi = particles[p].center + l * e;
      }
      moving.push_back ({v, p, w});
      vertex_weight_sum[v] += w;
      motion_points.push_back (xi);
    }
    if (n_rigid > 1)
    {
      std::ostringstream message;
      message << "the gas vertex at (" << x
              << ") lies in the rigid zones of two particles: lower "
                 "Coupling/Rigid zone ratio (now "
              << parameters.rigid_zone_ratio << ")";
      AssertThrow (false, ExcInputError (message.str ()));
    }
  }

  motion_map.reinit (
      motion_points, solid.get_triangulation (), solid.get_mapping ());
  load_map.reinit (
      load_points, solid.get_triangulation (), solid.get_mapping ());
  auto check_found =
      [&] (const auto &rpe, const std::vector<Point<dim>> &points)
  {
    unsigned int missing = numbers::invalid_unsigned_int;
    for (unsigned int i = 0; i < points.size (); ++i)
      if (!rpe.point_found (i))
      {
        missing = i;
        break;
      }
    const bool all =
        Utilities::MPI::min (missing == numbers::invalid_unsigned_int ? 1 : 0,
                             comm) == 1;
    if (all)
      return;
    std::ostringstream message;
    message << "the particles' surfaces do not hold every gas vertex on "
               "their holes";
    if (missing != numbers::invalid_unsigned_int)
      message << " (e.g. (" << points[missing] << "))";
    message << ": the gas hole must be a coarsening of the particle's "
               "surface mesh (Gas/Global refinement at most the "
               "particle's Global refinement, and the same ball topology)";
    AssertThrow (false, ExcInputError (message.str ()));
  };
  check_found (motion_map, motion_points);
  check_found (load_map, load_points);
  if (Utilities::MPI::n_mpi_processes (comm) == 1)
  {
    make_local (motion_map, motion_table);
    make_local (load_map, load_table);
  }

  const std::size_t n_faces = hole_face.size ();
  face_area.resize (n_faces);
  face_shear.resize (n_faces);
  face_pressure.assign (n_faces, 0.);
  point_force.assign (load_points.size (), Tensor<1, dim> ());
  held_force.reinit (solid.displacement ());
  predicted.reinit (solid.displacement ());
  mapped = true;
}

template <int dim>
void
ParticleGasCoupling<dim>::PointTable::build (
    const typename Utilities::MPI::RemotePointEvaluation<dim>::CellData &cells,
    const ExplicitSolid<dim>                                            &solid)
{
  // The map's points never change (reference configuration): the local
  // dof indices and shape values at each point are computed once.
  const auto        &dof_handler = solid.get_dof_handler ();
  const auto        &fe          = dof_handler.get_fe ();
  const auto        &part        = *solid.displacement ().get_partitioner ();
  const unsigned int nd          = fe.n_dofs_per_cell ();
  n_dofs                         = nd;
  component.resize (nd);
  for (unsigned int i = 0; i < nd; ++i)
    component[i] = fe.system_to_component_index (i).first;
  const unsigned int n_points = cells.reference_point_ptrs.empty ()
                                    ? 0
                                    : cells.reference_point_ptrs.back ();
  local_dof.resize (std::size_t (n_points) * nd);
  shape.resize (std::size_t (n_points) * nd);
  std::vector<types::global_dof_index> dofs (nd);
  for (unsigned int c = 0; c < cells.cells.size (); ++c)
  {
    const typename DoFHandler<dim>::active_cell_iterator cell (
        &solid.get_triangulation (),
        cells.cells[c].first,
        cells.cells[c].second,
        &dof_handler);
    cell->get_dof_indices (dofs);
    for (unsigned int q = cells.reference_point_ptrs[c];
         q < cells.reference_point_ptrs[c + 1];
         ++q)
      for (unsigned int i = 0; i < nd; ++i)
      {
        local_dof[std::size_t (q) * nd + i] = part.global_to_local (dofs[i]);
        shape[std::size_t (q) * nd + i]     = fe.base_element (0).shape_value (
            fe.system_to_component_index (i).second,
            cells.reference_point_values[q]);
      }
  }
  built = true;
}

template <int dim>
void
ParticleGasCoupling<dim>::make_local (
    const Utilities::MPI::RemotePointEvaluation<dim> &rpe, PointTable &table)
{
  // Evaluate each point's own table row through the map once: the map's
  // permutation from its evaluation order to its point order.
  std::vector<double> rows, buffer;
  rpe.template evaluate_and_process<double> (
      rows,
      buffer,
      [&] (const ArrayView<double> &result,
           const typename Utilities::MPI::RemotePointEvaluation<dim>::CellData
               &cells)
      {
        if (!table.built)
          table.build (cells, solid);
        for (unsigned int q = 0; q < result.size (); ++q)
          result[q] = q;
      });
  const auto &ptr = rpe.get_point_ptrs ();
  table.row_of_point.resize (ptr.size () - 1);
  for (unsigned int i = 0; i + 1 < ptr.size (); ++i)
  {
    AssertThrow (ptr[i + 1] == ptr[i] + 1,
                 ExcInternalError ("a transfer point in more than one cell "
                                   "(the maps are built unique)"));
    table.row_of_point[i] = static_cast<unsigned int> (rows[ptr[i]]);
  }
  table.point_of_row.resize (table.row_of_point.size ());
  for (unsigned int i = 0; i < table.row_of_point.size (); ++i)
    table.point_of_row[table.row_of_point[i]] = i;
}

template <int dim>
void
ParticleGasCoupling<dim>::evaluate (
    const Utilities::MPI::RemotePointEvaluation<dim> &rpe,
    PointTable                                       &table,
    const VectorType                                 &field,
    std::vector<Tensor<1, dim>>                      &values)
{
  if (!table.row_of_point.empty ())
  {
    // One rank: every point is local, no communication.
    const unsigned int nd = table.n_dofs;
    values.resize (table.row_of_point.size ());
    for (std::size_t i = 0; i < values.size (); ++i)
    {
      const std::size_t q = table.row_of_point[i];
      Tensor<1, dim>    value;
      for (unsigned int j = 0; j < nd; ++j)
      {
        const std::size_t k = q * nd + j;
        value[table.component[j]] +=
            field.local_element (table.local_dof[k]) * table.shape[k];
      }
      values[i] = value;
    }
    return;
  }
  rpe.template evaluate_and_process<Tensor<1, dim>> (
      evaluation_output,
      evaluation_buffer,
      [&] (const ArrayView<Tensor<1, dim>> &result,
           const typename Utilities::MPI::RemotePointEvaluation<dim>::CellData
               &cells)
      {
        if (!table.built)
          table.build (cells, solid);
        const unsigned int nd = table.n_dofs;
        for (unsigned int q = 0; q < result.size (); ++q)
        {
          Tensor<1, dim> value;
          for (unsigned int i = 0; i < nd; ++i)
          {
            const std::size_t k = std::size_t (q) * nd + i;
            value[table.component[i]] +=
                field.local_element (table.local_dof[k]) * table.shape[k];
          }
          result[q] = value;
        }
      });
  const auto &ptr = rpe.get_point_ptrs ();
  values.resize (ptr.size () - 1);
  for (unsigned int i = 0; i + 1 < ptr.size (); ++i)
    values[i] = evaluation_output[ptr[i]];
}

template <int dim>
void
ParticleGasCoupling<dim>::integrate (const std::vector<Tensor<1, dim>> &forces,
                                     VectorType                        &force)
{
  if (!load_table.row_of_point.empty ())
  {
    // One rank: every point is local, no communication (rows in the
    // map's evaluation order: the same sums as through the map).
    const unsigned int nd = load_table.n_dofs;
    AssertDimension (forces.size (), load_table.point_of_row.size ());
    for (std::size_t q = 0; q < forces.size (); ++q)
    {
      const std::size_t i = load_table.point_of_row[q];
      for (unsigned int j = 0; j < nd; ++j)
      {
        const std::size_t k = q * nd + j;
        force.local_element (load_table.local_dof[k]) +=
            forces[i][load_table.component[j]] * load_table.shape[k];
      }
    }
    return;
  }
  load_map.template process_and_evaluate<Tensor<1, dim>> (
      forces,
      evaluation_buffer,
      [&] (const ArrayView<const Tensor<1, dim>> &values,
           const typename Utilities::MPI::RemotePointEvaluation<dim>::CellData
               &cells)
      {
        if (!load_table.built)
          load_table.build (cells, solid);
        const unsigned int nd = load_table.n_dofs;
        for (unsigned int q = 0; q < values.size (); ++q)
          for (unsigned int i = 0; i < nd; ++i)
          {
            const std::size_t k = std::size_t (q) * nd + i;
            force.local_element (load_table.local_dof[k]) +=
                values[q][load_table.component[i]] * load_table.shape[k];
          }
      });
}

template <int dim>
void
ParticleGasCoupling<dim>::gas_positions (const double         t,
                                         std::vector<double> &position)
{
  // The gas asks during its own setup (t = 0, before the maps exist): the
  // particles are then where the reference mesh has them.
  if (!mapped)
  {
    position = gas.reference_positions ();
    return;
  }
  // Held: where the particles start (and the gap closure's centre spheres
  // there).
  if (held)
  {
    gas_center.resize (particles.size ());
    for (unsigned int p = 0; p < particles.size (); ++p)
      gas_center[p] = particles[p].center;
    position = gas.reference_positions ();
    return;
  }
  const auto start = std::chrono::steady_clock::now ();
  // The surface predicted at t from the solid's state now: u + (t - t_s) v.
  const double       tau = t - solid.time ();
  const unsigned int np  = particles.size ();
  solid.mean_motion (particle_u, particle_v);
  if (parameters.mode == Parameters::Mode::one_way)
  {
    // The gas sees each particle's translation, not its deformation.
    motion_values.resize (moving.size ());
    for (std::size_t i = 0; i < moving.size (); ++i)
      motion_values[i] =
          particle_u[moving[i].particle] + tau * particle_v[moving[i].particle];
  }
  else
  {
    predicted = solid.displacement ();
    if (tau != 0)
      predicted.add (tau, solid.velocity ());
    predicted.update_ghost_values ();
    evaluate (motion_map, motion_table, predicted, motion_values);
  }
  // Gap closure: the particles' centre spheres at t, shifted apart in the
  // gas where they come closer than the minimum gap (a few sweeps settle
  // several particles; every rank computes the same).
  gas_offset.assign (np, Tensor<1, dim> ());
  gas_center.resize (np);
  for (unsigned int p = 0; p < np; ++p)
    gas_center[p] = particles[p].center + particle_u[p] + tau * particle_v[p];
  if (parameters.minimum_gap > 0)
    hold_spheres_apart (
        gas_center, particle_radii, parameters.minimum_gap, gas_offset);
  for (unsigned int p = 0; p < np; ++p)
    gas_center[p] += gas_offset[p];
  position = gas.reference_positions ();
  for (std::size_t i = 0; i < moving.size (); ++i)
  {
    const auto &m = moving[i];
    motion_values[i] += gas_offset[m.particle];
    const double scale = m.weight / std::max (1., vertex_weight_sum[m.vertex]);
    for (unsigned int d = 0; d < dim; ++d)
      position[m.vertex * dim + d] += scale * motion_values[i][d];
  }
  const double seconds =
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
  transfer_time += seconds;
  position_time += seconds;
}

template <int dim>
double
ParticleGasCoupling<dim>::gap (const double *x) const
{
  // The sum of x's distances to the two nearest centre spheres.
  return two_nearest_gap (
      particles.size (),
      [&] (const unsigned int p)
      {
        double r2 = 0;
        for (unsigned int d = 0; d < dim; ++d)
          r2 += (x[d] - gas_center[p][d]) * (x[d] - gas_center[p][d]);
        return std::max (0., std::sqrt (r2) - particles[p].radius);
      });
}

template <int dim>
void
ParticleGasCoupling<dim>::checkpoint (CheckpointArchive &archive)
{
  archive.expect ("coupling/moving_vertices", moving.size ());
  archive.io ("coupling/motion_values", motion_values);
  archive.io ("coupling/gas_offset", gas_offset);
  archive.io ("coupling/particle_u", particle_u);
  archive.io ("coupling/particle_v", particle_v);
  archive.io ("coupling/gas_center", gas_center);
  archive.io ("coupling/last_added_mass_ratio", last_added_mass_ratio);
  archive.io ("coupling/added_mass_limited", added_mass_limited);
  archive.io ("coupling/load_values", load_values);
  archive.io ("coupling/point_force", point_force);
  archive.io ("coupling/face_area", face_area);
  archive.io ("coupling/face_shear", face_shear);
  archive.io ("coupling/face_pressure", face_pressure);
  archive.io ("coupling/held_force", held_force);
  archive.io ("coupling/predicted", predicted);
  archive.io ("coupling/held_valid", held_valid);
  archive.io ("coupling/held", held);
  archive.io ("coupling/n_subcycles", n_subcycles);
  archive.io ("coupling/point_temperature", point_temperature);
  archive.io ("coupling/point_heat", point_heat);
  archive.io ("coupling/heat_given", heat_given);
}

template class ParticleGasCoupling<2>;
template class ParticleGasCoupling<3>;
} // namespace ricochet
