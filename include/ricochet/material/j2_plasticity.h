#ifndef ricochet_material_j2_plasticity_h
#define ricochet_material_j2_plasticity_h

#include <deal.II/base/parameter_handler.h>

#include <ricochet/material/flow_curve.h>

#include <string>

namespace ricochet
{
/**
 * The .prm side of J2 (von Mises) plasticity with isotropic hardening: the
 * entries of a material subsection that define the flow curve
 * sigma_y(equivalent plastic strain), checked and turned into a FlowCurve
 * (material/flow_curve.h, which also holds the radial return).
 */
struct J2Plasticity
{
  FlowCurve flow_curve;

  static void
  declare_parameters (dealii::ParameterHandler &prm);

  /// Reads the current (material) subsection; `where` names it.
  void
  parse_parameters (const dealii::ParameterHandler &prm,
                    const std::string              &where);
};
} // namespace ricochet

#endif
