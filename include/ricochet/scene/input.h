#ifndef ricochet_scene_input_h
#define ricochet_scene_input_h

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace ricochet
{
/**
 * The parts of a parameter file that decide which entries exist: the
 * dimension, the number of particles and the material names. Read in a
 * first, tolerant pass; the second pass then declares exactly these
 * subsections and parses the file strictly.
 */
struct InputLayout
{
  unsigned int             dimension   = 3;
  unsigned int             n_particles = 1;
  std::vector<std::string> material_names{"steel"};
  unsigned int             n_walls = 0;
  /// Particles/Number of beds: the lattices of rigid particles
  /// (subsections Bed, Bed 1, Bed 2, ...).
  unsigned int n_beds = 1;
  /// Gas/Model is not none: a gas study (no particles) or a coupled one.
  bool gas = false;
  /// Particles/Model = rigid: rigid (DEM) particles, not finite element
  /// bodies (issue 31).
  bool rigid = false;
};

/// First pass: reads only the layout entries, ignores everything else.
InputLayout
read_input_layout (const std::string &filename);

/// Declares every entry of a study with this layout.
void
declare_parameters (dealii::ParameterHandler &prm, const InputLayout &layout);

/// Parses the file; unknown entries are errors unless skip_undefined (the
/// first pass). Wrong types are always errors. Messages name the subsection
/// and line.
void
parse_input_file (dealii::ParameterHandler &prm,
                  const std::string        &filename,
                  bool                      skip_undefined = false);

/// Simulation-wide controls (subsection Simulation).
struct SimulationParameters
{
  unsigned int dimension             = 3;
  bool         axisymmetric          = false; ///< 2D bodies of revolution
  double       end_time              = 1e-6;
  std::string  output_directory      = "output";
  unsigned int field_output_interval = 0;
  /// Fields every this much simulated time as well [s] (0: not by time).
  double field_output_time_interval = 0;
  /// Field output formats (gas): VTU/PVD and/or HDF5/XDMF.
  bool         write_vtu = true, write_hdf5 = false;
  unsigned int time_series_interval = 10;
  double       progress_interval    = 5.;

  static void
  declare_parameters (dealii::ParameterHandler &prm);
  void
  parse_parameters (dealii::ParameterHandler &prm);
};
} // namespace ricochet

#endif
