#include <ricochet/base/choice.h>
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

namespace
{
template <int dim>
const Choice<typename ParticleGasCoupling<dim>::Parameters::Mode> &
mode_choice ()
{
  using Mode = typename ParticleGasCoupling<dim>::Parameters::Mode;
  static const Choice<Mode> c{{"two-way", Mode::two_way},
                              {"one-way", Mode::one_way}};
  return c;
}
template <int dim>
const Choice<typename ParticleGasCoupling<dim>::Parameters::LoadExchange> &
load_exchange_choice ()
{
  using LoadExchange =
      typename ParticleGasCoupling<dim>::Parameters::LoadExchange;
  static const Choice<LoadExchange> c{
      {"every subcycle", LoadExchange::every_subcycle},
      {"every gas step", LoadExchange::every_gas_step}};
  return c;
}
} // namespace

template <int dim>
void
ParticleGasCoupling<dim>::Parameters::declare_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Coupling");
  mode_choice<dim> ().declare (
      prm,
      "Mode",
      Parameters::Mode::two_way,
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
  load_exchange_choice<dim> ().declare (
      prm,
      "Load exchange",
      Parameters::LoadExchange::every_subcycle,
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
  prm.declare_entry (
      "Hold time",
      "0",
      Patterns::Double (0),
      "A developed flow before the collision [s]: the gas runs alone for "
      "this time with the particles held where they start, at rest (their "
      "surfaces fixed walls; a conjugate wall at their initial "
      "temperature), the gas loads on them written to hold.csv (force_hole"
      "<h>_x ... per hole h = particle h - 1: the drag and lift history) "
      "and summarised (hold_* in summary.json); then the clock restarts at "
      "0 from the developed flow and the particles are released with their "
      "initial velocities. Choose it from hold.csv: steady loads, or whole "
      "periods of a shedding wake. 0: no hold (the gas starts from its "
      "initial fields as the particles do).");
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
  const parameters::Subsection section (prm, "Coupling");
  const std::string           &where = section.path ();
  mode = mode_choice<dim> ().get (prm, where, "Mode");
  load_exchange =
      load_exchange_choice<dim> ().get (prm, where, "Load exchange");
  rigid_zone_ratio         = prm.get_double ("Rigid zone ratio");
  blend_zone_ratio         = prm.get_double ("Blend zone ratio");
  maximum_added_mass_ratio = prm.get_double ("Maximum added-mass ratio");
  hold_time                = prm.get_double ("Hold time");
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
        ExcBadParameter (where, entry, value, "a gap [m] >= 0, or auto"));
    return gap;
  };
  minimum_gap = gap_entry ("Minimum gap", automatic_minimum_gap);
  closed_gap  = gap_entry ("Closed gap", automatic_closed_gap);
  AssertThrow (automatic_minimum_gap || automatic_closed_gap ||
                   minimum_gap == 0 || closed_gap > minimum_gap,
               ExcBadParameter (where,
                                "Closed gap",
                                prm.get ("Closed gap"),
                                "a gap > Minimum gap (" +
                                    prm.get ("Minimum gap") + ")"));
  AssertThrow (blend_zone_ratio > rigid_zone_ratio,
               ExcBadParameter (where,
                                "Blend zone ratio",
                                prm.get ("Blend zone ratio"),
                                "more than the Rigid zone ratio (" +
                                    prm.get ("Rigid zone ratio") + ")"));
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
template class ParticleGasCoupling<2>;
template class ParticleGasCoupling<3>;
} // namespace ricochet
