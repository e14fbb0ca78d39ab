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
 *  - rigid body: a body (a hole of the gas mesh) translates by d(t) and
 *    turns by theta(t) about its moving centre; the vertices within the
 *    'Rigid radius' of its centre move with it (the cells around the body
 *    keep their shape), those beyond the 'Blend radius' stay, and between
 *    the two the rigid displacement is blended out with a C1 smoothstep of
 *    the distance. Every other boundary vertex must lie beyond the blend
 *    radius (checked).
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

private:
  Type                                         type = Type::none;
  std::string                                  displacement_expression;
  double                                       amplitude = 0, frequency = 0;
  std::shared_ptr<dealii::FunctionParser<dim>> displacement;
  /// Rigid body: centre at t = 0, translation d(t) (dim components) and
  /// rotation angle theta(t) (2D about z; 3D about the unit axis), radii.
  std::shared_ptr<dealii::FunctionParser<1>> translation, rotation;
  double                                     body_center[3] = {0, 0, 0};
  double                                     axis[3]        = {0, 0, 1};
  double                                     rigid_radius = 0, blend_radius = 0;
  double min_jacobian = 0.1, max_aspect = 100;
  /// [vertex]: weight of the rigid displacement (1 near the body, 0 far).
  std::vector<double>        weight;
  std::vector<double>        reference, size, phase;
  std::vector<unsigned char> boundary;
};
} // namespace ricochet

#endif
