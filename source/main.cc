// ricochet: parameter-file driven collisions of deformable particles.
#include <ricochet/base/parameter_reference.h>
#include <ricochet/scene/input.h>
#include <ricochet/scene/scene.h>
#include <ricochet/scene/tier_accuracy.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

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
/**
 * Ends a run after an exception on this rank. An error every rank meets
 * (bad input, a collective check) is printed once, by rank 0, and the run
 * returns 1. An error only some ranks meet (a local assertion in a solver)
 * would leave the others waiting forever in their next collective call, so
 * when not every rank arrives here within a grace period, each rank that
 * failed prints its message with its rank and MPI_Abort ends the job.
 */
int
fail (const MPI_Comm error_comm, const std::string &message)
{
  using namespace dealii;
  const unsigned int rank     = Utilities::MPI::this_mpi_process (error_comm);
  const unsigned int size     = Utilities::MPI::n_mpi_processes (error_comm);
  bool               everyone = size == 1;
  if (!everyone)
  {
    // How long to wait for the other ranks: they reach the same check at
    // most a few solver steps apart.
    double grace = 5;
    if (const char *value = std::getenv ("RICOCHET_ERROR_GRACE_SECONDS"))
      grace = std::atof (value);
    MPI_Request request;
    MPI_Ibarrier (error_comm, &request);
    const auto start = std::chrono::steady_clock::now ();
    for (;;)
    {
      int done = 0;
      MPI_Test (&request, &done, MPI_STATUS_IGNORE);
      if (done)
      {
        everyone = true;
        break;
      }
      if (std::chrono::duration<double> (std::chrono::steady_clock::now () -
                                         start)
              .count () > grace)
        break;
      std::this_thread::sleep_for (std::chrono::milliseconds (10));
    }
  }
  if (everyone)
  {
    if (rank == 0)
      std::cerr << message << std::endl;
    return 1;
  }
  std::cerr << "ricochet: rank " << rank << " of " << size
            << " failed alone (the other ranks did not reach an error "
               "within the grace period); aborting every rank:\n"
            << message << std::endl;
  MPI_Abort (MPI_COMM_WORLD, 1);
  return 1;
}
} // namespace

int
main (int argc, char *argv[])
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi (argc, argv, 1);
  const MPI_Comm                   comm = MPI_COMM_WORLD;
  const bool root = Utilities::MPI::this_mpi_process (comm) == 0;
  // A communicator of its own for the error handshake (fail above), so that
  // it never matches a collective call of the solvers.
  MPI_Comm error_comm;
  MPI_Comm_dup (comm, &error_comm);
  struct FreeComm
  {
    MPI_Comm &c;
    ~FreeComm () { MPI_Comm_free (&c); }
  } free_error_comm{error_comm};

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
    // Test hook (tests/check_rank_failure.py): rank N fails alone right
    // before the run, while the others go on into it.
    auto fail_alone_for_test = [&comm] ()
    {
      if (const char *value = std::getenv ("RICOCHET_TEST_FAIL_ON_RANK"))
        AssertThrow (unsigned (std::atoi (value)) !=
                         Utilities::MPI::this_mpi_process (comm),
                     ExcMessage ("RICOCHET_TEST_FAIL_ON_RANK: this rank "
                                 "fails alone (a test)"));
    };
    // One scene for every study: particles, gas or both.
    if (layout.dimension == 2)
    {
      ricochet::Scene<2> scene (comm, prm, layout, filename, restart);
      fail_alone_for_test ();
      if (!check_only)
        stopped = scene.run () == ricochet::Scene<2>::Outcome::stopped;
      else if (root)
        scene.check_report (std::cout);
    }
    else
    {
      ricochet::Scene<3> scene (comm, prm, layout, filename, restart);
      fail_alone_for_test ();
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
    std::ostringstream message;
    message << "ricochet: error in <" << filename << ">:\n";
    e.print_info (message);
    return fail (error_comm, message.str ());
  }
  catch (const std::exception &e)
  {
    return fail (error_comm,
                 "ricochet: error in <" + filename + ">:\n" + e.what ());
  }
  // EX_TEMPFAIL: the run is not over; a batch script resubmits it.
  return stopped ? 75 : 0;
}
