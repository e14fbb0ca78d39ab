#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/coupling/particle_gas_coupling.h>
#include <ricochet/fluid/gas_mesh.h>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_accessor.h>
#include <deal.II/fe/fe.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace ricochet
{
using namespace dealii;

template <int dim>
void
ParticleGasCoupling<dim>::Parameters::declare_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Coupling");
  prm.declare_entry (
      "Mode",
      "two-way",
      Patterns::Selection ("two-way|one-way"),
      "two-way: the particles' surfaces (their motion and deformation) "
      "move the gas mesh and the gas loads them. one-way: the gas loads "
      "the particles and its mesh follows each particle's translation "
      "(the mean displacement of its nodes), but their deformation does "
      "not reach the gas: the gas sees rigid balls (cheaper: no surface "
      "evaluation per gas step; the loads still act on the deformed "
      "surfaces). For particles that do not turn much: a gas face's load "
      "goes to the material points that faced it at the start, which a "
      "rotation carries away (two-way follows them), and the gas does not "
      "see the walls' spin.");
  prm.declare_entry (
      "Load exchange",
      "every subcycle",
      Patterns::Selection ("every subcycle|every gas step"),
      "How the gas loads the particles within a gas step. every subcycle: "
      "each gas face's step-averaged normal stress and tangential "
      "(viscous) force are held and the normal force is re-evaluated on "
      "the face's current area and normal at every solid step (right when "
      "the surface turns or deforms within a gas step). every gas step: "
      "the gas's step-averaged face forces are held over the step (the "
      "momentum exchanged balances to round-off; the force keeps its "
      "direction while the face turns).");
  prm.declare_entry ("Rigid zone ratio",
                     "1",
                     Patterns::Double (1.),
                     "Gas mesh motion: the gas vertices within this many "
                     "particle radii of a particle's centre move with its "
                     "surface (the cells there keep their shape). 1: only "
                     "the surface, which particles that collide need (a "
                     "larger zone reaches the gas between two closing "
                     "particles before they touch and folds its cells: "
                     "refused before any work).");
  prm.declare_entry ("Blend zone ratio",
                     "3",
                     Patterns::Double (1.),
                     "Gas mesh motion: beyond this many particle radii the "
                     "gas mesh stays; between the rigid and the blend zone "
                     "the surface displacement is blended out linearly. "
                     "Must exceed the Rigid zone ratio, and no particle's "
                     "blend zone may reach another particle's surface (its "
                     "gas hole would then not follow its particle): for two "
                     "particles of radius R whose centres are d apart, at "
                     "most (d - R) / R.");
  prm.declare_entry (
      "Maximum added-mass ratio",
      "0.1",
      Patterns::Double (0.),
      "The gas step is limited so that the added-mass ratio rho_f c_f dt / "
      "(rho_s h_s) (gas impedance next to the particles, gas step, "
      "particle density, its smallest cell) stays below this: too large "
      "and the explicit load exchange is unstable (a light particle in "
      "dense gas; measured on a soft disk, rho_s = rho_f, E = 1 GPa: "
      "unstable at 0.2 and 0.29, stable at 0.1 and 0.14; a steel-stiff "
      "one was stable at 0.29). Steel in air: about 1e-4 (never limits). A "
      "step that ends above 1.5 times it stops the run.");
  prm.declare_entry ("Minimum gap",
                     "auto",
                     Patterns::Anything (),
                     "Gap closure [m] for particles that touch: the gas "
                     "holds the particles' surfaces at least this far "
                     "apart (shifting their gas images apart along the "
                     "line of centres). 0: off (particles must then not "
                     "come close: the gas cells between them would fold; "
                     "a pair that would touch before the End time at its "
                     "initial closing speed is refused). auto: 0.1 times "
                     "the smallest particle radius when the scene has two "
                     "or more particles, else 0.");
  prm.declare_entry ("Closed gap",
                     "auto",
                     Patterns::Anything (),
                     "Gap closure [m]: gas cells in a gap narrower than "
                     "this are closed (no flux; they keep their mass, "
                     "momentum and energy and reopen when the gap widens). "
                     "Must exceed the Minimum gap when that is set. auto: "
                     "0.6 times the smallest particle radius with two or "
                     "more particles (reaches past the edge of a flattened "
                     "J2 contact zone, whose gap cells fold otherwise), "
                     "else 0.");
  prm.leave_subsection ();
}

template <int dim>
void
ParticleGasCoupling<dim>::Parameters::parse_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Coupling");
  mode          = prm.get ("Mode") == "one-way" ? Mode::one_way : Mode::two_way;
  load_exchange = prm.get ("Load exchange") == "every gas step"
                      ? LoadExchange::every_gas_step
                      : LoadExchange::every_subcycle;
  rigid_zone_ratio         = prm.get_double ("Rigid zone ratio");
  blend_zone_ratio         = prm.get_double ("Blend zone ratio");
  maximum_added_mass_ratio = prm.get_double ("Maximum added-mass ratio");
  // A gap in metres >= 0, or auto (set by fit_to_scene).
  auto gap_entry = [&] (const std::string &entry, bool &automatic)
  {
    const std::string value = prm.get (entry);
    automatic               = value == "auto";
    if (automatic)
      return 0.;
    double gap = -1;
    try
    {
      std::size_t used = 0;
      gap              = std::stod (value, &used);
      if (used != value.size ())
        gap = -1;
    }
    catch (const std::exception &)
    {
    }
    AssertThrow (
        std::isfinite (gap) && gap >= 0,
        ExcBadParameter ("Coupling", entry, value, "a gap [m] >= 0, or auto"));
    return gap;
  };
  minimum_gap = gap_entry ("Minimum gap", automatic_minimum_gap);
  closed_gap  = gap_entry ("Closed gap", automatic_closed_gap);
  AssertThrow (automatic_minimum_gap || automatic_closed_gap ||
                   minimum_gap == 0 || closed_gap > minimum_gap,
               ExcBadParameter ("Coupling",
                                "Closed gap",
                                prm.get ("Closed gap"),
                                "a gap > Minimum gap (" +
                                    prm.get ("Minimum gap") + ")"));
  AssertThrow (blend_zone_ratio > rigid_zone_ratio,
               ExcBadParameter ("Coupling",
                                "Blend zone ratio",
                                prm.get ("Blend zone ratio"),
                                "more than the Rigid zone ratio (" +
                                    prm.get ("Rigid zone ratio") + ")"));
  prm.leave_subsection ();
}

