#include <ricochet/base/choice.h>
#include <ricochet/base/parameters.h>
#include <ricochet/dem/rigid_particle_parameters.h>

namespace ricochet::dem
{
namespace
{
/// Rigid particles/Normal law: from the materials, or one law for all.
enum class LawChoice
{
  materials,
  hertz,
  thornton
};
const Choice<LawChoice> &
normal_law_choice ()
{
  static const Choice<LawChoice> c{{"from materials", LawChoice::materials},
                                   {"hertz", LawChoice::hertz},
                                   {"thornton", LawChoice::thornton}};
  return c;
}

/// Rigid particles/Tangential law.
enum class TangentialChoice
{
  table_1,
  mindlin_deresiewicz
};
const Choice<TangentialChoice> &
tangential_law_choice ()
{
  static const Choice<TangentialChoice> c{
      {"table 1", TangentialChoice::table_1},
      {"mindlin deresiewicz", TangentialChoice::mindlin_deresiewicz}};
  return c;
}

/// Rigid particles/Decomposition.
const Choice<RigidParticleParameters::DecompositionChoice> &
decomposition_choice ()
{
  using D = RigidParticleParameters::DecompositionChoice;
  static const Choice<D> c{{"automatic", D::automatic},
                           {"replicated", D::replicated},
                           {"spatial", D::spatial}};
  return c;
}
} // namespace

void
RigidParticleParameters::declare_parameters (dealii::ParameterHandler &prm)
{
  using namespace dealii::Patterns;
  prm.enter_subsection ("Rigid particles");
  normal_law_choice ().declare (
      prm,
      "Normal law",
      LawChoice::materials,
      "from materials: thornton for a contact with a J2 plastic material, "
      "hertz between elastic ones (so Particles/Model = rigid alone turns "
      "a finite element study into its rigid counterpart). hertz: elastic "
      "Hertz force with the normal damping of seed 002's "
      "Table 1, set by the Restitution coefficient. thornton: elastic - "
      "perfectly plastic (Thornton 1997), yield pressure = Yield pressure "
      "factor x the material's initial yield stress (Materials/<name>/Model "
      "= J2 plasticity): the rigid stand-in for J2 particles.");
  tangential_law_choice ().declare (
      prm,
      "Tangential law",
      TangentialChoice::table_1,
      "table 1: seed 002's spring, f_t = mu_s f_n (1 - (1 - xi)^{3/2}), a "
      "function of the present overlap and spring length (Zhu et al. "
      "2007). mindlin deresiewicz: Mindlin and Deresiewicz's partial slip "
      "under any loading history, by a row of Tangential springs per "
      "contact (method of dimensionality reduction; doc/dem.md): the "
      "oblique impact of Maw, Barber & Fawcett (1976), which table 1 "
      "misses by up to 0.35 in the normalised rebound angle at shallow "
      "incidence. It costs Tangential springs x 24 bytes per pair of the "
      "neighbour list and per particle and wall, and that many operations "
      "per contact and step.");
  prm.declare_entry ("Tangential springs",
                     "16",
                     Integer (4, 1024),
                     "Tangential law = mindlin deresiewicz: springs per "
                     "contact along its radius (16 give Maw, Barber & "
                     "Fawcett's oblique impact to 0.005 in the normalised "
                     "rebound angle: tests/dem/oblique_sweep.prm).");
  prm.declare_entry ("Restitution coefficient",
                     "1",
                     Double (0, 1),
                     "Coefficient of restitution e in (0, 1] of a binary "
                     "impact that the normal damping gives (any speed; "
                     "doc/dem.md states the formula). Thornton's law "
                     "dissipates by plasticity: keep 1 there unless extra "
                     "viscous damping is wanted.");
  prm.declare_entry ("Yield pressure factor",
                     "1.6",
                     Double (0),
                     "Thornton's law: yield pressure p_y over the material's "
                     "initial yield stress (1.6 for nu = 0.3, Thornton "
                     "1997), > 0.");
  prm.declare_entry ("Rolling friction",
                     "0",
                     Double (0),
                     "Dimensionless rolling-friction coefficient mu_r: a "
                     "torque mu_r d |f_n| against the relative rolling of "
                     "two surfaces, d the particle's volume-equivalent "
                     "diameter (seed 001 uses 0.02).");
  prm.declare_entry ("Gravity",
                     "0, 0, 0",
                     List (Double (), 3, 3),
                     "Body force per unit mass [m/s^2] on every particle.");
  prm.declare_entry ("Steps per contact",
                     "100",
                     Double (1),
                     "The step is at most a Hertz contact duration at twice "
                     "the largest particle speed over this number.");
  prm.declare_entry ("Stiffness safety factor",
                     "0.1",
                     Double (0, 1),
                     "The step is at most this fraction of 2 sqrt(m*/k) of "
                     "the stiffest active contact (k = dF/d delta; 1 is the "
                     "stability limit of Verlet).");
  prm.declare_entry ("Rayleigh fraction",
                     "0.2",
                     Double (0),
                     "The step is at most this fraction of the Rayleigh "
                     "time pi r sqrt(rho/G) / (0.1631 nu + 0.8766) of the "
                     "smallest particle (the usual DEM bound for slow, "
                     "dense packings).");
  prm.declare_entry ("Time step",
                     "0",
                     Double (0),
                     "A fixed time step [s]; 0: the smallest of the three "
                     "bounds above, recomputed every step.");
  prm.declare_entry ("Pair statistics limit",
                     "16",
                     Integer (0),
                     "Collision statistics (peak force, duration, rebound) "
                     "and the per-particle time-series columns for every "
                     "pair of at most this many particles; larger scenes "
                     "report totals only.");
  decomposition_choice ().declare (
      prm,
      "Decomposition",
      RigidParticleParameters::DecompositionChoice::automatic,
      "How the MPI ranks share the particles (doc/dem.md). replicated: "
      "every rank holds and steps every particle and resolves the contacts "
      "of a share of them; the forces are summed over the ranks each step "
      "(6 numbers per particle). spatial: each rank holds the particles of "
      "its slab of space (slabs cut at equal particle counts along the "
      "particles' longest extent, recut as they move) and ghost copies of "
      "those within the contact reach of it; particles move between ranks "
      "with their contact histories. spatial needs more particles than the "
      "Pair statistics limit and no gas. automatic: spatial on more than "
      "one rank when it applies, else replicated.");
  prm.leave_subsection ();
}

void
RigidParticleParameters::parse_parameters (dealii::ParameterHandler &prm,
                                           const double static_friction,
                                           const double dynamic_friction)
{
  parameters::Subsection rigid (prm, "Rigid particles");
  const LawChoice        law =
      normal_law_choice ().get (prm, rigid.path (), "Normal law");
  settings.law_from_materials = law == LawChoice::materials;
  settings.normal_law =
      law == LawChoice::thornton ? NormalLaw::thornton : NormalLaw::hertz;
  const auto e = rigid.entry ("Restitution coefficient");
  restitution  = e.number ();
  e.require (restitution > 0, "a number in (0, 1]");
  settings.normal_damping     = damping_for_restitution (restitution);
  settings.tangential_damping = settings.normal_damping;
  yield_pressure_factor =
      parameters::get_positive (prm, rigid.path (), "Yield pressure factor");
  settings.rolling_friction = prm.get_double ("Rolling friction");
  const auto g              = parameters::get_triple (prm, "Gravity");
  for (unsigned int d = 0; d < 3; ++d)
    settings.gravity[d] = g[d];
  settings.steps_per_contact = prm.get_double ("Steps per contact");
  settings.stiffness_safety  = prm.get_double ("Stiffness safety factor");
  settings.rayleigh_fraction =
      parameters::get_positive (prm, rigid.path (), "Rayleigh fraction");
  settings.fixed_step            = prm.get_double ("Time step");
  settings.pair_statistics_limit = prm.get_integer ("Pair statistics limit");
  const auto safety              = rigid.entry ("Stiffness safety factor");
  safety.require (settings.stiffness_safety > 0, "a number in (0, 1)");
  settings.static_friction  = static_friction;
  settings.dynamic_friction = dynamic_friction;
  settings.tangential       = true;
  settings.mindlin_springs =
      tangential_law_choice ().get (prm, rigid.path (), "Tangential law") ==
              TangentialChoice::mindlin_deresiewicz
          ? prm.get_integer ("Tangential springs")
          : 0;
  decomposition =
      decomposition_choice ().get (prm, rigid.path (), "Decomposition");
}
} // namespace ricochet::dem
