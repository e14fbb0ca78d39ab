#include <ricochet/base/exceptions.h>
#include <ricochet/geometry/particle_mesh.h>
#include <ricochet/material/jaumann_update.h>
#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/full_matrix.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace ricochet
{
using namespace dealii;

template <int dim>
void
ExplicitSolid<dim>::add_surface_load (std::shared_ptr<SurfaceLoad<dim>> load)
{
  AssertThrow (dof_handler.n_dofs () == 0,
               ExcInternalError ("add_surface_load() must come before "
                                 "setup()"));
  AssertThrow (!load->has_springs () || !has_springs,
               ExcInternalError ("one surface load with springs (the solid "
                                 "builds its surface points for it)"));
  has_tractions = has_tractions || !load->books_own_energy ();
  has_springs   = has_springs || load->has_springs ();
  surface_loads.push_back (std::move (load));
}

template <int dim>
void
ExplicitSolid<dim>::evaluate_tractions (
    const typename SurfaceLoad<dim>::State &state)
{
  external_force = 0;
  for (const auto &load : surface_loads)
    if (!load->books_own_energy ())
      load->add_forces (state, external_force);
  condense (external_force);
  external_force.compress (VectorOperation::add);
}

template <int dim>
void
ExplicitSolid<dim>::add_external_work (const DofRun &run, const double dt)
{
  // Half a step of the external load's power on the half-step velocity.
  if (!has_tractions)
    return;
  const double *ee       = external_force.begin ();
  const double *vv       = v.begin ();
  double        external = 0;
  for (unsigned int i = run.begin; i < run.end; ++i)
    external += ee[i] * vv[i];
  external_work_local[run.particle] += 0.5 * dt * external;
}

template <int dim>
void
ExplicitSolid<dim>::refresh_surface_load ()
{
  if (!has_tractions)
    return;
  force -= external_force;
  evaluate_tractions ({current_time, 0., reference_position, u, v});
  force += external_force;
}

template <int dim>
void
ExplicitSolid<dim>::setup_surface_points ()
{
  // Gauss points of every boundary face of the owned cells, with the shape
  // values of the face's nodes and the reference area weights.
  const unsigned int    degree = parameters.degree;
  const QGauss<dim - 1> quadrature (degree + 1);
  FEFaceValues<dim>     face_values (mapping,
                                 fe,
                                 quadrature,
                                 update_values | update_JxW_values |
                                     update_quadrature_points);
  const auto           &base        = fe.base_element (0);
  const unsigned int    nn          = base.n_dofs_per_face ();
  const auto           &partitioner = *u.get_partitioner ();

  SurfacePoints points;
  points.dim            = dim;
  points.nodes_per_face = nn;
  SurfaceFaces faces;
  faces.nodes_per_face = nn;
  const FE_Q<dim - 1>                  face_fe (degree);
  FEFaceValues<dim>                    normals (mapping,
                             fe,
                             quadrature,
                             update_normal_vectors | update_quadrature_points);
  std::vector<types::global_dof_index> dofs (fe.n_dofs_per_cell ());
  // Each surface node's share of the surface, sum_q |N_a| w_q.
  VectorType mass_per_area (u);
  mass_per_area = 0;
  for (const auto &cell : dof_handler.active_cell_iterators ())
    if (cell->is_locally_owned ())
      for (const auto f : cell->face_indices ())
        if (cell->face (f)->at_boundary ())
        {
          face_values.reinit (cell, f);
          // Axisymmetric: the meridian's cut along the axis is not a
          // surface of the body.
          if (parameters.axisymmetric && on_symmetry_axis (cell->face (f)))
            continue;
          // Weight of a face quadrature point: its area, in axisymmetric
          // mode that of its ring (2 pi r times the meridian length).
          auto weight = [&] (const unsigned int q)
          {
            return face_values.JxW (q) *
                   (parameters.axisymmetric
                        ? 2 * numbers::PI * face_values.quadrature_point (q)[1]
                        : 1.);
          };
          cell->get_dof_indices (dofs);
          const auto  &material = materials[cell->material_id ()];
          const double e_star =
              material.youngs_modulus /
              (1. - material.poissons_ratio * material.poissons_ratio);
          double area = 0;
          for (unsigned int q = 0; q < quadrature.size (); ++q)
            area += face_values.JxW (q);
          const double h = dim == 3 ? std::sqrt (area) : area;
          // The face's own parametrisation (FE_Q<dim-1> over its nodes):
          // check it reproduces the face, and orient its normal outward.
          normals.reinit (cell, f);
          Tensor<1, dim> d[2];
          for (unsigned int a = 0; a < nn; ++a)
          {
            const unsigned int node = base.face_to_cell_index (a, f);
            const auto grad = face_fe.shape_grad (a, quadrature.point (0));
            Point<dim> Xa;
            for (unsigned int c = 0; c < dim; ++c)
            {
              const unsigned int local = partitioner.global_to_local (
                  dofs[fe.component_to_system_index (c, node)]);
              faces.dof_index.push_back (local);
              Xa[c] = reference_position.local_element (local);
            }
            for (unsigned int i = 0; i < dim - 1; ++i)
              d[i] += grad[i] * Xa;
          }
          Tensor<1, dim> n;
          if (dim == 2)
          {
            n[0] = d[0][1];
            n[1] = -d[0][0];
          }
          else
            n = cross_product_3d (d[0], d[1]);
          faces.particle.push_back (cell->material_id ());
          faces.modulus.push_back (e_star);
          faces.face_size.push_back (h);
          faces.orientation.push_back (n * normals.normal_vector (0) > 0 ? 1.
                                                                         : -1.);
          faces.max_size =
              std::max (faces.max_size, cell->face (f)->diameter ());
          for (unsigned int q = 0; q < quadrature.size (); ++q)
          {
            for (unsigned int a = 0; a < nn; ++a)
            {
              const unsigned int node = base.face_to_cell_index (a, f);
              const double       N    = face_values.shape_value (
                  fe.component_to_system_index (0, node), q);
              points.shape.push_back (N);
              for (unsigned int d = 0; d < dim; ++d)
              {
                const unsigned int local = partitioner.global_to_local (
                    dofs[fe.component_to_system_index (d, node)]);
                points.dof_index.push_back (local);
                mass_per_area.local_element (local) +=
                    std::abs (N) * weight (q);
              }
            }
            points.weight.push_back (weight (q));
            points.modulus.push_back (e_star);
            points.face_size.push_back (h);
            points.particle.push_back (cell->material_id ());
          }
        }
  // Mass per unit area of each surface node, m_a / A_a (0 off the surface
  // and at constrained nodes); a point's or face's layer is its lightest
  // node, so that the normal damping is never above the node's share.
  condense (mass_per_area);
  mass_per_area.compress (VectorOperation::add);
  for (unsigned int i = 0; i < mass_per_area.locally_owned_size (); ++i)
    if (mass_per_area.local_element (i) > 0)
      mass_per_area.local_element (i) =
          mass.local_element (i) / mass_per_area.local_element (i);
  mass_per_area.update_ghost_values ();
  auto lightest = [&] (const unsigned int *dof_index)
  {
    double mu = std::numeric_limits<double>::max ();
    for (unsigned int a = 0; a < nn; ++a)
    {
      const double m = mass_per_area.local_element (dof_index[a * dim]);
      if (m > 0)
        mu = std::min (mu, m);
    }
    AssertThrow (mu < std::numeric_limits<double>::max (), ExcInternalError ());
    return mu;
  };
  for (unsigned int q = 0; q < points.size (); ++q)
    points.mass_per_area.push_back (
        lightest (&points.dof_index[std::size_t (q) * nn * dim]));
  for (unsigned int f = 0; f < faces.size (); ++f)
    faces.mass_per_area.push_back (
        lightest (&faces.dof_index[std::size_t (f) * nn * dim]));
  faces.max_size = Utilities::MPI::max (faces.max_size, comm);
  // The spring load sets the stiffness and reports each node's (lumped,
  // K_a = sum_q k_q |N_a| w_q) for the stable step.
  penalty_stiffness.reinit (u);
  penalty_stiffness = 0;
  for (const auto &load : surface_loads)
    if (load->has_springs ())
    {
      load->initialize (points, faces);
      load->add_spring_stiffness (penalty_stiffness);
    }
  condense (penalty_stiffness);
  penalty_stiffness.compress (VectorOperation::add);
}
template class ExplicitSolid<2>;
template class ExplicitSolid<3>;
} // namespace ricochet
