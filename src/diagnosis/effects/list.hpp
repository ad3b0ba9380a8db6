#pragma once
// The registered effects, in their fixed order (the order of the diagnosis's candidates and of
// the self-check's noise seeds): one line each, added above the last line.
// effects/<name>.cpp defines std::unique_ptr<Effect> make_<name>_effect().
#define GRAINCAL_DIAGNOSIS_EFFECTS(X) \
  X(contact_plasticity)               \
  X(wall_friction)                    \
  X(particle_shape)                   \
  X(polydispersity)                   \
  X(machine_compliance)               \
  X(packing_density)                  \
  X(contact_cohesion)                 \
  X(fill_fabric)                      \
  /* the end of the list */