template <int dim>
void
ParticleGasCoupling<dim>::Parameters::fit_to_scene (
    const std::vector<ParticleDescription<dim>> &particles,
    const double                                 end_time)
{
  // Numbers in messages as a user writes them (1e-05, not 0.000010).
  auto number = [] (const double x)
  {
    std::ostringstream text;
    text << x;
    return text.str ();
  };
  double smallest = std::numeric_limits<double>::max ();
  for (const auto &p : particles)
    smallest = std::min (smallest, p.radius);
  const bool pairs = particles.size () > 1;
  if (automatic_minimum_gap)
    minimum_gap = pairs ? 0.1 * smallest : 0.;
  if (automatic_closed_gap)
    closed_gap = pairs ? 0.6 * smallest : 0.;
  AssertThrow (minimum_gap == 0 || closed_gap > minimum_gap,
               ExcBadParameter ("Coupling",
                                "Closed gap",
                                number (closed_gap),
                                "a gap > Minimum gap (" + number (minimum_gap) +
                                    (automatic_minimum_gap ? ", auto" : "") +
                                    ")"));

  // The gas hole of a particle follows it only if no other particle's
  // blend zone reaches its surface (the motion map blends the
  // displacements of the particles whose zones hold a vertex).
  for (unsigned int p = 0; p < particles.size (); ++p)
    for (unsigned int q = 0; q < particles.size (); ++q)
      if (q != p)
      {
        const double room = particles[p].center.distance (particles[q].center) -
                            particles[p].radius;
        if (blend_zone_ratio * particles[q].radius > room * (1 + 1e-12))
        {
          std::ostringstream message;
          message << "Coupling/Blend zone ratio = " << blend_zone_ratio
                  << ": the blend zone of particle " << q << " ("
                  << blend_zone_ratio * particles[q].radius
                  << " m from its centre) reaches the surface of particle " << p
                  << " (" << room
                  << " m from it), whose gas hole would then not follow it. "
                     "Set the Blend zone ratio to at most "
                  << room / particles[q].radius << ".";
          AssertThrow (false, ExcInputError (message.str ()));
        }
      }

  // A pair that closes at its initial speeds (ballistic: no gas, no
  // contact) must not fold the gas between them before the End time.
  // Without gap closure the cells between the surfaces fold when they
  // touch; with it the gas images stop at the minimum gap, but vertices
  // moving rigidly with both particles (their rigid zones) meet before
  // that if the zones reach past the surfaces by more than the gap.
  for (unsigned int p = 0; p < particles.size (); ++p)
    for (unsigned int q = p + 1; q < particles.size (); ++q)
    {
      const auto          &a = particles[p], &b = particles[q];
      const Tensor<1, dim> d        = b.center - a.center;
      const double         distance = d.norm ();
      const double         closing =
          distance > 0 ? (a.velocity - b.velocity) * d / distance : 0.;
      if (closing <= 0)
        continue;
      const double touch = (distance - a.radius - b.radius) / closing;
      const double zones =
          rigid_zone_ratio * (a.radius + b.radius) - (a.radius + b.radius);
      std::ostringstream message;
      message << "particles " << p << " and " << q << " close at " << closing
              << " m/s (initial velocities along their line of "
              << "centres, " << distance << " m apart)";
      const std::string working =
          "Values that work for colliding particles: Rigid zone ratio = 1 "
          "(only the surfaces move rigidly), Minimum gap and Closed gap = "
          "auto (0.1 and 0.6 times the smallest radius: " +
          number (0.1 * smallest) + " and " + number (0.6 * smallest) + " m).";
      if (minimum_gap == 0)
      {
        AssertThrow (
            touch >= end_time,
            ExcInputError (message.str () + " and would touch at about " +
                           number (touch) + " s, before the End time (" +
                           number (end_time) +
                           " s), with Coupling/Minimum gap = 0: the gas cells "
                           "between them would fold at contact. " +
                           working));
      }
      else if (zones >= minimum_gap)
      {
        const double meet =
            (distance - rigid_zone_ratio * (a.radius + b.radius)) / closing;
        AssertThrow (
            meet >= end_time,
            ExcInputError (message.str () + ": their rigid zones (Coupling/" +
                           "Rigid zone ratio = " + number (rigid_zone_ratio) +
                           " radii) reach " + number (zones) +
                           " m past the surfaces together, more than the "
                           "Minimum gap (" +
                           number (minimum_gap) + " m), and meet at about " +
                           number (std::max (0., meet)) +
                           " s, before the End time (" + number (end_time) +
                           " s): the gas cells between them would fold before "
                           "the particles touch. " +
                           working));
      }
    }
}

template <int dim>
ParticleGasCoupling<dim>::ParticleGasCoupling (
    MPI_Comm                                     comm,
    const Parameters                            &parameters,
    const std::vector<ParticleDescription<dim>> &particles,
    const std::vector<double>                   &densities,
    ExplicitSolid<dim>                          &solid,
    CompressibleFV<dim>                         &gas)
    : comm (comm), parameters (parameters), particles (particles),
      solid (solid), gas (gas), motion_map (1e-6, true),
      particle_density (densities), load_map (1e-6, true)
{
  // Only the vertices in a blend zone move (the rest of the gas mesh keeps
  // its metrics): the rule of the motion map (setup).
  gas.set_position_source (
      [this] (const double t, std::vector<double> &x) { gas_positions (t, x); },
      [this] (const Point<dim> &x)
      {
        for (unsigned int p = 0; p < this->particles.size (); ++p)
          if (blend_weight (x, p) >= 0)
            return true;
        return false;
      });
  if (parameters.minimum_gap > 0)
    gas.set_gap_source ([this] (const double *x) { return gap (x); },
                        parameters.closed_gap);
  solid.add_surface_load (std::make_shared<TractionFunction<dim>> (
      [this] (const double t, const VectorType &u, VectorType &f)
      { surface_load (t, u, f); }));
}

