// The Hughes–Winget update of the Jaumann rate against the analytic
// hypoelastic solution in homogeneous simple shear (shared/references/
// formulas.md): sigma12 = G sin(gamma), sigma11 = -sigma22 = G (1 - cos gamma);
// then objectivity: with a superposed rigid rotation Q(t) the stress is
// Q sigma Q^T, and a pure spin changes no stress invariant.
#include <ricochet/material/jaumann_update.h>

#include "test_tools.h"

#include <cmath>

using namespace ricochet;
using ricochet_test::check_close;

namespace
{
const double G = 80e9, lambda = 120e9;

// Simple shear to gamma_end in n steps, in 3D or 2D (plane strain).
template <int dim>
void
shear (const double gamma_end, const unsigned int n, double (&out)[3])
{
  double       s[jaumann::n_stress_components<dim>] = {};
  double       L[dim][dim]                          = {};
  const double dt = 1e-6, rate = gamma_end / (n * dt);
  L[0][1] = rate; // x1' = x1 + gamma x2: L = gamma_dot e1 (x) e2
  for (unsigned int i = 0; i < n; ++i)
    jaumann::update_elastic<double, dim> (s, L, dt, lambda, 2 * G);
  out[0] = s[0];
  out[1] = s[1];
  out[2] = s[3]; // xy is component 3 in 2D and 3D
}
} // namespace

int
main ()
{
  const double gamma = 1.5;
  for (const unsigned int n : {1000u, 4000u})
  {
    double s3[3], s2[3];
    shear<3> (gamma, n, s3);
    shear<2> (gamma, n, s2);
    const std::string tag = " (" + std::to_string (n) + " steps)";
    const double      tol = n == 1000 ? 2e-6 * G : 2e-7 * G;
    check_close ("3D sigma12/G" + tag, s3[2] / G, std::sin (gamma), tol / G);
    check_close (
        "3D sigma11/G" + tag, s3[0] / G, 1 - std::cos (gamma), tol / G);
    check_close (
        "3D sigma22/G" + tag, s3[1] / G, -(1 - std::cos (gamma)), tol / G);
    check_close ("2D sigma12/G" + tag, s2[2] / G, std::sin (gamma), tol / G);
    check_close (
        "2D sigma11/G" + tag, s2[0] / G, 1 - std::cos (gamma), tol / G);
  }

  // Second-order convergence of the increment: error ratio for 4x steps ~ 16.
  {
    double a[3], b[3];
    shear<3> (gamma, 500, a);
    shear<3> (gamma, 2000, b);
    const double ea = std::abs (a[2] / G - std::sin (gamma));
    const double eb = std::abs (b[2] / G - std::sin (gamma));
    check_close ("observed order of sigma12 in the step",
                 std::log (ea / eb) / std::log (4.),
                 2.0,
                 0.1);
  }

  // Superposed rotation about z at rate Omega: L' = W_Q + Q L Q^T with Q
  // evaluated at the midpoint of every step (where the kernel evaluates L).
  {
    const unsigned int n = 4000;
    const double dt = 1e-6, rate = gamma / (n * dt), omega = 2.0 / (n * dt);
    double       s[6] = {};
    for (unsigned int i = 0; i < n; ++i)
    {
      const double th = omega * (i + 0.5) * dt, c = std::cos (th),
                   sn      = std::sin (th);
      const double Q[3][3] = {{c, -sn, 0}, {sn, c, 0}, {0, 0, 1}};
      double       L[3][3] = {{0, -omega, 0}, {omega, 0, 0}, {0, 0, 0}};
      // + Q (rate e1 (x) e2) Q^T = rate (Q e1) (x) (Q e2)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          L[a][b] += rate * Q[a][0] * Q[b][1];
      jaumann::update_elastic<double, 3> (s, L, dt, lambda, 2 * G);
    }
    double ref[3];
    shear<3> (gamma, n, ref);
    const double th = omega * n * dt, c = std::cos (th), sn = std::sin (th);
    // Rotate the unrotated solution: Q sigma Q^T (in-plane part).
    const double xx = c * c * ref[0] - 2 * c * sn * ref[2] + sn * sn * ref[1];
    const double yy = sn * sn * ref[0] + 2 * c * sn * ref[2] + c * c * ref[1];
    const double xy = c * sn * (ref[0] - ref[1]) + (c * c - sn * sn) * ref[2];
    check_close ("rotated sigma11/G", s[0] / G, xx / G, 1e-6);
    check_close ("rotated sigma22/G", s[1] / G, yy / G, 1e-6);
    check_close ("rotated sigma12/G", s[3] / G, xy / G, 1e-6);
    check_close ("rotated sigma13/G (zero)", s[5] / G, 0., 1e-12);
  }

  // A pure spin rotates a general stress: invariants unchanged to round-off
  // (1e5 steps, tolerance 1e-10).
  {
    double s[6]       = {3e8, -1e8, 2e8, 0.5e8, -0.7e8, 1.1e8};
    auto   invariants = [] (const double (&t)[6], double (&I)[3])
    {
      I[0] = t[0] + t[1] + t[2];
      I[1] = t[0] * t[1] + t[1] * t[2] + t[0] * t[2] - t[3] * t[3] -
             t[4] * t[4] - t[5] * t[5];
      I[2] = t[0] * (t[1] * t[2] - t[4] * t[4]) -
             t[3] * (t[3] * t[2] - t[4] * t[5]) +
             t[5] * (t[3] * t[4] - t[1] * t[5]);
    };
    double I0[3], I1[3];
    invariants (s, I0);
    const double L[3][3] = {{0, -3e4, 2e4}, {3e4, 0, -1e4}, {-2e4, 1e4, 0}};
    for (int i = 0; i < 100000; ++i)
      jaumann::update_elastic<double, 3> (s, L, 1e-8, lambda, 2 * G);
    invariants (s, I1);
    check_close ("spin: first invariant (relative)", I1[0] / I0[0], 1., 1e-10);
    check_close ("spin: second invariant (relative)", I1[1] / I0[1], 1., 1e-10);
    check_close ("spin: third invariant (relative)", I1[2] / I0[2], 1., 1e-10);
  }
  return ricochet_test::result ();
}
