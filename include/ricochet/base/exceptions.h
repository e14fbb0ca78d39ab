#ifndef ricochet_base_exceptions_h
#define ricochet_base_exceptions_h

#include <deal.II/base/exceptions.h>

#include <string>

namespace ricochet
{
/// A value in the parameter file that is outside what the physics allows.
DeclException4 (ExcBadParameter,
                std::string,
                std::string,
                std::string,
                std::string,
                << "In subsection <" << arg1 << ">, entry <" << arg2
                << ">: the value <" << arg3 << "> is not allowed; expected "
                << arg4 << ".");

/// Any other problem with the input (files, geometry, layout).
DeclException1 (ExcInputError, std::string, << arg1);

/// The solver lost stability: names what failed, where and when.
DeclException1 (ExcSolverFailure, std::string, << arg1);
} // namespace ricochet

#endif