template <int dim>
double
ParticleGasCoupling<dim>::blend_weight (const Point<dim>  &x,
                                        const unsigned int p) const
{
  const double R  = particles[p].radius;
  const double r  = x.distance (particles[p].center);
  const double r1 = parameters.rigid_zone_ratio * R,
               r2 = parameters.blend_zone_ratio * R;
  if (r >= r2)
    return -1;
  return r <= r1 ? 1. : (r2 - r) / (r2 - r1);
}

namespace
{
// The consistent nodal area vectors int N_k (x_s x x_t) ds dt of a gas
// face with vertices x (their sum is its area vector): a uniform pressure p on
// the face is the nodal forces p w_k, with the face's exact force and
// moment (int x x p n da = sum_k x_k x p w_k). 2D: half the area each; 3D:
// 2 x 2 Gauss points, exact for the bilinear quadrilateral. Axisymmetric
// (2D): the ring's 2 pi int N_k r n dl, exact for the straight edge, r0/3 +
// r1/6 and r0/6 + r1/3 of its length; their sum is the ring's area vector
// (the gas face's area, fv_geometry.cc).
template <int dim>
void
consistent_weights (const Tensor<1, dim> *x,
                    const bool            axisymmetric,
                    Tensor<1, dim>       *w)
{
  if constexpr (dim == 2)
  {
    // The segment turned by -90 degrees, half to each end.
    const Tensor<1, 2> an{{x[1][1] - x[0][1], x[0][0] - x[1][0]}};
    if (axisymmetric)
    {
      const double r0 = x[0][1], r1 = x[1][1];
      w[0] = 2 * numbers::PI * (r0 / 3 + r1 / 6) * an;
      w[1] = 2 * numbers::PI * (r0 / 6 + r1 / 3) * an;
    }
    else
      w[0] = w[1] = 0.5 * an;
  }
  else
  {
    for (unsigned int k = 0; k < 4; ++k)
      w[k] = Tensor<1, 3> ();
    const double g[2] = {0.5 - 0.5 / std::sqrt (3.),
                         0.5 + 0.5 / std::sqrt (3.)};
    for (const double s : g)
      for (const double t : g)
      {
        const Tensor<1, 3> xs = (1 - t) * (x[1] - x[0]) + t * (x[3] - x[2]);
        const Tensor<1, 3> xt = (1 - s) * (x[2] - x[0]) + s * (x[3] - x[1]);
        const Tensor<1, 3> n  = 0.25 * cross_product_3d (xs, xt);
        w[0] += (1 - s) * (1 - t) * n;
        w[1] += s * (1 - t) * n;
        w[2] += (1 - s) * t * n;
        w[3] += s * t * n;
      }
  }
}

// Where the ray from c along the unit direction e meets the face with
// vertices x (deal.II order; 2D a segment, 3D a bilinear quadrilateral):
// the distance along the ray, or -1 if it misses the face.
template <int dim>
double
ray_face_distance (const Point<dim>     &c,
                   const Tensor<1, dim> &e,
                   const Point<dim>     *x)
{
  if constexpr (dim == 2)
  {
    // c + l e = x0 + s (x1 - x0).
    const Tensor<1, 2> a = x[1] - x[0], b = x[0] - c;
    const double       det = e[0] * (-a[1]) - e[1] * (-a[0]);
    if (std::abs (det) < 1e-300)
      return -1;
    const double l = (b[0] * (-a[1]) - b[1] * (-a[0])) / det;
    const double s = (e[0] * b[1] - e[1] * b[0]) / det;
    return (s >= -1e-12 && s <= 1 + 1e-12 && l > 0) ? l : -1.;
  }
  else
  {
    // Newton on B(s, t) - c - l e = 0.
    double s = 0.5, t = 0.5, l = (0.25 * (x[0] + x[1] + x[2] + x[3]) - c) * e;
    // Only faces facing the ray (their centre within 60 degrees of it).
    if (l < 0.5 * (0.25 * (x[0] + x[1] + x[2] + x[3]) - c).norm ())
      return -1;
    bool converged = false;
    for (unsigned int it = 0; it < 30 && !converged; ++it)
    {
      const Tensor<1, 3> B = (1 - s) * (1 - t) * x[0] + s * (1 - t) * x[1] +
                             (1 - s) * t * x[2] + s * t * x[3] - c - l * e;
      const Tensor<1, 3> Bs = (1 - t) * (x[1] - x[0]) + t * (x[3] - x[2]);
      const Tensor<1, 3> Bt = (1 - s) * (x[2] - x[0]) + s * (x[3] - x[1]);
      Tensor<2, 3>       J;
      for (unsigned int d = 0; d < 3; ++d)
      {
        J[d][0] = Bs[d];
        J[d][1] = Bt[d];
        J[d][2] = -e[d];
      }
      if (std::abs (determinant (J)) < 1e-300)
        return -1;
      const Tensor<1, 3> step = invert (J) * B;
      s -= step[0];
      t -= step[1];
      l -= step[2];
      converged = std::abs (step[0]) + std::abs (step[1]) < 1e-13 &&
                  std::abs (step[2]) < 1e-13 * std::abs (l);
    }
    return (converged && s >= -1e-9 && s <= 1 + 1e-9 && t >= -1e-9 &&
            t <= 1 + 1e-9 && l > 0)
               ? l
               : -1.;
  }
}
} // namespace

template <int dim>
void
ParticleGasCoupling<dim>::check_scene (
    const std::vector<ParticleDescription<dim>>    &particles,
    const typename CompressibleFV<dim>::Parameters &gp)
{
  const unsigned int np = particles.size ();
  // A Gmsh mesh's holes are checked against the particles when it is read
  // (fit_holes_to_spheres): they must be Hole centers = particles.
  const bool         gmsh    = gp.gmsh && gp.holes_from_particles;
  const unsigned int n_holes = gp.channel_with_holes ? gp.hole_centers.size ()
                               : gmsh                ? gp.hole_ids.size ()
                                                     : 0;
  AssertThrow (n_holes == np,
               ExcInputError ("a coupled scene (particles with Gas/Model = "
                              "compressible finite volume) needs Gas/Domain = "
                              "channel with holes, or gmsh with Hole centers = "
                              "particles, with one hole per particle (hole p "
                              "around particle p): " +
                              std::to_string (np) + " particle(s), " +
                              std::to_string (n_holes) + " hole(s)"));
  for (unsigned int p = 0; p < np; ++p)
  {
    const auto  &particle = particles[p];
    const double R        = particle.radius;
    AssertThrow (particle.shape == ParticleDescription<dim>::Shape::ball,
                 ExcInputError ("a coupled scene needs ball particles (a "
                                "disk or sphere in its hole); particle " +
                                std::to_string (p) + " is not"));
    const double hole_r = gp.hole_radii[p];
    if (particle.center.distance (gp.hole_centers[p]) > 1e-9 * R ||
        std::abs (hole_r - R) > 1e-9 * R)
    {
      std::ostringstream message;
      message << "gas hole " << p << " (center " << gp.hole_centers[p]
              << ", radius " << hole_r << ") must be particle " << p
              << " (center " << particle.center << ", radius " << R
              << "): set Gas/Hole centers and Hole radius to the "
                 "particles'";
      AssertThrow (false, ExcInputError (message.str ()));
    }
  }
}

