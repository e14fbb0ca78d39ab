#include <ricochet/base/choice.h>
#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/contact/contact_types.h>
#include <ricochet/coupling/particle_gas_coupling.h>
#include <ricochet/coupling/point_particle_coupling.h>
#include <ricochet/dem/particle_bed.h>
#include <ricochet/dem/rigid_particle_parameters.h>
#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/geometry/particle_description.h>
#include <ricochet/heat/particle_heat.h>
#include <ricochet/material/solid_material.h>
#include <ricochet/scene/checkpointer.h>
#include <ricochet/scene/input.h>
#include <ricochet/solid/explicit_solid.h>
#include <ricochet/solid/mixed_fidelity.h>

#include <deal.II/base/utilities.h>

#include <fstream>
#include <regex>
#include <sstream>

namespace ricochet
{
using namespace dealii;

namespace
{
/// Gas/Model: a gas (true) or none.
const Choice<bool> &
gas_model_choice ()
{
  static const Choice<bool> c{{"none", false},
                              {"compressible finite volume", true}};
  return c;
}
/// Simulation/Two-dimensional model: axisymmetric (true) or plane strain.
const Choice<bool> &
particle_model_choice ()
{
  static const Choice<bool> c{{"finite element", false}, {"rigid", true}};
  return c;
}
const Choice<bool> &
two_dimensional_model_choice ()
{
  static const Choice<bool> c{{"plane strain", false}, {"axisymmetric", true}};
  return c;
}
enum class FieldFormat
{
  vtu,
  hdf5,
  vtu_and_hdf5
};
const Choice<FieldFormat> &
field_output_format_choice ()
{
  static const Choice<FieldFormat> c{
      {"vtu", FieldFormat::vtu},
      {"hdf5", FieldFormat::hdf5},
      {"vtu and hdf5", FieldFormat::vtu_and_hdf5}};
  return c;
}
} // namespace

namespace
{
void
declare_layout_entries (ParameterHandler &prm)
{
  prm.enter_subsection ("Simulation");
  prm.declare_entry ("Dimension",
                     "3",
                     Patterns::Integer (2, 3),
                     "2 (plane strain or axisymmetric, see Two-dimensional "
                     "model) or 3.");
  prm.leave_subsection ();
  prm.enter_subsection ("Particles");
  prm.declare_entry ("Number of particles",
                     "1",
                     Patterns::Integer (0),
                     "Number of particles; each is described in a "
                     "subsection 'Particle i', i = 0, 1, ...");
  prm.declare_entry ("Number of beds",
                     "1",
                     Patterns::Integer (1),
                     "Lattices of rigid particles (Particles/Model = "
                     "rigid): the first is subsection Bed, the others Bed "
                     "1, Bed 2, ... (for instance a plug and a settled "
                     "layer); their boxes must not overlap.");
  particle_model_choice ().declare (
      prm,
      "Model",
      false,
      "finite element: deformable bodies on their own meshes (subsection "
      "Solid; elastic or J2 plastic, penalty contact). rigid: rigid "
      "spheres and ellipsoids with contact laws (subsection Rigid "
      "particles; 3D, no gas yet): the cheap tier of the same study "
      "(doc/dem.md).");
  prm.leave_subsection ();
  prm.enter_subsection ("Materials");
  prm.declare_entry ("Names",
                     "steel",
                     Patterns::List (Patterns::Anything (), 1),
                     "Comma-separated material names; each is described in "
                     "a subsection of that name.");
  prm.leave_subsection ();
  prm.enter_subsection ("Gas");
  gas_model_choice ().declare (
      prm,
      "Model",
      false,
      "none: no gas. compressible finite volume: the Euler / "
      "Navier-Stokes equations on the channel/box of this subsection: "
      "a gas-only study with Number of particles = 0, else the "
      "particles sit in the holes of a channel with holes and are "
      "coupled to the gas (subsection Coupling).");
  prm.leave_subsection ();
  prm.enter_subsection ("Contact");
  prm.declare_entry ("Number of walls",
                     "0",
                     Patterns::Integer (0),
                     "Number of rigid planar walls; each is described in a "
                     "subsection 'Wall i', i = 0, 1, ...");
  prm.leave_subsection ();
}
} // namespace

InputLayout
read_input_layout (const std::string &filename)
{
  {
    std::ifstream file (filename);
    AssertThrow (
        file.good (),
        ExcInputError ("cannot open the parameter file <" + filename + ">"));
  }
  ParameterHandler prm;
  declare_layout_entries (prm);
  parse_input_file (prm, filename, true);
  InputLayout layout;
  prm.enter_subsection ("Simulation");
  layout.dimension = prm.get_integer ("Dimension");
  prm.leave_subsection ();
  prm.enter_subsection ("Particles");
  layout.n_particles = prm.get_integer ("Number of particles");
  layout.n_beds      = prm.get_integer ("Number of beds");
  layout.rigid       = particle_model_choice ().get (prm, "Particles", "Model");
  prm.leave_subsection ();
  prm.enter_subsection ("Materials");
  layout.material_names = Utilities::split_string_list (prm.get ("Names"));
  prm.leave_subsection ();
  prm.enter_subsection ("Contact");
  layout.n_walls = prm.get_integer ("Number of walls");
  prm.leave_subsection ();
  prm.enter_subsection ("Gas");
  layout.gas = gas_model_choice ().get (prm, "Gas", "Model");
  prm.leave_subsection ();
  AssertThrow (layout.gas || layout.rigid || layout.n_particles > 0,
               ExcBadParameter ("Particles",
                                "Number of particles",
                                "0",
                                "at least 1 (0 only in a gas study, Gas/Model "
                                "= compressible finite volume, or with rigid "
                                "particles from Particles/Bed)"));
  AssertThrow (!layout.rigid || layout.dimension == 3,
               ExcBadParameter ("Simulation",
                                "Dimension",
                                std::to_string (layout.dimension),
                                "3 for rigid particles (Particles/Model = "
                                "rigid: spheres and ellipsoids)"));
  for (unsigned int i = 0; i < layout.material_names.size (); ++i)
    for (unsigned int j = i + 1; j < layout.material_names.size (); ++j)
      AssertThrow (layout.material_names[i] != layout.material_names[j],
                   ExcBadParameter ("Materials",
                                    "Names",
                                    layout.material_names[i],
                                    "each material name only once"));
  return layout;
}

void
declare_parameters (ParameterHandler &prm, const InputLayout &layout)
{
  declare_layout_entries (prm);
  SimulationParameters::declare_parameters (prm);
  Checkpointer::Parameters::declare_parameters (prm);
  // The solid module's entries do not depend on the dimension.
  ExplicitSolid<3>::Parameters::declare_parameters (prm);
  MixedFidelity<3>::Parameters::declare_parameters (prm);
  ParticleHeat<3>::Parameters::declare_parameters (prm);
  CompressibleFV<3>::Parameters::declare_parameters (prm);
  ParticleGasCoupling<3>::Parameters::declare_parameters (prm);
  dem::RigidParticleParameters::declare_parameters (prm);
  PointParticleParameters::declare_parameters (prm);
  prm.enter_subsection ("Particles");
  for (unsigned int b = 0; b < layout.n_beds; ++b)
    dem::ParticleBed::declare_parameters (prm, dem::ParticleBed::name (b));
  for (unsigned int p = 0; p < layout.n_particles; ++p)
  {
    prm.enter_subsection ("Particle " + std::to_string (p));
    if (layout.dimension == 2)
      ParticleDescription<2>::declare_parameters (prm);
    else
      ParticleDescription<3>::declare_parameters (prm);
    prm.leave_subsection ();
  }
  prm.leave_subsection ();
  prm.enter_subsection ("Materials");
  for (const auto &name : layout.material_names)
  {
    prm.enter_subsection (name);
    SolidMaterial::declare_parameters (prm);
    prm.leave_subsection ();
  }
  prm.leave_subsection ();
  ContactParameters::declare_parameters (prm);
  prm.enter_subsection ("Contact");
  for (unsigned int w = 0; w < layout.n_walls; ++w)
  {
    prm.enter_subsection ("Wall " + std::to_string (w));
    RigidWall<3>::declare_parameters (prm);
    prm.leave_subsection ();
  }
  prm.leave_subsection ();
}

namespace
{
// The subsection path (A/B/C) open at a line of a parameter file.
std::string
subsection_at_line (const std::string &filename, const unsigned int line_number)
{
  std::ifstream            file (filename);
  std::vector<std::string> path;
  std::string              line;
  for (unsigned int n = 1; n < line_number && std::getline (file, line); ++n)
  {
    line = Utilities::trim (line.substr (0, line.find ('#')));
    if (line.rfind ("subsection ", 0) == 0)
      path.push_back (Utilities::trim (line.substr (11)));
    else if (line == "end" && !path.empty ())
      path.pop_back ();
  }
  std::string result;
  for (const auto &p : path)
    result += (result.empty () ? "" : "/") + p;
  return result.empty () ? "(top level)" : result;
}
} // namespace

void
parse_input_file (ParameterHandler  &prm,
                  const std::string &filename,
                  const bool         skip_undefined)
{
  try
  {
    prm.parse_input (filename, "", skip_undefined);
  }
  catch (const ExceptionBase &e)
  {
    // deal.II names the line; add the subsection and put it on one line.
    std::ostringstream info;
    e.print_info (info);
    std::string message;
    for (const auto &word :
         Utilities::break_text_into_lines (info.str (), 1000, ' '))
      message += (message.empty () ? "" : " ") + Utilities::trim (word);
    std::string        flat;
    std::istringstream words (message);
    for (std::string w; words >> w;)
      flat += (flat.empty () ? "" : " ") + w;
    const auto at = flat.find ("Line <");
    if (at != std::string::npos)
    {
      const unsigned int line = std::stoi (flat.substr (at + 6));
      const auto         rest = flat.find (">:", at);
      flat = "In subsection <" + subsection_at_line (filename, line) +
             "> (line " + std::to_string (line) + "): " +
             (rest == std::string::npos
                  ? flat
                  : Utilities::trim (flat.substr (rest + 2)));
      flat = std::regex_replace (flat, std::regex (" of file <[^>]*>"), "");
    }
    AssertThrow (
        false,
        ExcInputError (flat + " (ricochet --print-parameters lists every entry "
                              "with its allowed values)"));
  }
}

void
SimulationParameters::declare_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Simulation");
  two_dimensional_model_choice ().declare (
      prm,
      "Two-dimensional model",
      false,
      "With Dimension = 2: 'plane strain' (bodies infinitely long in z, "
      "forces and energies per metre) or 'axisymmetric' (bodies of "
      "revolution about the x axis: x is the axis, y >= 0 the radius; each "
      "particle is meshed as its meridian half, all forces, masses and "
      "energies are those of the whole 3D body). Axisymmetric scenes need "
      "particle centres on the axis, velocities along it, no spin, and "
      "walls normal to the axis. The gas (subsection Gas) is then the "
      "meridian plane of an axisymmetric flow (Euler or Navier-Stokes, with "
      "the hoop stress): its mesh in y >= 0, "
      "the faces on the axis a symmetry boundary; with Domain = channel with "
      "holes, holes centred on y = 0 are half holes (the bottom row of blocks "
      "is half a block high) and Box margins starts the box at the axis.");
  prm.declare_entry (
      "End time", "1e-6", Patterns::Double (), "Simulated time [s], > 0.");
  prm.declare_entry ("Output directory",
                     "output",
                     Patterns::Anything (),
                     "Folder for summary.json, timeseries.csv and fields; "
                     "created if missing.");
  prm.declare_entry ("Field output interval",
                     "0",
                     Patterns::Integer (0),
                     "Write VTU/PVD fields every this many steps (and at the "
                     "start and end); 0 writes none. Steps are solid steps, "
                     "or gas steps in a scene with gas (each holds several "
                     "solid subcycles when particles are in it).");
  prm.declare_entry ("Field output time interval",
                     "0",
                     Patterns::Double (0),
                     "Write the fields also after the first step that "
                     "reaches each multiple of this simulated time [s] (and "
                     "at the start and end); 0: not by time. Either "
                     "interval, or both, may be set.");
  field_output_format_choice ().declare (
      prm,
      "Field output format",
      FieldFormat::vtu,
      "Format of the fields of the gas and of the finite-element "
      "particles: vtu (VTU/PVTU pieces, one per rank, and a PVD time "
      "collection gas.pvd / solid.pvd), hdf5 (one parallel HDF5 file per "
      "output time for all ranks, gas_NNNN.h5 / solid_NNNN.h5, and an "
      "XDMF time collection gas.xdmf / solid.xdmf, for large runs), or "
      "both.");
  prm.declare_entry ("Time series interval",
                     "10",
                     Patterns::Integer (1),
                     "Write a row of timeseries.csv every this many steps "
                     "(solid steps, or gas steps in a scene with gas; contact "
                     "peaks and durations in summary.json are sampled at "
                     "every solid step either way).");
  prm.declare_entry ("Progress interval",
                     "5",
                     Patterns::Double (0),
                     "Seconds of wall time between progress lines.");
  prm.leave_subsection ();
}

void
SimulationParameters::parse_parameters (ParameterHandler &prm)
{
  const parameters::Subsection section (prm, "Simulation");
  const std::string           &where = section.path ();
  dimension                          = prm.get_integer ("Dimension");
  axisymmetric =
      two_dimensional_model_choice ().get (prm, where, "Two-dimensional model");
  AssertThrow (!axisymmetric || dimension == 2,
               ExcBadParameter (where,
                                "Two-dimensional model",
                                "axisymmetric",
                                "'plane strain' unless Dimension = 2"));
  end_time              = parameters::get_positive (prm, where, "End time");
  output_directory      = prm.get ("Output directory");
  field_output_interval = prm.get_integer ("Field output interval");
  field_output_time_interval = prm.get_double ("Field output time interval");
  const FieldFormat format =
      field_output_format_choice ().get (prm, where, "Field output format");
  write_vtu            = format != FieldFormat::hdf5;
  write_hdf5           = format != FieldFormat::vtu;
  time_series_interval = prm.get_integer ("Time series interval");
  progress_interval    = prm.get_double ("Progress interval");
}
} // namespace ricochet
