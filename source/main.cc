// ricochet: parameter-file driven collisions of deformable particles.
#include <ricochet/base/parameter_reference.h>
#include <ricochet/scene/input.h>
#include <ricochet/scene/scene.h>
#include <ricochet/scene/tier_accuracy.h>

#include <deal.II/base/mpi.h>

#include <iostream>
#include <string>

namespace
{
void
print_usage (std::ostream &out)
{
  out << "Usage: ricochet [options] file.prm\n"
         "       mpirun -np N ricochet file.prm\n\n"
         "Options:\n"
         "  --help               print this text\n"
         "  --print-parameters   print every entry with its documentation,\n"
         "                       default and allowed values, in .prm form\n"
         "  --check file.prm     parse and validate the file, do no work\n"
         "  --restart DIR [file.prm]\n"
         "                       continue the run whose checkpoint is DIR\n"
         "                       (Simulation/Checkpoint) on the same number\n"
         "                       of ranks, with the parameter file stored\n"
         "                       in it or the one given (the same scene;\n"
         "                       End time and output entries may differ)\n\n"
         "Exit codes: 0 done, 1 input or solver error, 2 usage, 75 stopped\n"
         "by SIGTERM/SIGUSR1 after writing a checkpoint.\n";
}
} // namespace

int
main (int argc, char *argv[])
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi (argc, argv, 1);
  const MPI_Comm                   comm = MPI_COMM_WORLD;
  const bool root = Utilities::MPI::this_mpi_process (comm) == 0;

  bool        check_only = false;
  std::string filename, restart;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h")
    {
      if (root)
        print_usage (std::cout);
      return 0;
    }
    else if (arg == "--print-parameters")
    {
      ParameterHandler      prm;
      ricochet::InputLayout layout; // one particle, one material, one wall
      layout.n_walls = 1;
      ricochet::declare_parameters (prm, layout);
      // The printout is a valid study: the count of walls matches the one
      // 'Wall 0' subsection it shows (the default is no wall), and that
      // wall lies 1 mm behind the default sphere instead of through it.
      prm.enter_subsection ("Contact");
      prm.set ("Number of walls", std::to_string (layout.n_walls));
      prm.enter_subsection ("Wall 0");
      prm.set ("Point", "-2e-3, 0, 0");
      prm.leave_subsection ();
      prm.leave_subsection ();
      if (root)
      {
        std::cout
            << "# Every entry of Ricochet with its documentation, default "
               "and allowed\n# values. As printed this is a valid study (one "
               "steel sphere at rest\n# next to one wall: Contact/Number of "
               "walls = 1, Wall 0/Point);\n# edit it into yours and check it "
               "with ricochet --check.\n\n";
        ricochet::print_parameter_reference (prm, std::cout);
      }
      return 0;
    }
    else if (arg == "--check")
      check_only = true;
    else if (arg == "--restart")
    {
      if (i + 1 >= argc)
      {
        if (root)
          std::cerr << "ricochet: --restart needs the checkpoint directory\n";
        return 2;
      }
      restart = argv[++i];
    }
    else if (!arg.empty () && arg[0] == '-')
    {
      if (root)
      {
        std::cerr << "ricochet: unknown option <" << arg << ">\n\n";
        print_usage (std::cerr);
      }
      return 2;
    }
    else if (filename.empty ())
      filename = arg;
    else
    {
      if (root)
        std::cerr << "ricochet: give one parameter file, not <" << filename
                  << "> and <" << arg << ">\n";
      return 2;
    }
  }
  if (filename.empty () && !restart.empty ())
  {
    // The input file the checkpointed run was started with.
    try
    {
      filename =
          ricochet::Checkpointer::find (restart).directory + "/study.prm";
    }
    catch (const ExceptionBase &e)
    {
      if (root)
      {
        std::cerr << "ricochet: --restart " << restart << ":\n";
        e.print_info (std::cerr);
        std::cerr << std::endl;
      }
      return 1;
    }
  }
  if (filename.empty ())
  {
    if (root)
      print_usage (std::cerr);
    return 2;
  }
  bool stopped = false;

  try
  {
    const auto       layout = ricochet::read_input_layout (filename);
    ParameterHandler prm;
    ricochet::declare_parameters (prm, layout);
    ricochet::parse_input_file (prm, filename);
    // One scene for every study: particles, gas or both.
    if (layout.dimension == 2)
    {
      ricochet::Scene<2> scene (comm, prm, layout, filename, restart);
      if (!check_only)
        stopped = scene.run () == ricochet::Scene<2>::Outcome::stopped;
      else if (root)
        scene.check_report (std::cout);
    }
    else
    {
      ricochet::Scene<3> scene (comm, prm, layout, filename, restart);
      if (!check_only)
        stopped = scene.run () == ricochet::Scene<3>::Outcome::stopped;
      else if (root)
        scene.check_report (std::cout);
    }
    if (check_only && root)
    {
      std::cout << "ricochet: " << filename << " is valid\n";
      ricochet::print_tier_accuracy (prm, layout, std::cout);
    }
  }
  catch (const ExceptionBase &e)
  {
    if (root)
    {
      std::cerr << "ricochet: error in <" << filename << ">:\n";
      e.print_info (std::cerr);
      std::cerr << std::endl;
    }
    return 1;
  }
  catch (const std::exception &e)
  {
    if (root)
      std::cerr << "ricochet: error in <" << filename << ">:\n"
                << e.what () << std::endl;
    return 1;
  }
  // EX_TEMPFAIL: the run is not over; a batch script resubmits it.
  return stopped ? 75 : 0;
}
