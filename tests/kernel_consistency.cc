// The vectorised flat-array kernel against an independent deal.II FEValues
// implementation of the same step (F, L at the midpoint, Hughes–Winget
// increment from zero stress, P = J sigma F^{-T}, f = -int P : Grad N), on
// curved, locally refined (hanging-node) particles in 2D and 3D, Q1 and Q2.
// In 2D the check covers the in-plane part (plane strain).
// Tolerance: 1e-11 of the largest nodal force.
#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/vector_tools.h>

#include "test_tools.h"

using namespace dealii;
using namespace ricochet;

template <int dim> class Field : public Function<dim>
{
public:
  Field (const double scale, const double phase)
      : Function<dim> (dim), scale (scale), phase (phase)
  {
  }
  double
  value (const Point<dim> &p, const unsigned int c) const override
  {
    double r = phase * (c + 1);
    for (unsigned int d = 0; d < dim; ++d)
      r += (1.3 + 0.4 * c + 0.2 * d) * p[d] * 1e3;
    return scale * (std::sin (r) + 0.3 * std::cos (2 * r));
  }
  const double scale, phase;
};

template <int dim>
void
check (const unsigned int degree)
{
  std::vector<ParticleDescription<dim>> particles (2);
  particles[0].center[0]                     = -1.2e-3;
  particles[1].center[0]                     = 1.2e-3;
  particles[0].global_refinement             = 1;
  particles[1].global_refinement             = 1;
  particles[0].local_refinement_levels       = 1;
  particles[0].local_refinement_direction[0] = 1;
  SolidMaterial steel, other;
  other.youngs_modulus = 70e9;
  other.poissons_ratio = 0.33;
  other.density        = 2700;
  typename ExplicitSolid<dim>::Parameters parameters;
  parameters.degree = degree;
  ExplicitSolid<dim> solid (
      MPI_COMM_WORLD, parameters, particles, {steel, other});
  solid.setup ();

  LinearAlgebra::distributed::Vector<double> u (solid.displacement ()), v (u),
      f (u), g (u);
  VectorTools::interpolate (solid.get_mapping (),
                            solid.get_dof_handler (),
                            Field<dim> (2e-5, 0.3),
                            u);
  VectorTools::interpolate (
      solid.get_mapping (), solid.get_dof_handler (), Field<dim> (30., 1.1), v);
  u.update_ghost_values ();
  v.update_ghost_values ();
  const double dt = 1e-8;

  const auto         &data = solid.element_data ();
  std::vector<double> stress (data.stress_size (), 0.);
  f = 0;
  f.zero_out_ghost_values ();
  kernel::add_internal_forces (data,
                               u.begin (),
                               v.begin (),
                               dt,
                               stress.data (),
                               kernel::PlasticState (),
                               f.begin ());

  // The same with deal.II tensors.
  const FEValuesExtractors::Vector disp (0);
  const auto                      &fe = solid.get_dof_handler ().get_fe ();
  FEValues<dim>                    fe_values (solid.get_mapping (),
                           fe,
                           QGauss<dim> (degree + 1),
                           update_gradients | update_JxW_values);
  std::vector<Tensor<2, dim>>      grad_u (fe_values.n_quadrature_points),
      grad_v (fe_values.n_quadrature_points);
  std::vector<types::global_dof_index> dofs (fe.n_dofs_per_cell ());
  const SolidMaterial                 *materials[2] = {&steel, &other};
  g                                                 = 0;
  g.zero_out_ghost_values ();
  for (const auto &cell : solid.get_dof_handler ().active_cell_iterators ())
    if (cell->is_locally_owned ())
    {
      fe_values.reinit (cell);
      fe_values[disp].get_function_gradients (u, grad_u);
      fe_values[disp].get_function_gradients (v, grad_v);
      cell->get_dof_indices (dofs);
      const auto &m = *materials[cell->material_id ()];
      for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
      {
        const Tensor<2, dim> F  = unit_symmetric_tensor<dim> () + grad_u[q];
        const Tensor<2, dim> Fh = F - 0.5 * dt * grad_v[q];
        const Tensor<2, dim> L  = grad_v[q] * invert (Fh);
        const auto           D  = symmetrize (L);
        const Tensor<2, dim> ds =
            m.lame_lambda () * dt * trace (D) * unit_symmetric_tensor<dim> () +
            2 * m.shear_modulus () * dt * D;
        // sigma_{n+1} = R (0 + ds/2) R^T + ds/2, R = (I - A)^{-1} (I + A),
        // A = dt/2 skew(L).
        const Tensor<2, dim> A     = 0.25 * dt * (L - transpose (L));
        const Tensor<2, dim> I     = unit_symmetric_tensor<dim> ();
        const Tensor<2, dim> R     = invert (I - A) * (I + A);
        const Tensor<2, dim> sigma = 0.5 * (R * ds * transpose (R) + ds);
        const Tensor<2, dim> P =
            determinant (F) * sigma * transpose (invert (F));
        for (unsigned int i = 0; i < dofs.size (); ++i)
          g[dofs[i]] -= scalar_product (P, fe_values[disp].gradient (i, q)) *
                        fe_values.JxW (q);
      }
    }

  const unsigned int n =
      u.locally_owned_size () + u.get_partitioner ()->n_ghost_indices ();
  double max_force = 0, max_difference = 0;
  for (unsigned int i = 0; i < n; ++i)
  {
    max_force      = std::max (max_force, std::abs (g.local_element (i)));
    max_difference = std::max (
        max_difference, std::abs (f.local_element (i) - g.local_element (i)));
  }
  ricochet_test::check_below (std::to_string (dim) + "D Q" +
                                  std::to_string (degree) +
                                  ": max |f_kernel - f_FEValues| / max |f|",
                              max_difference / max_force,
                              1e-11);
}

int
main (int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi (argc, argv, 1);
  check<2> (1);
  check<2> (2);
  check<3> (1);
  check<3> (2);
  return ricochet_test::result ();
}