template <int dim>
void
ParticleGasCoupling<dim>::setup ()
{
  const unsigned int np = particles.size ();
  check_scene (particles, gas.get_parameters ());
  // Each particle's smallest cell size (the added-mass ratio).
  particle_cell_size.assign (np, std::numeric_limits<double>::max ());
  for (const auto &cell : solid.get_triangulation ().active_cell_iterators ())
    if (cell->is_locally_owned ())
      particle_cell_size[cell->material_id ()] =
          std::min (particle_cell_size[cell->material_id ()],
                    cell->minimum_vertex_distance ());
  Utilities::MPI::min (particle_cell_size, comm, particle_cell_size);
  constexpr unsigned int holes = slot_index (BoundarySlot::hole);
  check_body_added_mass (gas.max_boundary_impedance_and_density (holes)[1]);

  // The hole faces of this rank and their vertices.
  const auto &mesh = gas.flat_mesh ();
  const auto &hole = gas.boundary_face_hole ();
  const auto &slot = gas.boundary_face_slot ();
  // A face on a hole (boundary_face_hole says which).
  auto on_a_hole = [&] (const unsigned int f) { return slot[f] == holes; };
  const auto            &X               = gas.reference_positions ();
  constexpr unsigned int nfv             = 1 << (dim - 1);
  const unsigned int     n_v             = X.size () / dim;
  auto                   reference_point = [&] (const unsigned int v)
  {
    Point<dim> x;
    for (unsigned int d = 0; d < dim; ++d)
      x[d] = X[v * dim + d];
    return x;
  };
  hole_face.clear ();

  std::vector<Point<dim>> load_points;
  // Every hole face's reference vertices, gathered on all ranks (the rays
  // of the motion map meet them).
  std::vector<double> local_faces;
  for (unsigned int f = 0; f < hole.size (); ++f)
    if (on_a_hole (f))
    {
      hole_face.push_back (f);

      local_faces.push_back (hole[f]);
      for (unsigned int k = 0; k < nfv; ++k)
      {
        const auto x = reference_point (mesh.boundary_face_vertex[f * nfv + k]);
        load_points.push_back (x);
        for (unsigned int d = 0; d < dim; ++d)
          local_faces.push_back (x[d]);
      }
    }
  std::vector<std::vector<Point<dim>>> faces_of (np);
  for (const auto &chunk : Utilities::MPI::all_gather (comm, local_faces))
    for (std::size_t i = 0; i < chunk.size (); i += 1 + nfv * dim)
      for (unsigned int k = 0; k < nfv; ++k)
      {
        Point<dim> x;
        for (unsigned int d = 0; d < dim; ++d)
          x[d] = chunk[i + 1 + k * dim + d];
        faces_of[unsigned (chunk[i])].push_back (x);
      }

  // The motion map: every vertex within a blend zone, the weight of its
  // body and the point where the ray from the body's centre meets the
  // hole surface (a hole vertex: itself).
  std::vector<unsigned char> on_hole (n_v, 0);
  for (const unsigned int f : hole_face)
    for (unsigned int k = 0; k < nfv; ++k)
      on_hole[mesh.boundary_face_vertex[f * nfv + k]] = 1;
  // Vertices of the fixed boundaries, which the motion must not reach; the
  // axis of an axisymmetric gas is not one of them (its vertices slide
  // along it: CompressibleFV keeps them at y = 0).
  const bool axisymmetric = gas.get_parameters ().axisymmetric;
  auto       on_axis      = [&] (const unsigned int f)
  {
    if (!axisymmetric)
      return false;
    for (unsigned int k = 0; k < nfv; ++k)
      if (X[mesh.boundary_face_vertex[f * nfv + k] * dim + 1] != 0)
        return false;
    return true;
  };
  std::vector<unsigned char> on_other_boundary (n_v, 0);
  for (unsigned int f = 0; f < hole.size (); ++f)
    if (!on_a_hole (f) && !on_axis (f))
      for (unsigned int k = 0; k < nfv; ++k)
        on_other_boundary[mesh.boundary_face_vertex[f * nfv + k]] = 1;
  moving.clear ();
  vertex_weight_sum.assign (n_v, 0.);
  std::vector<Point<dim>> motion_points;
  for (unsigned int v = 0; v < n_v; ++v)
  {
    const Point<dim> x       = reference_point (v);
    unsigned int     n_rigid = 0;
    for (unsigned int p = 0; p < np; ++p)
    {
      const double w = blend_weight (x, p);
      if (w < 0)
        continue;
      const double r = x.distance (particles[p].center);
      n_rigid += (w == 1.);
      if (on_other_boundary[v] && !on_hole[v])
      {
        std::ostringstream message;
        message << "the gas boundary vertex at (" << x
                << ") lies within the blend zone of particle " << p
                << " (Coupling/Blend zone ratio x radius = "
                << parameters.blend_zone_ratio * particles[p].radius
                << " m) and would be moved: keep the channel's walls "
                   "farther from the particles or lower the ratio";
        AssertThrow (false, ExcInputError (message.str ()));
      }
      Point<dim> xi = x;
      if (!on_hole[v])
      {
        const Tensor<1, dim> e = (x - particles[p].center) / r;
        double               l = -1;
        for (std::size_t i = 0; i < faces_of[p].size () && l < 0; i += nfv)
          l = ray_face_distance<dim> (particles[p].center, e, &faces_of[p][i]);
        AssertThrow (l > 0,
                     ExcInternalError ("a ray from a particle's centre "
                                       "missed its gas hole"));
        xi = particles[p].center + l * e;
      }
      moving.push_back ({v, p, w});
      vertex_weight_sum[v] += w;
      motion_points.push_back (xi);
    }
    if (n_rigid > 1)
    {
      std::ostringstream message;
      message << "the gas vertex at (" << x
              << ") lies in the rigid zones of two particles: lower "
                 "Coupling/Rigid zone ratio (now "
              << parameters.rigid_zone_ratio << ")";
      AssertThrow (false, ExcInputError (message.str ()));
    }
  }

  motion_map.reinit (
      motion_points, solid.get_triangulation (), solid.get_mapping ());
  load_map.reinit (
      load_points, solid.get_triangulation (), solid.get_mapping ());
  auto check_found =
      [&] (const auto &rpe, const std::vector<Point<dim>> &points)
  {
    unsigned int missing = numbers::invalid_unsigned_int;
    for (unsigned int i = 0; i < points.size (); ++i)
      if (!rpe.point_found (i))
      {
        missing = i;
        break;
      }
    const bool all =
        Utilities::MPI::min (missing == numbers::invalid_unsigned_int ? 1 : 0,
                             comm) == 1;
    if (all)
      return;
    std::ostringstream message;
    message << "the particles' surfaces do not hold every gas vertex on "
               "their holes";
    if (missing != numbers::invalid_unsigned_int)
      message << " (e.g. (" << points[missing] << "))";
    message << ": the gas hole must be a coarsening of the particle's "
               "surface mesh (Gas/Global refinement at most the "
               "particle's Global refinement, and the same ball topology)";
    AssertThrow (false, ExcInputError (message.str ()));
  };
  check_found (motion_map, motion_points);
  check_found (load_map, load_points);
  if (Utilities::MPI::n_mpi_processes (comm) == 1)
  {
    make_local (motion_map, motion_table);
    make_local (load_map, load_table);
  }

  const std::size_t n_faces = hole_face.size ();
  face_area.resize (n_faces);
  face_shear.resize (n_faces);
  face_pressure.assign (n_faces, 0.);
  point_force.assign (load_points.size (), Tensor<1, dim> ());
  held_force.reinit (solid.displacement ());
  predicted.reinit (solid.displacement ());
  mapped = true;
}

