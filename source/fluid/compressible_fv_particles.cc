// Point particles in the gas (issue 32): where a particle is, the gas it
// sees, and the impulses of its reaction.
#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/compressible_fv.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ricochet
{
using namespace dealii;

template <int dim>
void
CompressibleFV<dim>::enable_point_particles ()
{
  point_particles = true;
}

template <int dim>
int
CompressibleFV<dim>::locate (const double *x, const int hint) const
{
  Assert (point_particles, ExcInternalError ());
  if (!locator)
    locator = std::make_unique<fv::CellLocator> (mesh);
  return locator->locate (x, hint);
}

template <int dim>
typename CompressibleFV<dim>::CellState
CompressibleFV<dim>::cell_state (const unsigned int cell) const
{
  constexpr unsigned int nc = dim + 2;
  AssertIndexRange (cell, mesh.n_owned);
  const double *w = W.begin () + std::size_t (cell) * nc;
  CellState     s;
  s.rho = w[0];
  for (unsigned int d = 0; d < dim; ++d)
    s.u[d] = w[1 + d];
  s.p  = w[nc - 1];
  s.T  = s.p / (s.rho * settings.gas_constant);
  s.mu = settings.viscosity_at (s.T);
  s.c  = std::sqrt (settings.gamma * s.p / s.rho);
  // Unlimited least squares over the face neighbours (a boundary face
  // counts with the cell's own value, as in the reconstruction).
  double        rhs[dim] = {};
  const double *xi       = &mesh.centroid[std::size_t (cell) * dim];
  for (unsigned int k = mesh.neighbour_start[cell];
       k < mesh.neighbour_start[cell + 1];
       ++k)
  {
    const unsigned int j  = mesh.neighbour[k];
    const double       dp = W.begin ()[std::size_t (j) * nc + nc - 1] - s.p;
    for (unsigned int d = 0; d < dim; ++d)
      rhs[d] += (mesh.centroid[std::size_t (j) * dim + d] - xi[d]) * dp;
  }
  const double *M = &mesh.lsq_inverse[std::size_t (cell) * dim * dim];
  for (unsigned int d = 0; d < dim; ++d)
  {
    double sum = 0;
    for (unsigned int e = 0; e < dim; ++e)
      sum += M[d * dim + e] * rhs[e];
    s.grad_p[d] = sum;
  }
  s.volume = has_voidage () ? base_volume[cell] : mesh.volume[cell];
  s.size   = cell_size (cell);
  return s;
}

template <int dim>
void
CompressibleFV<dim>::set_voidage (const std::vector<double> &voidage)
{
  constexpr unsigned int nc = dim + 2;
  AssertDimension (voidage.size (), mesh.n_owned);
  Assert (point_particles, ExcInternalError ());
  // The voidage scales the cells' own volumes and areas, which a rezone
  // would change under it.
  AssertThrow (!parameters.rezone.active (),
               ExcBadParameter ("Gas/Rezone",
                                "Rezone below scaled Jacobian",
                                std::to_string (parameters.rezone.threshold),
                                "0 with point particles (their voidage keeps "
                                "the gas mesh's cells as they are)"));
  // The first call sets the voidage of the initial state (whose gas is
  // as given): nothing to rescale.
  const bool first = base_volume.empty ();
  if (first)
  {
    base_volume        = mesh.volume;
    base_area          = mesh.area;
    base_boundary_area = mesh.boundary_area;
    mesh.boundary_voidage.assign (mesh.boundary_area.size (), 1.);
    const auto cells =
        triangulation.global_active_cell_index_partitioner ().lock ();
    cell_voidage.reinit (cells);
    for (unsigned int i = 0; i < mesh.n_owned; ++i)
      cell_voidage.local_element (i) = 1;
  }
  // Each cell keeps its gas's mass and momentum; its energy gains the
  // work of the volume the particles took, -p d(eps) V.
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    const double old_eps = cell_voidage.local_element (i), eps = voidage[i];
    Assert (eps > 0 && eps <= 1, ExcInternalError ());
    cell_voidage.local_element (i) = eps;
    if (eps == old_eps || first)
      continue;
    double *u       = &U[std::size_t (i) * nc];
    double  kinetic = 0;
    for (unsigned int d = 0; d < dim; ++d)
      kinetic += u[1 + d] * u[1 + d];
    const double p = (settings.gamma - 1) * (u[nc - 1] - 0.5 * kinetic / u[0]);
    const double work = -p * (eps - old_eps) * base_volume[i];
    voidage_work_done += work;
    const double scale = old_eps / eps;
    for (unsigned int c = 0; c < nc; ++c)
      u[c] *= scale;
    u[nc - 1] += work / (eps * base_volume[i]);
  }
  cell_voidage.update_ghost_values ();
  // The open volumes and areas.
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
    mesh.volume[i] = cell_voidage.local_element (i) * base_volume[i];
  for (std::size_t f = 0; f < mesh.left.size (); ++f)
    mesh.area[f] = 0.5 *
                   (cell_voidage.local_element (mesh.left[f]) +
                    cell_voidage.local_element (mesh.right[f])) *
                   base_area[f];
  for (std::size_t f = 0; f < mesh.boundary_cell.size (); ++f)
  {
    const unsigned int i     = mesh.boundary_cell[f];
    mesh.boundary_voidage[f] = cell_voidage.local_element (i);
    mesh.boundary_area[f]    = mesh.boundary_voidage[f] * base_boundary_area[f];
  }
  // The primitive state the particles read, after the rescaling.
  fv::compute_primitive (mesh, settings, U.data (), W.begin ());
  W.update_ghost_values ();
}

