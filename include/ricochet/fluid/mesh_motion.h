#ifndef ricochet_fluid_mesh_motion_h
#define ricochet_fluid_mesh_motion_h

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <vector>

namespace ricochet
{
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
 *    rigid zones.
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

  /// [vertex]: 1 where the motion may move the vertex (after initialize):
  /// function: all; random: those off the boundary; rigid body: those
  /// with a non-zero weight; none: no vertex.
  std::vector<unsigned char>
  moving_vertices () const;

  /// Rigid body: the number of bodies (else 0).
  unsigned int
  n_bodies () const
  {
    return type == Type::rigid_body ? bodies.size () : 0;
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
    Pose
    pose (double t) const;
    /// Where the pose takes a point r: c + d + R (r - c).
    void
    map (const Pose &pose, const double *r, double *moved) const;
    /// C1 smoothstep weight of the rigid displacement at r: 1 within the
    /// rigid radius, 0 beyond the blend radius.
    double
    weight (const double *r) const;
  };
  std::vector<Body> bodies;
  /// [body]: the poses of the current positions() call.
  mutable std::vector<Pose> poses;
  double                    min_jacobian = 0.1, max_aspect = 100;
  /// [body][vertex]: weight of each body's rigid displacement (1 near the
  /// body, 0 far).
  std::vector<double>        weight;
  std::vector<double>        reference, size, phase;
  std::vector<unsigned char> boundary;
};
} // namespace ricochet

#endif
