#ifndef ricochet_fluid_gas_choices_h
#define ricochet_fluid_gas_choices_h

#include <ricochet/base/choice.h>
#include <ricochet/fluid/fv_kernel.h>

namespace ricochet
{
/**
 * The user choices of subsection Gas, each one table of input name <->
 * value (Choice): the entry's allowed values and its parse come from it.
 */
namespace gas_choices
{
inline const Choice<euler::FluxType> &
flux ()
{
  static const Choice<euler::FluxType> c{{"hllc", euler::FluxType::hllc},
                                         {"hlle", euler::FluxType::hlle},
                                         {"rusanov", euler::FluxType::rusanov}};
  return c;
}

inline const Choice<fv::Limiter> &
limiter ()
{
  static const Choice<fv::Limiter> c{
      {"barth-jespersen", fv::Limiter::barth_jespersen},
      {"venkatakrishnan", fv::Limiter::venkatakrishnan},
      {"minmod", fv::Limiter::minmod},
      {"characteristic", fv::Limiter::characteristic},
      {"none", fv::Limiter::none}};
  return c;
}

/// Gas/Domain.
enum class Domain
{
  channel,
  plate_with_hole,
  channel_with_holes,
  gmsh
};
inline const Choice<Domain> &
domain ()
{
  static const Choice<Domain> c{
      {"channel", Domain::channel},
      {"plate with hole", Domain::plate_with_hole},
      {"channel with holes", Domain::channel_with_holes},
      {"gmsh", Domain::gmsh}};
  return c;
}

inline const Choice<fv::ViscosityLaw> &
viscosity_law ()
{
  static const Choice<fv::ViscosityLaw> c{
      {"constant", fv::ViscosityLaw::constant},
      {"sutherland", fv::ViscosityLaw::sutherland}};
  return c;
}

/// Gas/Turbulence/Model: on or off.
inline const Choice<bool> &
turbulence_model ()
{
  static const Choice<bool> c{{"none", false}, {"k-epsilon", true}};
  return c;
}

/// Gas/Turbulence/Near-wall treatment: low Reynolds or not.
inline const Choice<bool> &
near_wall_treatment ()
{
  static const Choice<bool> c{{"wall functions", false},
                              {"low reynolds", true}};
  return c;
}

inline const Choice<fv::Boundary> &
boundary_type ()
{
  static const Choice<fv::Boundary> c{
      {"transmissive", fv::Boundary::transmissive},
      {"slip wall", fv::Boundary::slip_wall},
      {"symmetry", fv::Boundary::symmetry},
      {"no-slip wall", fv::Boundary::no_slip_wall},
      {"supersonic inflow", fv::Boundary::supersonic_inflow},
      {"subsonic inflow", fv::Boundary::subsonic_inflow},
      {"subsonic outflow", fv::Boundary::subsonic_outflow},
      {"velocity inflow", fv::Boundary::velocity_inflow}};
  return c;
}
} // namespace gas_choices
} // namespace ricochet

#endif
