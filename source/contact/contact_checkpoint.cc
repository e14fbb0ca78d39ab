#include <ricochet/base/checkpoint_archive.h>
#include <ricochet/contact/penalty_contact.h>

namespace ricochet
{
namespace
{
void
checkpoint_energies (CheckpointArchive &archive, ContactEnergies &energy)
{
  archive.io ("contact/absorbed", energy.absorbed);
  archive.io ("contact/stored", energy.stored);
  archive.io ("contact/boundary_work", energy.boundary_work);
  archive.io ("contact/damping", energy.damping);
}
} // namespace

// The stick and slip history of every surface point and the energies
// booked so far; the last call's forces and areas (what the statistics and
// the rows read after a step) too.
template <int dim>
void
WallContact<dim>::checkpoint (CheckpointArchive &archive)
{
  archive.expect ("wall_contact/points", points.size ());
  archive.io ("wall_contact/tangential", tangential);
  archive.io ("wall_contact/sliding", sliding);
  archive.io ("wall_contact/previous_traction", previous_traction);
  archive.io ("wall_contact/previous_damping", previous_damping);
  checkpoint_energies (archive, energy);
  archive.io ("wall_contact/forces", forces);
  archive.io ("wall_contact/areas", areas);
  archive.io ("wall_contact/deepest", deepest);
  archive.io ("wall_contact/active", active);
}

template <int dim>
void
ParticleContact<dim>::checkpoint (CheckpointArchive &archive)
{
  archive.expect ("particle_contact/points", tangential.size ());
  archive.io ("particle_contact/tangential", tangential);
  archive.io ("particle_contact/previous", previous);
  archive.io ("particle_contact/previous_damping", previous_damping);
  archive.io ("particle_contact/face_velocity", face_velocity);
  archive.io ("particle_contact/sliding", sliding);
  archive.io ("particle_contact/last_kt", last_kt);
  checkpoint_energies (archive, energy);
  archive.io ("particle_contact/areas", areas);
  archive.io ("particle_contact/forces", forces);
  archive.io ("particle_contact/deepest", deepest);
  archive.io ("particle_contact/active", active);
  archive.io ("particle_contact/traffic", traffic);
}

template <int dim>
void
PenaltyContact<dim>::checkpoint (CheckpointArchive &archive)
{
  bool walls_present = wall_contact != nullptr;
  bool pairs_present = particle_contact != nullptr;
  archive.io ("penalty_contact/walls", walls_present);
  archive.io ("penalty_contact/pairs", pairs_present);
  AssertThrow (walls_present == (wall_contact != nullptr) &&
                   pairs_present == (particle_contact != nullptr),
               ExcCheckpointMismatch ("the contacts (walls, particle pairs) "
                                      "differ from the checkpoint's"));
  if (wall_contact)
    wall_contact->checkpoint (archive);
  if (particle_contact)
    particle_contact->checkpoint (archive);
}

template void
WallContact<2>::checkpoint (CheckpointArchive &);
template void
WallContact<3>::checkpoint (CheckpointArchive &);
template void
ParticleContact<2>::checkpoint (CheckpointArchive &);
template void
ParticleContact<3>::checkpoint (CheckpointArchive &);
template void
PenaltyContact<2>::checkpoint (CheckpointArchive &);
template void
PenaltyContact<3>::checkpoint (CheckpointArchive &);
} // namespace ricochet