template <int dim>
void
CompressibleFV<dim>::smooth_cell_field (std::vector<double> &values,
                                        const double         length) const
{
  AssertDimension (values.size (), mesh.n_owned);
  Assert (length > 0, ExcInternalError ());
  if (smoothing_field.size () == 0)
    smoothing_field.reinit (
        triangulation.global_active_cell_index_partitioner ().lock ());
  const std::vector<double> &volume =
      has_voidage () ? base_volume : mesh.volume;
  const std::vector<double> &area = has_voidage () ? base_area : mesh.area;
  // The explicit step's bound: dtau sum_f A_f / d_f <= V / 2 in every
  // owned cell (positive coefficients: no new extrema).
  std::vector<double> &conductance = smoothing_conductance;
  if (conductance.empty ())
  {
    conductance.assign (mesh.left.size (), 0.);
    std::vector<double> sum (mesh.n_owned, 0.);
    for (std::size_t f = 0; f < mesh.left.size (); ++f)
    {
      double distance = 0;
      for (unsigned int d = 0; d < dim; ++d)
      {
        const double dx = mesh.centroid[mesh.right[f] * dim + d] -
                          mesh.centroid[mesh.left[f] * dim + d];
        distance += dx * dx;
      }
      conductance[f] = area[f] / std::sqrt (distance);
      if (mesh.left_owned[f])
        sum[mesh.left[f]] += conductance[f];
      if (mesh.right_owned[f])
        sum[mesh.right[f]] += conductance[f];
    }
    double step = std::numeric_limits<double>::max ();
    for (unsigned int i = 0; i < mesh.n_owned; ++i)
      if (sum[i] > 0)
        step = std::min (step, 0.5 * volume[i] / sum[i]);
    smoothing_step = Utilities::MPI::min (step, comm);
  }
  const double       time = 0.5 * length * length;
  const unsigned int n_steps =
      std::max (1., std::ceil (time / smoothing_step - 1e-12));
  const double dtau = time / n_steps;
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
    smoothing_field.local_element (i) = values[i];
  for (unsigned int s = 0; s < n_steps; ++s)
  {
    smoothing_field.update_ghost_values ();
    for (std::size_t f = 0; f < mesh.left.size (); ++f)
    {
      const unsigned int l = mesh.left[f], r = mesh.right[f];
      const double       flux = dtau * conductance[f] *
                          (smoothing_field.local_element (r) -
                           smoothing_field.local_element (l));
      if (mesh.left_owned[f])
        values[l] += flux / volume[l];
      if (mesh.right_owned[f])
        values[r] -= flux / volume[r];
    }
    for (unsigned int i = 0; i < mesh.n_owned; ++i)
      smoothing_field.local_element (i) = values[i];
  }
}