template <int dim>
void
ParticleGasCoupling<dim>::PointTable::build (
    const typename Utilities::MPI::RemotePointEvaluation<dim>::CellData &cells,
    const ExplicitSolid<dim>                                            &solid)
{
  // The map's points never change (reference configuration): the local
  // dof indices and shape values at each point are computed once.
  const auto        &dof_handler = solid.get_dof_handler ();
  const auto        &fe          = dof_handler.get_fe ();
  const auto        &part        = *solid.displacement ().get_partitioner ();
  const unsigned int nd          = fe.n_dofs_per_cell ();
  n_dofs                         = nd;
  component.resize (nd);
  for (unsigned int i = 0; i < nd; ++i)
    component[i] = fe.system_to_component_index (i).first;
  const unsigned int n_points = cells.reference_point_ptrs.empty ()
                                    ? 0
                                    : cells.reference_point_ptrs.back ();
  local_dof.resize (std::size_t (n_points) * nd);
  shape.resize (std::size_t (n_points) * nd);
  std::vector<types::global_dof_index> dofs (nd);
  for (unsigned int c = 0; c < cells.cells.size (); ++c)
  {
    const typename DoFHandler<dim>::active_cell_iterator cell (
        &solid.get_triangulation (),
        cells.cells[c].first,
        cells.cells[c].second,
        &dof_handler);
    cell->get_dof_indices (dofs);
    for (unsigned int q = cells.reference_point_ptrs[c];
         q < cells.reference_point_ptrs[c + 1];
         ++q)
      for (unsigned int i = 0; i < nd; ++i)
      {
        local_dof[std::size_t (q) * nd + i] = part.global_to_local (dofs[i]);
        shape[std::size_t (q) * nd + i]     = fe.base_element (0).shape_value (
            fe.system_to_component_index (i).second,
            cells.reference_point_values[q]);
      }
  }
  built = true;
}

template <int dim>
void
ParticleGasCoupling<dim>::make_local (
    const Utilities::MPI::RemotePointEvaluation<dim> &rpe, PointTable &table)
{
  // Evaluate each point's own table row through the map once: the map's
  // permutation from its evaluation order to its point order.
  std::vector<double> rows, buffer;
  rpe.template evaluate_and_process<double> (
      rows,
      buffer,
      [&] (const ArrayView<double> &result,
           const typename Utilities::MPI::RemotePointEvaluation<dim>::CellData
               &cells)
      {
        if (!table.built)
          table.build (cells, solid);
        for (unsigned int q = 0; q < result.size (); ++q)
          result[q] = q;
      });
  const auto &ptr = rpe.get_point_ptrs ();
  table.row_of_point.resize (ptr.size () - 1);
  for (unsigned int i = 0; i + 1 < ptr.size (); ++i)
  {
    AssertThrow (ptr[i + 1] == ptr[i] + 1,
                 ExcInternalError ("a transfer point in more than one cell "
                                   "(the maps are built unique)"));
    table.row_of_point[i] = static_cast<unsigned int> (rows[ptr[i]]);
  }
  table.point_of_row.resize (table.row_of_point.size ());
  for (unsigned int i = 0; i < table.row_of_point.size (); ++i)
    table.point_of_row[table.row_of_point[i]] = i;
}

