#ifndef ricochet_fluid_mesh_motion_h
#define ricochet_fluid_mesh_motion_h

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace ricochet
{
/**
 * Gap closure: the gap at a point between the two nearest of n bodies, the
 * sum of the two smallest distances distance(b) from the point to body b's
 * surface (b < n); infinity with fewer than two bodies.
 */
template <typename Distance>
double
two_nearest_gap (const unsigned int n, const Distance &distance)
{
  double first = std::numeric_limits<double>::infinity (), second = first;
  for (unsigned int b = 0; b < n; ++b)
  {
    const double d = distance (b);
    if (d < first)
    {
      second = first;
      first  = d;
    }
    else if (d < second)
      second = d;
  }
  return first + second;
}

/**
 * Gap closure's view of bodies: the gas keeps the spheres (centers[b] +
 * offsets[b], radii[b]) at least minimum_gap apart. Pairs closer than that
 * are pushed apart symmetrically along the line of their centres (half the
 * shortfall each, into `offsets`, which start at zero); four sweeps settle
 * several bodies. The one algorithm of Gas/Mesh motion and of the
 * coupling (every rank computes the same).
 */
template <int dim>
void
hold_spheres_apart (const std::vector<dealii::Point<dim>> &centers,
                    const std::vector<double>             &radii,
                    const double                           minimum_gap,
                    std::vector<dealii::Tensor<1, dim>>   &offsets)
{
  const unsigned int n = centers.size ();
  for (unsigned int sweep = 0; sweep < 4; ++sweep)
    for (unsigned int p = 0; p < n; ++p)
      for (unsigned int q = p + 1; q < n; ++q)
      {
        dealii::Tensor<1, dim> e =
            (centers[q] + offsets[q]) - (centers[p] + offsets[p]);
        const double distance  = e.norm ();
        const double shortfall = minimum_gap - (distance - radii[p] - radii[q]);
        if (shortfall <= 0 || distance == 0)
          continue;
        e /= distance;
        offsets[p] -= 0.5 * shortfall * e;
        offsets[q] += 0.5 * shortfall * e;
      }
}

/**
 * Prescribed motion of the gas mesh's vertices (ALE with a fixed topology,
 * issue 14): positions x(X, t) of every vertex from its reference position
 * X. Types (subsection Gas/Mesh motion):
 *  - none: the mesh stays fixed;
 *  - function: x = X + d(X, t) for every vertex, d a vector expression of
 *    x, y (, z) and t (boundary vertices move too: keep d tangential or
 *    zero on walls that should not move, e.g. a piston is the end wall of a
 *    channel stretched by d = (x / L) X_p(t));
 *  - random: a verification motion: every vertex off the boundary moves by
 *    a h (sin(omega t + phi) - sin(phi)) per component, h the smallest cell
 *    size at the vertex and phi a phase hashed from X, so that all ranks
 *    agree without communication.
 *  - rigid body: one or more bodies (holes of the gas mesh) translate by
 *    d_b(t) and turn by theta_b(t) about their moving centres; the vertices
 *    within the 'Rigid radius' of a centre move with that body (the cells
 *    around it keep their shape), those beyond every 'Blend radius' stay,
 *    and between the two the rigid displacement is blended out with a C1
 *    smoothstep weight w_b of the distance: x = X + sum_b w_b (x_b(X) - X)
 *    / max(1, sum_b w_b). A boundary vertex must either stay (all w_b = 0)
 *    or move rigidly with one body (checked), and no vertex may lie in two
 *    rigid zones. With a Minimum gap, bodies that the prescribed motion
 *    brings closer than it are held that far apart in the gas (their gas
 *    poses are pushed apart along the line of centres), and the cells in
 *    the gap narrower than the Closed gap are closed (CompressibleFV).
 * Positions are evaluated pointwise from X and t on every rank, so the
 * vertices shared between ranks move identically.
 */
template <int dim> class GasMeshMotion
{
public:
  enum class Type
  {
    none,
    function,
    random,
    rigid_body
  };

  static void
  declare_parameters (dealii::ParameterHandler &prm);
  /// Reads subsection Gas/Mesh motion (call inside subsection Gas).
  void
  parse_parameters (dealii::ParameterHandler &prm);

  bool
  moving () const
  {
    return type != Type::none;
  }

  /// Quality limits of the moving cells (fv::cell_quality): a step that
  /// would take a cell below the scaled Jacobian or above the aspect ratio
  /// stops the run.
  double
  minimum_scaled_jacobian () const
  {
    return min_jacobian;
  }
  double
  maximum_aspect_ratio () const
  {
    return max_aspect;
  }

  /**
   * Stores the reference positions [vertex][dim], whether each vertex lies
   * on the boundary, and the smallest cell size at each vertex (for the
   * random motion).
   */
  void
  initialize (const std::vector<double>        &reference,
              const std::vector<unsigned char> &on_boundary,
              const std::vector<double>        &cell_size);

  /// Positions of all vertices at time t into `position` (sized like the
  /// reference; no allocation).
  void
  positions (double t, std::vector<double> &position) const;

  /// Where the motion takes the point X (position at t = 0, e.g. a body's
  /// centre, the origin of its moment) at time t; random: X.
  dealii::Point<dim>
  position_of (const dealii::Point<dim> &X, double t) const;

  /// Gap closure (Minimum gap > 0): the radii of the bodies (the holes at
  /// their centres), needed to measure their gaps.
  void
  set_body_radii (const std::vector<double> &radii);
  bool
  closes_gaps () const
  {
    return minimum_gap > 0;
  }
  double
  closing_gap () const
  {
    return closed_gap;
  }
  /// Gap closure: the gap at the point x between the gas surfaces of the two
  /// nearest bodies (the sum of x's distances to them) where the last
  /// positions() call put them; infinity without gap closure.
  double
  gap (const double *x) const;

  /// Interior motion = laplacian: the interior vertices follow a Laplace
  /// solve (LaplacianMeshMotion) from the fixed ones.
  bool
  laplacian () const
  {
    return laplacian_law;
  }
  double
  stiffening () const
  {
    return laplacian_stiffening;
  }
  double
  solver_tolerance () const
  {
    return laplacian_tolerance;
  }
  /// [vertex]: the vertices whose positions the motion prescribes for a
  /// Laplace solve: the boundary and the rigid zones (after initialize).
  std::vector<unsigned char>
  fixed_vertices () const;

  /// [vertex]: 1 where the motion may move the vertex (after initialize):
  /// function: all; random: those off the boundary; rigid body: those
  /// with a non-zero weight; none: no vertex.
  std::vector<unsigned char>
  moving_vertices () const;

  /// Rigid body: the bodies' centres at t = 0.
  std::vector<dealii::Point<dim>>
  body_centers () const
  {
    std::vector<dealii::Point<dim>> centers (bodies.size ());
    for (unsigned int b = 0; b < bodies.size (); ++b)
      for (unsigned int d = 0; d < dim; ++d)
        centers[b][d] = bodies[b].center[d];
    return centers;
  }

private:
  Type                                         type = Type::none;
  std::string                                  displacement_expression;
  double                                       amplitude = 0, frequency = 0;
  std::shared_ptr<dealii::FunctionParser<dim>> displacement;
  /// A rigid body: centre at t = 0, translation d(t) (dim components) and
  /// rotation angle theta(t) (2D about z; 3D about the unit axis), radii.
  /// A body's rotation matrix and translation at one time.
  struct Pose
  {
    double R[3][3];
    double d[3];
  };
  struct Body
  {
    std::shared_ptr<dealii::FunctionParser<1>> translation, rotation;
    double                                     center[3] = {0, 0, 0};
    double                                     axis[3]   = {0, 0, 1};
    double rigid_radius = 0, blend_radius = 0;
    /// The body's radius (gap closure).
    double radius = 0;
    /// Blend profile: linear, else smoothstep.
    bool linear = false;
    Pose
    pose (double t) const;
    /// Where the pose takes a point r: c + d + R (r - c).
    void
    map (const Pose &pose, const double *r, double *moved) const;
    /// Weight of the rigid displacement at r: 1 within the rigid radius, 0
    /// beyond the blend radius, smoothstep (C1) or linear between.
    double
    weight (const double *r) const;
  };
  std::vector<Body> bodies;
  /// [body]: the poses of the current positions() call.
  mutable std::vector<Pose> poses;
  double                    minimum_gap = 0, closed_gap = 0;
  bool                      linear_blend = false, laplacian_law = false;
  double laplacian_stiffening = 1, laplacian_tolerance = 1e-8;
  /// Gap closure: moves the poses of bodies closer than the minimum gap
  /// apart (the gas's view of them).
  void
  hold_apart (std::vector<Pose> &gas_poses) const;
  /// Scratch of hold_apart (sized once, reused every step: no allocation
  /// in the time loop).
  mutable std::vector<dealii::Point<dim>>     hold_centers;
  mutable std::vector<dealii::Tensor<1, dim>> hold_offsets;
  mutable std::vector<double>                 hold_radii;
  double min_jacobian = 0.1, max_aspect = 100;
  /// [body][vertex]: weight of each body's rigid displacement (1 near the
  /// body, 0 far).
  std::vector<double>        weight;
  std::vector<double>        reference, size, phase;
  std::vector<unsigned char> boundary;
};
} // namespace ricochet

#endif