template <int dim>
void
CompressibleFV<dim>::box_corners (const double *x,
                                  unsigned int *cells,
                                  double       *weights) const
{
  Assert (is_box (), ExcInternalError ());
  double       h[dim];
  unsigned int n[dim];
  for (unsigned int d = 0; d < dim; ++d)
  {
    n[d] = parameters.subdivisions[d];
    h[d] = (parameters.upper[d] - parameters.lower[d]) / n[d];
  }
  const auto key = [&] (const int *index)
  {
    unsigned int k = 0;
    for (int d = dim - 1; d >= 0; --d)
      k = k * n[d] + index[d];
    return k;
  };
  if (box_cell.empty ())
    for (unsigned int l = 0; l < mesh.n_local; ++l)
    {
      int index[dim];
      for (unsigned int d = 0; d < dim; ++d)
        index[d] = int (std::floor (
            (mesh.centroid[l * dim + d] - parameters.lower[d]) / h[d]));
      box_cell[key (index)] = l;
    }
  // The cell-centre lattice point below x and the offset from it, per
  // axis; a neighbour beyond a wall is the wall's cell itself.
  int    base[dim];
  double f[dim];
  for (unsigned int d = 0; d < dim; ++d)
  {
    const double s = (x[d] - parameters.lower[d]) / h[d] - 0.5;
    base[d]        = int (std::floor (s));
    f[d]           = s - base[d];
  }
  for (unsigned int corner = 0; corner < (1u << dim); ++corner)
  {
    int    index[dim];
    double weight = 1;
    for (unsigned int d = 0; d < dim; ++d)
    {
      const int up = (corner >> d) & 1;
      index[d]     = std::clamp (base[d] + up, 0, int (n[d]) - 1);
      weight *= up ? f[d] : 1 - f[d];
    }
    const auto it = box_cell.find (key (index));
    AssertThrow (it != box_cell.end (),
                 ExcMessage ("box_corners: a cell next to an owned cell is "
                             "not in this rank's ghost layer"));
    cells[corner]   = it->second;
    weights[corner] = weight;
  }
}

template <int dim>
void
CompressibleFV<dim>::deposit_trilinear (const std::vector<double> &xyz,
                                        const std::vector<double> &volume,
                                        std::vector<double>       &solid) const
{
  AssertDimension (xyz.size (), dim * volume.size ());
  if (smoothing_field.size () == 0)
    smoothing_field.reinit (
        triangulation.global_active_cell_index_partitioner ().lock ());
  smoothing_field = 0;
  smoothing_field.zero_out_ghost_values ();
  unsigned int cells[1 << dim];
  double       weights[1 << dim];
  for (std::size_t p = 0; p < volume.size (); ++p)
  {
    box_corners (&xyz[p * dim], cells, weights);
    for (unsigned int k = 0; k < (1u << dim); ++k)
      smoothing_field.local_element (cells[k]) += weights[k] * volume[p];
  }
  smoothing_field.compress (VectorOperation::add);
  solid.resize (mesh.n_owned);
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
    solid[i] = smoothing_field.local_element (i);
}

template <int dim>
void
CompressibleFV<dim>::with_ghosts (const std::vector<double> &owned,
                                  std::vector<double>       &local) const
{
  AssertDimension (owned.size (), mesh.n_owned);
  if (smoothing_field.size () == 0)
    smoothing_field.reinit (
        triangulation.global_active_cell_index_partitioner ().lock ());
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
    smoothing_field.local_element (i) = owned[i];
  smoothing_field.update_ghost_values ();
  local.resize (mesh.n_local);
  for (unsigned int l = 0; l < mesh.n_local; ++l)
    local[l] = smoothing_field.local_element (l);
  smoothing_field.zero_out_ghost_values ();
}

