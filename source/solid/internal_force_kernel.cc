// Compiled with RICOCHET_KERNEL_FLAGS (-O3 -march=native): see CMakeLists.txt.
#include <ricochet/material/flow_curve.h>
#include <ricochet/material/jaumann_update.h>
#include <ricochet/solid/internal_force_kernel.h>

#include <cstring>
#include <limits>
#include <stdexcept>

namespace ricochet
{
namespace kernel
{
namespace
{
constexpr unsigned int W = simd_width;
// A batch of W doubles, one per cell; GCC lowers it to the widest
// vector registers of the target (AVX-512: one, AVX2: two).
typedef double Batch __attribute__ ((vector_size (W * sizeof (double))));

inline Batch
load (const double *p)
{
  Batch r;
  std::memcpy (&r, p, sizeof (Batch));
  return r;
}

inline void
store (double *p, const Batch &x)
{
  std::memcpy (p, &x, sizeof (Batch));
}

inline Batch
splat (const double x)
{
  return Batch{} + x;
}

/// Cofactor matrix cof(F) = det(F) F^{-T}; returns det(F).
inline Batch
cofactor (const Batch (&F)[2][2], Batch (&C)[2][2])
{
  C[0][0] = F[1][1];
  C[0][1] = -F[1][0];
  C[1][0] = -F[0][1];
  C[1][1] = F[0][0];
  return F[0][0] * F[1][1] - F[0][1] * F[1][0];
}

inline Batch
cofactor (const Batch (&F)[3][3], Batch (&C)[3][3])
{
  C[0][0] = F[1][1] * F[2][2] - F[1][2] * F[2][1];
  C[0][1] = F[1][2] * F[2][0] - F[1][0] * F[2][2];
  C[0][2] = F[1][0] * F[2][1] - F[1][1] * F[2][0];
  C[1][0] = F[0][2] * F[2][1] - F[0][1] * F[2][2];
  C[1][1] = F[0][0] * F[2][2] - F[0][2] * F[2][0];
  C[1][2] = F[0][1] * F[2][0] - F[0][0] * F[2][1];
  C[2][0] = F[0][1] * F[1][2] - F[0][2] * F[1][1];
  C[2][1] = F[0][2] * F[1][0] - F[0][0] * F[1][2];
  C[2][2] = F[0][0] * F[1][1] - F[0][1] * F[1][0];
  return F[0][0] * C[0][0] + F[0][1] * C[0][1] + F[0][2] * C[0][2];
}

/// The in-plane (dim x dim) part of the symmetric stress.
inline void
full_stress (const Batch (&s)[4], Batch (&S)[2][2])
{
  S[0][0] = s[0];
  S[1][1] = s[1];
  S[0][1] = S[1][0] = s[3];
}

inline void
full_stress (const Batch (&s)[6], Batch (&S)[3][3])
{
  S[0][0] = s[0];
  S[1][1] = s[1];
  S[2][2] = s[2];
  S[0][1] = S[1][0] = s[3];
  S[1][2] = S[2][1] = s[4];
  S[0][2] = S[2][0] = s[5];
}

// One batch of W cells; Average (mean dilatation), Plastic (radial
// return) and Axi (axisymmetric hoop terms, 2D only) are compile-time so
// that the plain elastic path carries no trace of them.
template <int dim, int nn, int nq, bool Average, bool Plastic, bool Axi>
inline void
batch_forces (const ElementData  &data,
              const unsigned int  b,
              const double       *u,
              const double       *v,
              const Batch        &dt,
              const Batch        &half_dt,
              double             *stress,
              const PlasticState &plastic_state,
              double             *force,
              const PointOutput  &output,
              Batch              &min_det)
{
  constexpr int       ns    = jaumann::n_stress_components<dim>;
  constexpr int       ndof  = dim * nn;
  const double       *grads = data.shape_gradients.data ();
  const unsigned int *idx   = &data.dof_index[std::size_t (b) * ndof * W];
  Batch               ue[dim][nn], ve[dim][nn], fe[dim][nn];
  for (int c = 0; c < dim; ++c)
    for (int a = 0; a < nn; ++a)
    {
      const unsigned int *id = idx + (c * nn + a) * W;
      double              tu[W], tv[W];
      for (unsigned int l = 0; l < W; ++l)
      {
        tu[l] = u[id[l]];
        tv[l] = v[id[l]];
      }
      ue[c][a] = load (tu);
      ve[c][a] = load (tv);
      fe[c][a] = Batch{};
    }
  const Batch    lambda  = load (&data.lambda[std::size_t (b) * W]);
  const Batch    two_mu  = load (&data.two_mu[std::size_t (b) * W]);
  constexpr bool plastic = Plastic;
  constexpr bool average = Average;
  static_assert (!Axi || dim == 2, "axisymmetric bodies are 2D");

  // Axisymmetric: the radial displacement and velocity at q (component 1 =
  // radius) over the reference radius Y give the hoop stretch
  // F_hoop = 1 + u_r / Y and its rate.
  auto hoop = [&] (const int q, Batch &F_hoop, Batch &L_hoop, Batch &det_h)
  {
    const double *N  = data.shape_values.data () + q * nn;
    Batch         ur = Batch{}, vr = Batch{};
    const Batch   inv_y =
        load (&data.inverse_radius[(std::size_t (b) * nq + q) * W]);
    for (int a = 0; a < nn; ++a)
    {
      ur += ue[dim - 1][a] * N[a];
      vr += ve[dim - 1][a] * N[a];
    }
    F_hoop            = 1.0 + ur * inv_y;
    const Batch rate  = vr * inv_y;
    const Batch F_mid = F_hoop - half_dt * rate;
    L_hoop            = rate / F_mid;
    det_h *= F_mid;
  };

  // Kinematics at quadrature point q: F = I + Grad u (t_{n+1}),
  // Fdot = Grad v (t_{n+1/2}), L = Fdot F_h^{-1} with the midpoint
  // F_h = F - dt/2 Fdot. Returns det F_h.
  auto kinematics = [&] (const int q,
                         Batch (&F)[dim][dim],
                         Batch (&L)[dim][dim],
                         Batch &F_hoop,
                         Batch &L_hoop)
  {
    const double *g = grads + q * nn * dim;
    // Reference gradients G = sum_a x_a (x) dN_a/dxi.
    Batch Gu[dim][dim] = {}, Gv[dim][dim] = {};
    for (int a = 0; a < nn; ++a)
      for (int k = 0; k < dim; ++k)
      {
        const double gk = g[a * dim + k];
        for (int c = 0; c < dim; ++c)
        {
          Gu[c][k] += ue[c][a] * gk;
          Gv[c][k] += ve[c][a] * gk;
        }
      }
    const std::size_t qp   = std::size_t (b) * nq + q;
    const double     *jinv = &data.inverse_jacobian[qp * dim * dim * W];
    Batch             K[dim][dim];
    for (int k = 0; k < dim; ++k)
      for (int i = 0; i < dim; ++i)
        K[k][i] = load (jinv + (k * dim + i) * W);

    Batch Fd[dim][dim], Fh[dim][dim];
    for (int c = 0; c < dim; ++c)
      for (int i = 0; i < dim; ++i)
      {
        Batch h = Batch{}, hd = Batch{};
        for (int k = 0; k < dim; ++k)
        {
          h += Gu[c][k] * K[k][i];
          hd += Gv[c][k] * K[k][i];
        }
        F[c][i]  = h + (c == i ? 1.0 : 0.0);
        Fd[c][i] = hd;
        Fh[c][i] = F[c][i] - half_dt * hd;
      }

    // L = Fdot cof(F_h)^T / det F_h.
    Batch       Ch[dim][dim];
    Batch       det_h     = cofactor (Fh, Ch);
    const Batch inv_det_h = 1.0 / det_h;
    for (int c = 0; c < dim; ++c)
      for (int j = 0; j < dim; ++j)
      {
        Batch sum = Batch{};
        for (int i = 0; i < dim; ++i)
          sum += Fd[c][i] * Ch[j][i];
        L[c][j] = sum * inv_det_h;
      }
    if (Axi)
      hoop (q, F_hoop, L_hoop, det_h);
    return det_h;
  };

  // Stress update at q (with the volumetric correction bulk_dt (mean
  // trace - tr L) where mean dilatation is on), radial return of plastic
  // lanes, and the nodal forces of q.
  auto stress_and_forces = [&] (const int q,
                                const Batch (&F)[dim][dim],
                                const Batch (&L)[dim][dim],
                                const Batch &F_hoop,
                                const Batch &L_hoop,
                                const Batch &bulk_dt,
                                const Batch &mean_trace)
  {
    const double     *g    = grads + q * nn * dim;
    const std::size_t qp   = std::size_t (b) * nq + q;
    const double     *jinv = &data.inverse_jacobian[qp * dim * dim * W];

    double *sp = stress + qp * ns * W;
    Batch   s[ns];
    for (int i = 0; i < ns; ++i)
      s[i] = load (sp + i * W);
    if constexpr (Axi)
      jaumann::update_elastic_axisymmetric (s, L, L_hoop, dt, lambda, two_mu);
    else
      jaumann::update_elastic<Batch, dim> (s, L, dt, lambda, two_mu);
    if (average)
    {
      // The volumetric increment with the cell-average rate; isotropic,
      // so it commutes with the rotation of the update.
      Batch trace = Axi ? L_hoop : Batch{};
      for (int c = 0; c < dim; ++c)
        trace += L[c][c];
      const Batch correction = bulk_dt * (mean_trace - trace);
      for (int i = 0; i < 3; ++i)
        s[i] += correction;
    }

    // P = J sigma F^{-T} = sigma cof(F); T = jxw P K^T. Axisymmetric:
    // J = det(F_plane) F_hoop, so the in-plane P carries F_hoop, and the
    // hoop stress adds det(F_plane) sigma_hoop N_a / Y to the radial force.
    Batch       C[dim][dim], S[dim][dim];
    const Batch det_plane = cofactor (F, C);
    const Batch det       = Axi ? det_plane * F_hoop : det_plane;
    min_det               = det < min_det ? det : min_det;
    if (output.det != nullptr)
      store (output.det + qp * W, det);
    const Batch jxw_ref = load (&data.jxw[qp * W]);
    const Batch jxw     = Axi ? jxw_ref * F_hoop : jxw_ref;

    if (plastic)
    {
      // Trial von Mises stress of all lanes at once; the radial return
      // (lane by lane: general flow curves do not vectorise) only where it
      // exceeds the current flow stress (+inf in elastic lanes).
      const Batch mean = (s[0] + s[1] + s[2]) * (1.0 / 3.0);
      Batch       ss   = Batch{};
      for (int i = 0; i < ns; ++i)
      {
        const Batch d = i < 3 ? s[i] - mean : s[i];
        ss += (i < 3 ? 1.0 : 2.0) * d * d;
      }
      double     *yield = plastic_state.flow_stress + qp * W;
      const Batch limit = load (yield);
      const auto  over  = 1.5 * ss > limit * limit;
      bool        any   = false;
      for (unsigned int l = 0; l < W; ++l)
        any = any || over[l];
      if (any)
      {
        double sv[ns][W], jv[W];
        for (int i = 0; i < ns; ++i)
          store (sv[i], s[i]);
        store (jv, jxw_ref * det);
        const double *mu2 = &data.two_mu[std::size_t (b) * W];
        for (unsigned int l = 0; l < data.n_lanes[b]; ++l)
        {
          const int curve = data.flow_curve[std::size_t (b) * W + l];
          if (!over[l] || curve < 0)
            continue;
          double sigma[ns];
          for (int i = 0; i < ns; ++i)
            sigma[i] = sv[i][l];
          double      &strain = plastic_state.strain[qp * W + l];
          const double scale =
              plastic_state.softening == nullptr
                  ? 1.
                  : plastic_state.softening[std::size_t (b) * W + l];
          const double work = j2::radial_return<ns> (
              sigma, strain, 0.5 * mu2[l], data.flow_curves[curve], scale);
          if (work > 0)
          {
            for (int i = 0; i < ns; ++i)
              sv[i][l] = sigma[i];
            plastic_state.work[std::size_t (b) * W + l] += work * jv[l];
            yield[l] = scale * data.flow_curves[curve].flow_stress (strain);
          }
        }
        for (int i = 0; i < ns; ++i)
          s[i] = load (sv[i]);
      }
    }
    for (int i = 0; i < ns; ++i)
      store (sp + i * W, s[i]);

    Batch K[dim][dim];
    for (int k = 0; k < dim; ++k)
      for (int i = 0; i < dim; ++i)
        K[k][i] = load (jinv + (k * dim + i) * W);
    full_stress (s, S);
    Batch T[dim][dim];
    for (int c = 0; c < dim; ++c)
    {
      Batch P[dim];
      for (int i = 0; i < dim; ++i)
      {
        Batch sum = Batch{};
        for (int j = 0; j < dim; ++j)
          sum += S[c][j] * C[j][i];
        P[i] = sum * jxw;
      }
      for (int k = 0; k < dim; ++k)
      {
        Batch sum = Batch{};
        for (int i = 0; i < dim; ++i)
          sum += P[i] * K[k][i];
        T[c][k] = sum;
      }
    }
    for (int a = 0; a < nn; ++a)
      for (int k = 0; k < dim; ++k)
      {
        const double gk = g[a * dim + k];
        for (int c = 0; c < dim; ++c)
          fe[c][a] -= T[c][k] * gk;
      }
    if (Axi)
    {
      const double *N = data.shape_values.data () + q * nn;
      const Batch   hoop_force =
          jxw_ref * s[2] * det_plane * load (&data.inverse_radius[qp * W]);
      for (int a = 0; a < nn; ++a)
        fe[dim - 1][a] -= hoop_force * N[a];
    }
  };

  if (!average)
    // One pass (the common, fastest path).
    for (int q = 0; q < nq; ++q)
    {
      Batch F[dim][dim], L[dim][dim], F_hoop, L_hoop;
      kinematics (q, F, L, F_hoop, L_hoop);
      stress_and_forces (q, F, L, F_hoop, L_hoop, Batch{}, Batch{});
    }
  else
  {
    // Two passes: the cell average of tr L over the midpoint volume
    // first (mean dilatation), then the stresses.
    Batch F[nq][dim][dim], L[nq][dim][dim], F_hoop[nq], L_hoop[nq];
    Batch volume = Batch{}, dilatation = Batch{};
    for (int q = 0; q < nq; ++q)
    {
      const Batch det_h = kinematics (q, F[q], L[q], F_hoop[q], L_hoop[q]);
      Batch       trace = Axi ? L_hoop[q] : Batch{};
      for (int c = 0; c < dim; ++c)
        trace += L[q][c][c];
      const Batch w = load (&data.jxw[(std::size_t (b) * nq + q) * W]) * det_h;
      volume += w;
      dilatation += w * trace;
    }
    // Padding lanes have zero volume.
    const Batch mean_trace =
        dilatation / (volume == 0 ? Batch{} + 1.0 : volume);
    const Batch bulk_dt = (lambda + two_mu * (1.0 / 3.0)) * dt *
                          load (&data.mean_dilatation[std::size_t (b) * W]);
    for (int q = 0; q < nq; ++q)
      stress_and_forces (
          q, F[q], L[q], F_hoop[q], L_hoop[q], bulk_dt, mean_trace);
  }

  const unsigned int n_lanes = data.n_lanes[b];
  for (int c = 0; c < dim; ++c)
    for (int a = 0; a < nn; ++a)
    {
      const unsigned int *id = idx + (c * nn + a) * W;
      double              tf[W];
      store (tf, fe[c][a]);
      for (unsigned int l = 0; l < n_lanes; ++l)
        force[id[l]] += tf[l];
    }
}

template <int dim, int nn, int nq, bool Axi>
double
add_internal_forces_impl (const ElementData  &data,
                          const double       *u,
                          const double       *v,
                          const double        dt_scalar,
                          double             *stress,
                          const PlasticState &plastic_state,
                          double             *force,
                          const PointOutput  &output)
{
  // One instantiation per variant, each free of the others' work.
  static constexpr decltype (&batch_forces<dim, nn, nq, false, false, Axi>)
              variants[2][2] = {{&batch_forces<dim, nn, nq, false, false, Axi>,
                                 &batch_forces<dim, nn, nq, false, true, Axi>},
                                {&batch_forces<dim, nn, nq, true, false, Axi>,
                                 &batch_forces<dim, nn, nq, true, true, Axi>}};
  const Batch dt             = splat (dt_scalar);
  const Batch half_dt        = splat (0.5 * dt_scalar);
  Batch       min_det        = splat (std::numeric_limits<double>::max ());
  const unsigned char *active =
      data.batch_active.empty () ? nullptr : data.batch_active.data ();
  for (unsigned int b = 0; b < data.n_batches; ++b)
  {
    if (active && !active[b])
      continue;
    // The batch's variant: [mean dilatation][plastic].
    variants[data.batch_mean_dilatation[b]][data.batch_plastic[b]](
        data,
        b,
        u,
        v,
        dt,
        half_dt,
        stress,
        plastic_state,
        force,
        output,
        min_det);
  }

  double result = std::numeric_limits<double>::max ();
  for (unsigned int l = 0; l < W; ++l)
    result = min_det[l] < result ? min_det[l] : result;
  return result;
}
} // namespace

double
add_internal_forces (const ElementData  &data,
                     const double       *u,
                     const double       *v,
                     const double        dt,
                     double             *stress,
                     const PlasticState &plastic_state,
                     double             *force,
                     const PointOutput  &output)
{
  const unsigned int key =
      100 * data.axisymmetric + 10 * data.dim + data.degree;
  switch (key)
  {
  case 21:
    return add_internal_forces_impl<2, 4, 4, false> (
        data, u, v, dt, stress, plastic_state, force, output);
  case 22:
    return add_internal_forces_impl<2, 9, 9, false> (
        data, u, v, dt, stress, plastic_state, force, output);
  case 121:
    return add_internal_forces_impl<2, 4, 4, true> (
        data, u, v, dt, stress, plastic_state, force, output);
  case 122:
    return add_internal_forces_impl<2, 9, 9, true> (
        data, u, v, dt, stress, plastic_state, force, output);
  case 31:
    return add_internal_forces_impl<3, 8, 8, false> (
        data, u, v, dt, stress, plastic_state, force, output);
  case 32:
    return add_internal_forces_impl<3, 27, 27, false> (
        data, u, v, dt, stress, plastic_state, force, output);
  default:
    throw std::invalid_argument (
        "add_internal_forces: dimension 2 (plane strain or axisymmetric) or "
        "3 (not axisymmetric) and degree 1 or 2 expected");
  }
}
} // namespace kernel
} // namespace ricochet