template <int dim>
void
ParticleGasCoupling<dim>::evaluate (
    const Utilities::MPI::RemotePointEvaluation<dim> &rpe,
    PointTable                                       &table,
    const VectorType                                 &field,
    std::vector<Tensor<1, dim>>                      &values)
{
  if (!table.row_of_point.empty ())
  {
    // One rank: every point is local, no communication.
    const unsigned int nd = table.n_dofs;
    values.resize (table.row_of_point.size ());
    for (std::size_t i = 0; i < values.size (); ++i)
    {
      const std::size_t q = table.row_of_point[i];
      Tensor<1, dim>    value;
      for (unsigned int j = 0; j < nd; ++j)
      {
        const std::size_t k = q * nd + j;
        value[table.component[j]] +=
            field.local_element (table.local_dof[k]) * table.shape[k];
      }
      values[i] = value;
    }
    return;
  }
  rpe.template evaluate_and_process<Tensor<1, dim>> (
      evaluation_output,
      evaluation_buffer,
      [&] (const ArrayView<Tensor<1, dim>> &result,
           const typename Utilities::MPI::RemotePointEvaluation<dim>::CellData
               &cells)
      {
        if (!table.built)
          table.build (cells, solid);
        const unsigned int nd = table.n_dofs;
        for (unsigned int q = 0; q < result.size (); ++q)
        {
          Tensor<1, dim> value;
          for (unsigned int i = 0; i < nd; ++i)
          {
            const std::size_t k = std::size_t (q) * nd + i;
            value[table.component[i]] +=
                field.local_element (table.local_dof[k]) * table.shape[k];
          }
          result[q] = value;
        }
      });
  const auto &ptr = rpe.get_point_ptrs ();
  values.resize (ptr.size () - 1);
  for (unsigned int i = 0; i + 1 < ptr.size (); ++i)
    values[i] = evaluation_output[ptr[i]];
}

template <int dim>
void
ParticleGasCoupling<dim>::integrate (const std::vector<Tensor<1, dim>> &forces,
                                     VectorType                        &force)
{
  if (!load_table.row_of_point.empty ())
  {
    // One rank: every point is local, no communication (rows in the
    // map's evaluation order: the same sums as through the map).
    const unsigned int nd = load_table.n_dofs;
    AssertDimension (forces.size (), load_table.point_of_row.size ());
    for (std::size_t q = 0; q < forces.size (); ++q)
    {
      const std::size_t i = load_table.point_of_row[q];
      for (unsigned int j = 0; j < nd; ++j)
      {
        const std::size_t k = q * nd + j;
        force.local_element (load_table.local_dof[k]) +=
            forces[i][load_table.component[j]] * load_table.shape[k];
      }
    }
    return;
  }
  load_map.template process_and_evaluate<Tensor<1, dim>> (
      forces,
      evaluation_buffer,
      [&] (const ArrayView<const Tensor<1, dim>> &values,
           const typename Utilities::MPI::RemotePointEvaluation<dim>::CellData
               &cells)
      {
        if (!load_table.built)
          load_table.build (cells, solid);
        const unsigned int nd = load_table.n_dofs;
        for (unsigned int q = 0; q < values.size (); ++q)
          for (unsigned int i = 0; i < nd; ++i)
          {
            const std::size_t k = std::size_t (q) * nd + i;
            force.local_element (load_table.local_dof[k]) +=
                values[q][load_table.component[i]] * load_table.shape[k];
          }
      });
}

template <int dim>
void
ParticleGasCoupling<dim>::gas_positions (const double         t,
                                         std::vector<double> &position)
{
  // The gas asks during its own setup (t = 0, before the maps exist): the
  // particles are then where the reference mesh has them.
  if (!mapped)
  {
    position = gas.reference_positions ();
    return;
  }
  const auto start = std::chrono::steady_clock::now ();
  // The surface predicted at t from the solid's state now: u + (t - t_s) v.
  const double       tau = t - solid.time ();
  const unsigned int np  = particles.size ();
  solid.mean_motion (particle_u, particle_v);
  if (parameters.mode == Parameters::Mode::one_way)
  {
    // The gas sees each particle's translation, not its deformation.
    motion_values.resize (moving.size ());
    for (std::size_t i = 0; i < moving.size (); ++i)
      motion_values[i] =
          particle_u[moving[i].particle] + tau * particle_v[moving[i].particle];
  }
  else
  {
    predicted = solid.displacement ();
    if (tau != 0)
      predicted.add (tau, solid.velocity ());
    predicted.update_ghost_values ();
    evaluate (motion_map, motion_table, predicted, motion_values);
  }
  // Gap closure: the particles' centre spheres at t, shifted apart in the
  // gas where they come closer than the minimum gap (a few sweeps settle
  // several particles; every rank computes the same).
  gas_offset.assign (np, Tensor<1, dim> ());
  gas_center.resize (np);
  for (unsigned int p = 0; p < np; ++p)
    gas_center[p] = particles[p].center + particle_u[p] + tau * particle_v[p];
  if (parameters.minimum_gap > 0)
    for (unsigned int sweep = 0; sweep < 4; ++sweep)
      for (unsigned int p = 0; p < np; ++p)
        for (unsigned int q = p + 1; q < np; ++q)
        {
          Tensor<1, dim> e =
              (gas_center[q] + gas_offset[q]) - (gas_center[p] + gas_offset[p]);
          const double distance = e.norm ();
          const double shortfall =
              parameters.minimum_gap -
              (distance - particles[p].radius - particles[q].radius);
          if (shortfall <= 0)
            continue;
          e /= distance;
          gas_offset[p] -= 0.5 * shortfall * e;
          gas_offset[q] += 0.5 * shortfall * e;
        }
  for (unsigned int p = 0; p < np; ++p)
    gas_center[p] += gas_offset[p];
  position = gas.reference_positions ();
  for (std::size_t i = 0; i < moving.size (); ++i)
  {
    const auto &m = moving[i];
    motion_values[i] += gas_offset[m.particle];
    const double scale = m.weight / std::max (1., vertex_weight_sum[m.vertex]);
    for (unsigned int d = 0; d < dim; ++d)
      position[m.vertex * dim + d] += scale * motion_values[i][d];
  }
  const double seconds =
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
  transfer_time += seconds;
  position_time += seconds;
}

template <int dim>
double
ParticleGasCoupling<dim>::gap (const double *x) const
{
  // The sum of x's distances to the two nearest centre spheres.
  return two_nearest_gap (
      particles.size (),
      [&] (const unsigned int p)
      {
        double r2 = 0;
        for (unsigned int d = 0; d < dim; ++d)
          r2 += (x[d] - gas_center[p][d]) * (x[d] - gas_center[p][d]);
        return std::max (0., std::sqrt (r2) - particles[p].radius);
      });
}

