#ifndef ricochet_base_parameter_reference_h
#define ricochet_base_parameter_reference_h

#include <deal.II/base/parameter_handler.h>

#include <ostream>

namespace ricochet
{
/**
 * Prints every declared entry in .prm form: the documentation, then the
 * default and the allowed values as comments, then `set Entry = default`.
 * The output is a valid parameter file (doc/parameters.md is made from it).
 */
void
print_parameter_reference (const dealii::ParameterHandler &prm,
                           std::ostream                   &out);
} // namespace ricochet

#endif
