#ifndef ricochet_dem_contact_law_h
#define ricochet_dem_contact_law_h

#include <algorithm>
#include <cmath>

namespace ricochet::dem
{
/**
 * Normal contact laws of rigid particles (issue 31): the particles do not
 * deform; their overlap delta stands for the deformation of the contact.
 *  - hertz: F = 4/3 E* sqrt(R*) delta^{3/2} (Johnson 1985, ch. 4) with the
 *    normal damping of seed 002's Table 1, F_d = -c_n sqrt(8 m* E*
 *    sqrt(R* delta)) v_n, c_n set by the restitution coefficient
 *    (damping_for_restitution);
 *  - thornton: elastic - perfectly plastic (Thornton 1997, J. Appl. Mech.
 *    64:383): Hertz up to the yield pressure p_y, then F = F_y + pi p_y R*
 *    (delta - delta_y); unloading and reloading below the largest force
 *    follow Hertz with the enlarged radius R_p and the permanent overlap
 *    delta_p.
 */
enum class NormalLaw
{
  hertz,
  thornton
};

/// The effective properties of one contact (a particle pair or a particle
/// and a wall), computed when the contact starts.
struct PairProperties
{
  NormalLaw law     = NormalLaw::hertz;
  double    E_star  = 0; ///< 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2
  double    m_star  = 0; ///< 1/m* = 1/m1 + 1/m2
  double    R_star  = 0; ///< of the contact (ellipsoids: 1/(2 sqrt(A* B*)))
  double    damping = 0; ///< c_n of Table 1 (hertz)
  double    yield_pressure  = 0; ///< p_y (thornton), > 0
  double    static_friction = 0, dynamic_friction = 0;
  /// delta_t,max / delta_n = mu_s (2 - nu) / (2 (1 - nu)) (Table 1).
  double slip_ratio = 0;
  /// 1/G* = (2 - nu1)/(4 G1) + (2 - nu2)/(4 G2) (Mindlin-Deresiewicz).
  double G_star = 0;
  /// Rolling-friction lever arm mu_r d [m] (seed 001).
  double rolling_arm = 0;
};

/// The history of a normal contact (Thornton: the largest load so far).
struct NormalHistory
{
  double delta_max = 0, force_max = 0;
  /// Once yielded: the unloading radius and the permanent overlap.
  double R_p = 0, delta_p = 0;
  bool   plastic = false;
};

/// Hertz elastic force 4/3 E* sqrt(R) delta^{3/2}.
inline double
hertz_force (const double E_star, const double R, const double delta)
{
  return delta > 0 ? 4. / 3. * E_star * std::sqrt (R * delta) * delta : 0.;
}

/// Hertz elastic energy 8/15 E* sqrt(R) delta^{5/2}.
inline double
hertz_energy (const double E_star, const double R, const double delta)
{
  return delta > 0 ? 8. / 15. * E_star * std::sqrt (R * delta) * delta * delta
                   : 0.;
}

/// The viscous part of the normal force: c_n (8 m* E* sqrt(R delta))^{1/2}
/// delta_dot (seed 002's Table 1), from root = sqrt(R delta).
inline double
normal_damping_force (const PairProperties &pair,
                      const double          root,
                      const double          delta_dot)
{
  return pair.damping > 0
             ? pair.damping *
                   std::sqrt (8. * pair.m_star * pair.E_star * root) * delta_dot
             : 0.;
}

/// normal_force() of Hertz's law (inline, for the contact loop): one root
/// sqrt(R delta) serves the force, the stiffness and the damping.
inline double
hertz_normal_force (const PairProperties &pair,
                    const double          delta,
                    const double          delta_dot,
                    double               &stiffness,
                    double               &elastic)
{
  if (delta <= 0)
  {
    stiffness = elastic = 0;
    return 0;
  }
  const double root = std::sqrt (pair.R_star * delta);
  stiffness         = 2. * pair.E_star * root;
  elastic           = 4. / 3. * pair.E_star * root * delta;
  return std::max (0., elastic + normal_damping_force (pair, root, delta_dot));
}

/**
 * The normal force of a contact at overlap delta (> 0) and overlap rate
 * delta_dot (> 0 approaching): elastic (or elastic-plastic) part plus the
 * damping, never tensile. `stiffness` returns dF/ddelta for the stable
 * step and `elastic` the force without its damping (the f_cn of Table 1,
 * which sets the friction limit); `history` is updated (Thornton).
 */
double
normal_force (NormalLaw             law,
              const PairProperties &pair,
              double                delta,
              double                delta_dot,
              NormalHistory        &history,
              double               &stiffness,
              double               &elastic);

/// The elastic energy held in a contact now (Hertz; Thornton: of its
/// unloading curve).
double
normal_stored_energy (NormalLaw             law,
                      const PairProperties &pair,
                      double                delta,
                      const NormalHistory  &history);

/**
 * The damping coefficient c_n of Table 1's normal damping that gives the
 * coefficient of restitution e in [0, 1] for Hertz's law. The law is
 * self-similar: with delta = delta_0 x and t = (delta_0 / v) s, delta_0 =
 * (15 m* v^2 / (16 E* sqrt(R*)))^{2/5}, the impact obeys x'' = -5/4
 * x^{3/2} - 2 sqrt(15/8) c_n x^{1/4} x' (force never tensile), x(0) = 0,
 * x'(0) = 1, whatever v, m*, E* and R*; e = -x' at separation. This
 * function integrates that equation and inverts e(c_n) by bisection (to
 * 1e-10 in e): the restitution set is the restitution of every binary
 * impact, at every speed. Tsuji's closed form c_n = sqrt(5/6) |ln e| /
 * sqrt(ln^2 e + pi^2) (of a linear spring) is within 2 % of it.
 */
double
damping_for_restitution (double e);

/// The restitution of the self-similar impact above for a given c_n.
double
restitution_for_damping (double c_n);

/**
 * Thornton's (1997) closed form for the restitution of his law at impact
 * speed v above the yield speed V_y = (pi / (2 E*))^2 (8 pi R*^3 p_y^5 /
 * (15 m*))^{1/2}; 1 below it.
 */
double
thornton_restitution (const PairProperties &pair, double v);

/// Thornton's yield speed V_y.
double
thornton_yield_speed (const PairProperties &pair);
} // namespace ricochet::dem

#endif