template <int dim>
void
ParticleGasCoupling<dim>::vertex_forces (
    const std::vector<Tensor<1, dim>> *current)
{
  constexpr unsigned int nfv  = 1 << (dim - 1);
  const auto            &mesh = gas.flat_mesh ();
  Tensor<1, dim>         x[nfv], weight[nfv];
  for (std::size_t i = 0; i < hole_face.size (); ++i)
  {
    // The face where the solid has moved it (every subcycle) or where the
    // gas ended its step.
    for (unsigned int k = 0; k < nfv; ++k)
      if (current)
        x[k] = (*current)[i * nfv + k];
      else
        for (unsigned int d = 0; d < dim; ++d)
          x[k][d] =
              mesh.vertex_position
                  [mesh.boundary_face_vertex[hole_face[i] * nfv + k] * dim + d];
    consistent_weights<dim> (x, gas.get_parameters ().axisymmetric, weight);
    // The held pressure on the face (consistent nodal forces int N_v n da)
    // and the held shear stress (equal shares), on that face's area.
    Tensor<1, dim> area;
    for (unsigned int k = 0; k < nfv; ++k)
      area += weight[k];
    const Tensor<1, dim> shear =
        face_shear[i] * (area.norm () / face_area[i].norm ()) / double (nfv);
    for (unsigned int k = 0; k < nfv; ++k)
      point_force[i * nfv + k] = face_pressure[i] * weight[k] + shear;
  }
}

template <int dim>
void
ParticleGasCoupling<dim>::surface_load (const double,
                                        const VectorType &u,
                                        VectorType       &force)
{
  const auto start = std::chrono::steady_clock::now ();
  if (parameters.load_exchange == Parameters::LoadExchange::every_gas_step)
  {
    if (!held_valid)
    {
      held_force = 0;
      vertex_forces (nullptr);
      integrate (point_force, held_force);
      held_valid = true;
    }
    // The owned and ghost entries as integrated (the solid compresses).
    force += held_force;
  }
  else
  {
    evaluate (load_map, load_table, u, load_values);
    constexpr unsigned int nfv  = 1 << (dim - 1);
    const auto            &mesh = gas.flat_mesh ();
    const auto            &X    = gas.reference_positions ();
    for (std::size_t i = 0; i < hole_face.size (); ++i)
      for (unsigned int k = 0; k < nfv; ++k)
      {
        const unsigned int v =
            mesh.boundary_face_vertex[hole_face[i] * nfv + k];
        for (unsigned int d = 0; d < dim; ++d)
          load_values[i * nfv + k][d] += X[v * dim + d];
      }
    vertex_forces (&load_values);
    integrate (point_force, force);
  }
  transfer_time +=
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
}

template <int dim>
void
ParticleGasCoupling<dim>::check_body_added_mass (const double gas_density) const
{
  const double near[2] = {0., gas_density};
  // The body's added mass: a particle much lighter than the gas it
  // carries along (added-mass coefficient 1 for a cylinder, 1/2 for a
  // sphere) makes a staggered explicit exchange unstable at any step;
  // stopped above twice the particle's density (measured limits in
  // doc/validation.md).
  const double coefficient = dim == 2 ? 1. : 0.5;
  for (unsigned int p = 0; p < particles.size (); ++p)
    if (coefficient * near[1] > 2 * particle_density[p])
    {
      std::ostringstream message;
      message << "particle " << p << " (density " << particle_density[p]
              << " kg/m^3) is lighter than the gas it carries along: the "
                 "added-mass ratio C_a rho_f / rho_s = "
              << coefficient * near[1] / particle_density[p]
              << " exceeds 2 (gas density next to it " << near[1]
              << " kg/m^3, C_a = " << coefficient << " for a "
              << (dim == 2 ? "cylinder" : "sphere")
              << ") at t = " << gas.time ()
              << " s. The explicit (staggered) load exchange is unstable "
                 "for such light particles at any time step (measured on a "
                 "steel-stiff disk: stable at rho_s = rho_f with the gas "
                 "step limited by Coupling/Maximum added-mass ratio, "
                 "blown up at rho_s = 0.1 rho_f); they need an implicit "
                 "coupling, which Ricochet does not have.";
      AssertThrow (false, ExcInputError (message.str ()));
    }
}

