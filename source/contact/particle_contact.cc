#include <ricochet/contact/particle_contact.h>
#include <ricochet/contact/penalty_law.h>

#include <deal.II/numerics/rtree.h>

#include <algorithm>
#include <cmath>

namespace ricochet
{
using namespace dealii;

template <int dim>
ParticleContact<dim>::ParticleContact (const ContactParameters &parameters,
                                       const unsigned int       n_particles,
                                       const unsigned int       degree,
                                       MPI_Comm                 comm)
    : parameters (parameters), n_particles (n_particles), comm (comm),
      degree (degree), energy (n_particles),
      areas (n_particles * n_particles, 0.), forces (n_particles * n_particles)
{
  AssertThrow (degree == 1 || degree == 2,
               ExcMessage ("face degree 1 or 2 expected"));
  const FE_Q<dim - 1> face_fe (degree);
  for (const auto &p : face_fe.get_unit_support_points ())
  {
    std::array<unsigned int, 2> ij{{0, 0}};
    for (unsigned int d = 0; d < dim - 1; ++d)
      ij[d] = static_cast<unsigned int> (std::lround (p[d] * degree));
    lexicographic.push_back (ij);
  }
}

template <int dim>
void
ParticleContact<dim>::face_shape (const double *xi,
                                  double       *phi,
                                  double (*grad)[2]) const
{
  // 1D Lagrange polynomials on the equidistant (= Gauss–Lobatto for
  // degree <= 2) points of FE_Q, and their derivatives.
  double L[2][3] = {}, dL[2][3] = {};
  for (unsigned int d = 0; d < dim - 1; ++d)
  {
    const double x = xi[d];
    if (degree == 1)
    {
      L[d][0]  = 1 - x;
      L[d][1]  = x;
      dL[d][0] = -1;
      dL[d][1] = 1;
    }
    else
    {
      L[d][0]  = 2 * (x - 0.5) * (x - 1);
      L[d][1]  = -4 * x * (x - 1);
      L[d][2]  = 2 * x * (x - 0.5);
      dL[d][0] = 4 * x - 3;
      dL[d][1] = -8 * x + 4;
      dL[d][2] = 4 * x - 1;
    }
  }
  for (unsigned int a = 0; a < lexicographic.size (); ++a)
  {
    const unsigned int i = lexicographic[a][0], j = lexicographic[a][1];
    if (dim == 2)
    {
      phi[a]     = L[0][i];
      grad[a][0] = dL[0][i];
    }
    else
    {
      phi[a]     = L[0][i] * L[1][j];
      grad[a][0] = dL[0][i] * L[1][j];
      grad[a][1] = L[0][i] * dL[1][j];
    }
  }
}

template <int dim>
void
ParticleContact<dim>::initialize (const SurfacePoints &surface,
                                  SurfaceFaces       &&surface_faces)
{
  points = &surface;
  faces  = std::move (surface_faces);
  tangential.assign (surface.size (), Tensor<1, dim> ());
  previous.assign (surface.size (), Tensor<1, dim> ());
  previous_damping.assign (surface.size (), Tensor<1, dim> ());
  face_velocity.assign (surface.size (), Tensor<1, dim> ());
  sliding.assign (surface.size (), 0);
  last_kt.assign (surface.size (), 0.);
  record_size = header_size + 2 * faces.nodes_per_face * dim;
}

template <int dim>
typename ParticleContact<dim>::Projection
ParticleContact<dim>::project (const unsigned int f, const Point<dim> &x) const
{
  const double      *record = &shared[std::size_t (f) * record_size];
  const double      *y_a    = record + header_size;
  const unsigned int nn     = faces.nodes_per_face;
  Projection         result;
  Point<dim - 1>     xi;
  for (unsigned int i = 0; i < dim - 1; ++i)
    xi[i] = 0.5;
  Tensor<1, dim> d[2];
  double         phi[9], grad[9][2];
  bool           converged = false;
  for (unsigned int it = 0; it < 12; ++it)
  {
    // Gauss–Newton on |y(xi) - x|^2 over the unit face, clamped to it.
    result.y = Point<dim> ();
    d[0] = d[1] = Tensor<1, dim> ();
    face_shape (&xi[0], phi, grad);
    for (unsigned int a = 0; a < nn; ++a)
      for (unsigned int c = 0; c < dim; ++c)
      {
        result.y[c] += phi[a] * y_a[a * dim + c];
        for (unsigned int i = 0; i < dim - 1; ++i)
          d[i][c] += grad[a][i] * y_a[a * dim + c];
      }
    if (it == 11 || converged)
      break;
    const Point<dim - 1> old_xi = xi;
    const Tensor<1, dim> r      = result.y - x;
    if (dim == 2)
    {
      xi[0] -= (r * d[0]) / (d[0] * d[0]);
      xi[0] = std::clamp (xi[0], 0., 1.);
    }
    else
    {
      const double h00 = d[0] * d[0], h01 = d[0] * d[1], h11 = d[1] * d[1];
      const double g0 = r * d[0], g1 = r * d[1];
      const double det = h00 * h11 - h01 * h01;
      xi[0] -= (h11 * g0 - h01 * g1) / det;
      xi[1] -= (h00 * g1 - h01 * g0) / det;
      xi[0] = std::clamp (xi[0], 0., 1.);
      xi[1] = std::clamp (xi[1], 0., 1.);
    }
    // One more evaluation at the final xi, then stop.
    converged = (xi - old_xi).norm_square () < 1e-24;
  }
  if (dim == 2)
  {
    result.normal[0] = d[0][1];
    result.normal[1] = -d[0][0];
  }
  else
  {
    Tensor<1, 3> a, b;
    for (unsigned int c = 0; c < dim; ++c)
    {
      a[c] = d[0][c];
      b[c] = d[1][dim > 1 ? c : 0];
    }
    const auto n = cross_product_3d (a, b);
    for (unsigned int c = 0; c < dim; ++c)
      result.normal[c] = n[c];
  }
  result.normal *= record[3] / result.normal.norm ();
  for (unsigned int i = 0; i < dim - 1; ++i)
    result.xi[i] = xi[i];
  result.distance2 = (result.y - x).norm_square ();
  return result;
}

template <int dim>
void
ParticleContact<dim>::add_forces (const double *X,
                                  const double *u,
                                  const double *v,
                                  const double  dt,
                                  double       *force,
                                  double       *heat)
{
  const unsigned int np = n_particles;
  const unsigned int nn = faces.nodes_per_face;
  std::fill (forces.begin (), forces.end (), Tensor<1, dim> ());
  std::fill (areas.begin (), areas.end (), 0.);
  std::fill (energy.stored.begin (), energy.stored.end (), 0.);
  deepest = 0;
  active.clear ();

  // 1. Bounding boxes of the particles' surfaces (stored as -min, max so
  // that one MPI max reduces both).
  boxes.assign (np * 2 * dim, -std::numeric_limits<double>::max ());
  for (unsigned int f = 0; f < faces.size (); ++f)
  {
    double *box = &boxes[faces.particle[f] * 2 * dim];
    for (unsigned int a = 0; a < nn; ++a)
      for (unsigned int c = 0; c < dim; ++c)
      {
        const unsigned int i = faces.dof_index[(f * nn + a) * dim + c];
        const double       x = X[i] + u[i];
        box[c]               = std::max (box[c], -x);
        box[dim + c]         = std::max (box[dim + c], x);
      }
  }
  Utilities::MPI::max (boxes, comm, boxes);

  // 2. Pairs whose boxes, widened by the largest face, overlap.
  const double margin = faces.max_size;
  pairs.clear ();
  overlap.clear ();
  for (unsigned int p = 0; p < np; ++p)
    for (unsigned int q = p + 1; q < np; ++q)
    {
      Point<dim> low, high;
      bool       separate = false;
      for (unsigned int c = 0; c < dim; ++c)
      {
        low[c] = std::max (-boxes[p * 2 * dim + c], -boxes[q * 2 * dim + c]) -
                 margin;
        high[c] = std::min (boxes[p * 2 * dim + dim + c],
                            boxes[q * 2 * dim + dim + c]) +
                  margin;
        separate = separate || low[c] > high[c];
      }
      if (!separate)
      {
        pairs.emplace_back (p, q);
        overlap.emplace_back (std::make_pair (low, high));
      }
    }

  // 3. The faces a rank's points can touch, and only those, go to it.
  exchange_faces (X, u, v);
  const unsigned int n_shared = shared.size () / record_size;
  // Per shared face: its nodal reactions, then (with heat) its nodal heat.
  const std::size_t stride = nn * dim + (heat != nullptr ? nn : 0);
  reaction.assign (std::size_t (n_shared) * stride, 0.);

  // 4. R-tree of the shared faces' bounding boxes (widened by the margin).
  leaves.clear ();
  if (n_shared > 0)
    for (unsigned int f = 0; f < n_shared; ++f)
    {
      const double *y = &shared[std::size_t (f) * record_size + header_size];
      Point<dim>    low, high;
      for (unsigned int c = 0; c < dim; ++c)
        low[c] = high[c] = y[c];
      for (unsigned int a = 1; a < nn; ++a)
        for (unsigned int c = 0; c < dim; ++c)
        {
          low[c]  = std::min (low[c], y[a * dim + c]);
          high[c] = std::max (high[c], y[a * dim + c]);
        }
      // Widened by half the face's own size: catches points over the face
      // and points that have penetrated it.
      BoundingBox<dim> box (std::make_pair (low, high));
      box.extend (0.5 * low.distance (high));
      leaves.emplace_back (box, f);
    }
  const auto tree = pack_rtree (leaves);

  // 5. Every local surface point near a pair: closest face of the partner.
  const unsigned int npf = points->nodes_per_face;
  for (unsigned int q = 0; q < points->size (); ++q)
  {
    const unsigned int  p  = points->particle[q];
    const unsigned int *id = &points->dof_index[std::size_t (q) * npf * dim];
    const double       *N  = &points->shape[std::size_t (q) * npf];
    // (Its position from step 3.)
    const Point<dim> &x = point_position[q];
    Tensor<1, dim>    vq;
    for (unsigned int a = 0; a < npf; ++a)
      for (unsigned int c = 0; c < dim; ++c)
        vq[c] += N[a] * v[id[a * dim + c]];
    const double w = points->weight[q];

    // Only points inside the overlap box of a pair of their particle can
    // touch; the others only finish the work of a contact that just ended.
    bool candidate = false;
    for (unsigned int k = 0; k < pairs.size () && !candidate; ++k)
      candidate = (pairs[k].first == p || pairs[k].second == p) &&
                  overlap[k].point_inside (x);
    if (!candidate && previous[q].norm_square () == 0 &&
        previous_damping[q].norm_square () == 0)
      continue;

    int        best = -1;
    Projection closest;
    if (candidate && n_shared > 0)
    {
      hits.clear ();
      tree.query (boost::geometry::index::intersects (x),
                  std::back_inserter (hits));
      for (const auto &hit : hits)
      {
        const unsigned int f     = hit.second;
        const unsigned int other = shared[std::size_t (f) * record_size];
        if (other == p)
          continue;
        const auto projection = project (f, x);
        if (best < 0 || projection.distance2 < closest.distance2)
        {
          best    = f;
          closest = projection;
        }
      }
    }
    Tensor<1, dim>       t, damping;
    unsigned int         other       = p;
    double              *face_record = nullptr;
    const Tensor<1, dim> tau_old     = tangential[q];
    double               phi[9]      = {};
    bool                 touching    = false;
    if (best >= 0)
    {
      face_record      = &shared[std::size_t (best) * record_size];
      other            = face_record[0];
      const double gap = (x - closest.y) * closest.normal;
      // A penetrated point lies on the normal through its closest point
      // (|x - y| = |gap|). A point merely behind the plane of a face whose
      // projection was clamped to the face's edge is not inside the body:
      // accepting it gave spurious forces once bodies separated by less
      // than a face size.
      if (gap < 0 && closest.distance2 < margin * margin &&
          closest.distance2 <= (1 + 1e-3) * gap * gap)
      {
        // Velocity of the face at the projection.
        Tensor<1, dim> vf;
        Point<dim - 1> xi;
        for (unsigned int i = 0; i < dim - 1; ++i)
          xi[i] = closest.xi[i];
        const double *vel = face_record + header_size + nn * dim;
        double        grad[9][2];
        face_shape (&xi[0], phi, grad);
        for (unsigned int a = 0; a < nn; ++a)
          for (unsigned int c = 0; c < dim; ++c)
            vf[c] += phi[a] * vel[a * dim + c];
        face_velocity[q] = vf;
        // Two passes (each surface against the other): half the stiffness,
        // and half the damping of the two surface layers' relative motion
        // (reduced mass per area, spring 2k of both passes).
        const double k  = 0.25 * (points->stiffness[q] + face_record[4]);
        const double mp = points->mass_per_area[q], mf = face_record[5];
        const double c = 0.5 * normal_damping (parameters.normal_damping_ratio,
                                               2 * k,
                                               mp * mf / (mp + mf));
        double       energy = 0, damping_pressure = 0;
        t          = penalty_traction<dim> (parameters,
                                   k,
                                   c,
                                   gap,
                                   closest.normal,
                                   vq - vf,
                                   dt,
                                   tangential[q],
                                   sliding[q],
                                   energy,
                                   damping_pressure);
        damping    = damping_pressure * closest.normal;
        last_kt[q] = parameters.tangential_penalty_ratio * k;
        touching   = true;
        this->energy.stored[p] += w * energy;
        areas[p * np + other] += 0.5 * w;
        areas[other * np + p] += 0.5 * w;
        deepest = std::max (deepest, -gap);
        record_contact_point (active, p, other, x, gap, t, closest.normal, 2.);
        // Reaction on the face's nodes at the projection; work on both.
        double *r = &reaction[std::size_t (best) * stride];
        for (unsigned int a = 0; a < nn; ++a)
          for (unsigned int c = 0; c < dim; ++c)
            r[a * dim + c] -= phi[a] * w * t[c];
        this->energy.absorbed[other] += 0.5 * dt * w * ((t + previous[q]) * vf);
      }
    }
    if (t.norm_square () == 0)
    {
      tangential[q] = Tensor<1, dim> ();
      sliding[q]    = 0;
    }
    if (heat != nullptr &&
        tau_old.norm_square () + tangential[q].norm_square () > 0)
    {
      // Split by the particles' weights; the partner's share goes to the
      // face's nodes at the projection (with the reaction; a contact that
      // just ended puts all of its spring's energy into this particle).
      const double h =
          w *
          friction_heat<dim> (
              tangential[q], tau_old, vq - face_velocity[q], dt, last_kt[q]);
      const double wp = heat_weight.empty () ? 1. : heat_weight[p];
      const double wo = heat_weight.empty () ? 1. : heat_weight[other];
      const double own =
          touching && other != p ? (wp + wo > 0 ? wp / (wp + wo) : 0.5) : 1.;
      for (unsigned int a = 0; a < npf; ++a)
        heat[id[a * dim]] += N[a] * own * h;
      if (own < 1)
      {
        double *r = &reaction[std::size_t (best) * stride + nn * dim];
        for (unsigned int a = 0; a < nn; ++a)
          r[a] += phi[a] * (1 - own) * h;
      }
    }
    // Work taken out of the point's particle (trapezoidal rule); the
    // damper's share is booked on the point's particle.
    this->energy.absorbed[p] -= 0.5 * dt * w * ((t + previous[q]) * vq);
    // (The face's velocity at the projection is that of the last contact
    // when this step has none.)
    this->energy.damping[p] -=
        0.5 * dt * w *
        ((damping + previous_damping[q]) * (vq - face_velocity[q]));
    previous[q]         = t;
    previous_damping[q] = damping;
    if (t.norm_square () == 0)
      continue;
    forces[p * np + other] += w * t;
    forces[other * np + p] -= w * t;
    for (unsigned int a = 0; a < npf; ++a)
      for (unsigned int c = 0; c < dim; ++c)
        force[id[a * dim + c]] += N[a] * w * t[c];
  }

  // 6. Reactions back to the ranks that own the faces.
  return_reactions (stride, force, heat);
}

template class ParticleContact<2>;
template class ParticleContact<3>;
} // namespace ricochet