template <int dim>
void
CompressibleFV<dim>::add_solid_pressure_flux ()
{
  // The pressure on the particles' share (1 - eps_f) A_f of each face, as
  // a flux: with the open area's eps_f A_f p of the Riemann flux the face
  // passes its whole area's pressure, and the particles' reaction of -V_p
  // grad p (booked by the coupling) makes the gas's pressure force eps
  // grad p. Every term is a face flux or an exchanged impulse, so gas and
  // particles together conserve momentum to round-off. The face's
  // pressure is the mean of its cells' (any value both cells share
  // conserves); a boundary face's is its cell's.
  constexpr unsigned int nc = dim + 2;
  const double          *w  = W.begin ();
  for (std::size_t f = 0; f < mesh.left.size (); ++f)
  {
    const unsigned int L = mesh.left[f], R = mesh.right[f];
    const double       pressure =
        0.5 * (base_area[f] - mesh.area[f]) *
        (w[std::size_t (L) * nc + nc - 1] + w[std::size_t (R) * nc + nc - 1]);
    for (unsigned int d = 0; d < dim; ++d)
    {
      const double flux = pressure * mesh.normal[f * dim + d];
      if (mesh.left_owned[f])
        residual[std::size_t (L) * nc + 1 + d] -= flux;
      if (mesh.right_owned[f])
        residual[std::size_t (R) * nc + 1 + d] += flux;
    }
  }
  for (std::size_t f = 0; f < mesh.boundary_cell.size (); ++f)
  {
    const unsigned int i = mesh.boundary_cell[f];
    const double       pressure =
        solid_boundary_area (f) * w[std::size_t (i) * nc + nc - 1];
    for (unsigned int d = 0; d < dim; ++d)
      residual[std::size_t (i) * nc + 1 + d] -=
          pressure * mesh.boundary_normal[f * dim + d];
  }
}

template <int dim>
double
CompressibleFV<dim>::voidage_work () const
{
  return Utilities::MPI::sum (voidage_work_done, comm);
}

template <int dim>
void
CompressibleFV<dim>::add_impulse (const unsigned int cell,
                                  const double      *momentum,
                                  const double       energy)
{
  constexpr unsigned int nc = dim + 2;
  AssertIndexRange (cell, mesh.n_owned);
  if (impulse.empty ())
    impulse.assign (std::size_t (mesh.n_owned) * nc, 0.);
  double *J = &impulse[std::size_t (cell) * nc];
  for (unsigned int d = 0; d < dim; ++d)
    J[1 + d] += momentum[d];
  J[nc - 1] += energy;
  impulse_pending = true;
}

template <int dim>
std::array<double, dim + 1>
CompressibleFV<dim>::received_impulse () const
{
  std::array<double, dim + 1> total = impulse_received;
  Utilities::MPI::sum (ArrayView<const double> (total.data (), dim + 1),
                       comm,
                       ArrayView<double> (total.data (), dim + 1));
  return total;
}

template <int dim>
void
CompressibleFV<dim>::finish_point_particle_step ()
{
  constexpr unsigned int nc = dim + 2;
  if (impulse_pending)
  {
    for (unsigned int i = 0; i < mesh.n_owned; ++i)
      for (unsigned int c = 1; c < nc; ++c)
      {
        double &J = impulse[std::size_t (i) * nc + c];
        impulse_received[c - 1] += J;
        J = 0;
      }
    impulse_pending = false;
  }
  // The state the particles see next: the end of this step.
  fv::compute_primitive (mesh, settings, U.data (), W.begin ());
  W.update_ghost_values ();
}

template class CompressibleFV<2>;
template class CompressibleFV<3>;
} // namespace ricochet