template <int dim>
double
ParticleGasCoupling<dim>::advance (
    const double                          max_dt,
    const double                          solid_step,
    const std::function<void (double h)> &after_solid_step)
{
  // The gas step is limited so that the added-mass ratio (below) stays
  // under its maximum: a light particle in dense gas makes the run take
  // smaller gas steps instead of going unstable.
  double step_limit = max_dt;
  {
    const auto near = gas.max_boundary_impedance_and_density (
        slot_index (BoundarySlot::hole));
    const double impedance = near[0];
    check_body_added_mass (near[1]);
    for (unsigned int p = 0; p < particles.size () && impedance > 0; ++p)
      step_limit =
          std::min (step_limit,
                    parameters.maximum_added_mass_ratio * particle_density[p] *
                        particle_cell_size[p] / impedance);
  }
  added_mass_limited = step_limit < max_dt && step_limit < gas.stable_step ();
  const double dt    = gas.advance (step_limit);

  // Added mass: the gas a surface node pushes in one step, rho_f c_f dt
  // per unit area, against the node's rho_s h_s. The explicit exchange
  // amplifies the node's motion above about 0.5 (light particles in dense
  // gas): stop before it blows up, saying so.
  {
    const double impedance = gas.max_boundary_impedance_and_density (
        slot_index (BoundarySlot::hole))[0];
    last_added_mass_ratio = 0;
    unsigned int worst    = 0;
    for (unsigned int p = 0; p < particles.size (); ++p)
    {
      const double ratio =
          impedance * dt / (particle_density[p] * particle_cell_size[p]);
      if (ratio > last_added_mass_ratio)
      {
        last_added_mass_ratio = ratio;
        worst                 = p;
      }
    }
    // The impedance of the step's end: a jump (a shock arriving) can
    // still take the ratio far over the limit within one step.
    if (last_added_mass_ratio > 1.5 * parameters.maximum_added_mass_ratio)
    {
      std::ostringstream message;
      message << "the added-mass ratio rho_f c_f dt / (rho_s h_s) of "
                 "particle "
              << worst << " reached " << last_added_mass_ratio
              << " at t = " << gas.time () << " s (gas impedance " << impedance
              << " kg/m^2/s, gas step " << dt << " s, particle density "
              << particle_density[worst] << " kg/m^3, smallest cell "
              << particle_cell_size[worst]
              << " m), above Coupling/Maximum added-mass ratio = "
              << parameters.maximum_added_mass_ratio
              << ": a particle this light in gas this dense makes the "
                 "explicit load exchange unstable, and the gas step "
                 "limited to keep the ratio below the maximum was not "
                 "enough (the gas next to the particle changed too "
                 "quickly within the step). Lower Gas/CFL number or "
                 "Coupling/Maximum added-mass ratio.";
      AssertThrow (false, ExcSolverFailure (message.str ()));
    }
  }

  // The gas's face loads of this step as a normal stress and a tangential
  // force (vertex_forces). Held over the step (every gas step), they must
  // add up to the gas's step force F exactly: the normal stress is F's part
  // along the face's area at the end of the step and the rest is
  // tangential. Re-evaluated on the moving surface (every subcycle), the
  // normal stress is the gas's own step average of t . n on each stage's
  // face and the tangential force only the viscous one: F's part across
  // the end-of-step normal also holds the face's turn within the step
  // (F is along the stages' mean normal), which applied along the surface
  // at every subcycle is a torque the gas does not exert (a disk spinning
  // in gas at rest gained angular momentum as p omega dt_gas).
  const bool subcycle_loads =
      parameters.load_exchange == Parameters::LoadExchange::every_subcycle;
  const std::vector<double> &normal_stress = gas.step_boundary_normal_stress ();
  const std::vector<double> &tangential_force =
      gas.step_boundary_tangential_force ();
  {
    constexpr unsigned int nfv  = 1 << (dim - 1);
    const auto            &mesh = gas.flat_mesh ();
    for (std::size_t i = 0; i < hole_face.size (); ++i)
    {
      Tensor<1, dim> x[nfv], F;
      for (unsigned int k = 0; k < nfv; ++k)
        for (unsigned int d = 0; d < dim; ++d)
          x[k][d] =
              mesh.vertex_position
                  [mesh.boundary_face_vertex[hole_face[i] * nfv + k] * dim + d];
      const double *f = &gas.step_boundary_force ()[hole_face[i] * dim];
      for (unsigned int d = 0; d < dim; ++d)
        F[d] = f[d];
      Tensor<1, dim> w[nfv];
      consistent_weights<dim> (x, gas.get_parameters ().axisymmetric, w);
      face_area[i] = Tensor<1, dim> ();
      for (unsigned int k = 0; k < nfv; ++k)
        face_area[i] += w[k];
      if (subcycle_loads)
      {
        // The weights' area vector is the raw one of the face's vertex
        // order, along the gas's normal or against it.
        const double *n           = &mesh.boundary_normal[hole_face[i] * dim];
        double        orientation = 0;
        for (unsigned int d = 0; d < dim; ++d)
          orientation += n[d] * face_area[i][d];
        face_pressure[i] = orientation > 0 ? normal_stress[hole_face[i]]
                                           : -normal_stress[hole_face[i]];
        for (unsigned int d = 0; d < dim; ++d)
          face_shear[i][d] = tangential_force[hole_face[i] * dim + d];
      }
      else
      {
        face_pressure[i] = F * face_area[i] / face_area[i].norm_square ();
        face_shear[i]    = F - face_pressure[i] * face_area[i];
      }
    }
  }
  held_valid = false;

  // Subcycles: equal steps, none larger than the solid's stable step.
  n_subcycles =
      std::max (1u, unsigned (std::ceil (dt / solid_step * (1 - 1e-12))));
  // The new load is the force at the start of the subcycles too (the
  // solid's f^n), so that a held load gives exactly the gas's impulse.
  solid.refresh_surface_load ();
  const double t_end          = gas.time ();
  const auto   solid_start    = std::chrono::steady_clock::now ();
  const double transfer_start = transfer_time;
  for (unsigned int k = 0; k < n_subcycles; ++k)
  {
    const double h =
        k + 1 < n_subcycles ? dt / n_subcycles : t_end - solid.time ();
    solid.step (h);
    if (after_solid_step)
      after_solid_step (h);
  }
  // The subcycles' time without the loads the transfer evaluates in them.
  solid_time += std::chrono::duration<double> (
                    std::chrono::steady_clock::now () - solid_start)
                    .count () -
                (transfer_time - transfer_start);
  return dt;
}

template <int dim>
std::vector<std::vector<double>>
ParticleGasCoupling<dim>::applied_loads () const
{
  return solid.load_resultants (solid.external_forces ());
}

template <int dim>
std::vector<double>
ParticleGasCoupling<dim>::gas_load (
    const unsigned int                     particle,
    const std::vector<ParticleState<dim>> &states) const
{
  // The gas's own account (CompressibleFV::hole_load, step-averaged: each
  // face's force at its centroid, the moment about the hole's centre at
  // t = 0), moved to the particle's centroid: M_c = M_0 - (c - c_0) x F.
  auto load = gas.hole_load (particle, CompressibleFV<dim>::Load::step_average);
  const Tensor<1, dim> shift =
      states[particle].centroid - particles[particle].center;
  Tensor<1, 3> r, F;
  for (unsigned int d = 0; d < dim; ++d)
  {
    r[d] = shift[d];
    F[d] = load[d];
  }
  const Tensor<1, 3> m = cross_product_3d (r, F);
  if (dim == 2)
    load[dim] -= m[2];
  else
    for (unsigned int d = 0; d < 3; ++d)
      load[dim + d] -= m[d];
  return load;
}

template <int dim>
double
ParticleGasCoupling<dim>::transfer_energy_error (
    const std::vector<ParticleState<dim>> &states) const
{
  double received = 0;
  for (const auto &s : states)
    received += s.external_work;
  double given = 0;
  for (unsigned int p = 0; p < particles.size (); ++p)
    given += gas.boundary_work (slot_index (BoundarySlot::hole), p);
  return received - given;
}

template class ParticleGasCoupling<2>;
template class ParticleGasCoupling<3>;
} // namespace ricochet
