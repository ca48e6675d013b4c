// What the view says about a picked particle (issue 36, item 17): its id,
// phase, radius, place, velocity, forces and contacts, in units with
// prefixes that keep the numbers readable.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "scenes/snapshot.h"

namespace caldem::scenes {

// The snapshot index of the particle with this id, if it is in the snapshot.
std::optional<uint32_t> index_of_id(const SceneSnapshot& s, uint32_t id);

// One line, e.g. "particle 1234 (nmc): r = 5.02 µm at (12.1, 30.5, 8.02) µm;
// v = 1.2 mm/s; net force 3.1 uN; contact forces 1.2 mN over 5 contacts".
std::string particle_readout(const SceneSnapshot& s, uint32_t index);

}  // namespace caldem::scenes
