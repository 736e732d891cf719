#pragma once
// A heat channel: one thermal model's state on the beads (physics/heat_model.h). Channel 0 is the
// run's own; each heat variant (case/heat_variants.h) is one more. The beads' heat fields hold
// every channel, channel-interleaved (state/bead_fields.h, Channels: BeadState::temperature.at(i,
// c)); a bead migrates, has ghosts, hands sums back, is checkpointed and logged with all of them,
// a variant's records and series named as the run's with "@<variant>". The contact loop and the
// heat step walk the channels through the same code, across them in vector lanes; the mechanics
// and the wall exposure (contact time and episodes) are shared.
#include <array>
#include <string>
#include <vector>

#include "physics/models.h"
#include "core/heat_variant.h"

namespace tumble {

struct HeatChannel {
  std::string name; // "" for the run's own, else the variant's
  const HeatModel* model = nullptr;
  std::array<double, wall_part_count> wall_heat{};      // J the walls gave this rank's beads since t = 0
  std::array<double, wall_part_count> wall_heat_rate{}; // W this step
  // The first channel (this one or an earlier) with this one's bead-bead conductance law and
  // coefficients: the contact loop computes each contact's K once for all the channels that
  // share it (the variants of the walls' readings share the run's own).
  std::size_t pair_conductance_of = 0;
};

// Each channel's pair_conductance_of, from their models.
inline void share_pair_conductances(std::vector<HeatChannel>& channels) {
  for (std::size_t k = 0; k < channels.size(); ++k) {
    const HeatModel& m = *channels[k].model;
    std::size_t first = 0;
    while (channels[first].model->conductance_model != m.conductance_model ||
           channels[first].model->bead_bead_conductance != m.bead_bead_conductance ||
           channels[first].model->dealt_material != m.dealt_material ||
           channels[first].model->classes != m.classes)
      ++first; // ends at k at the latest
    channels[k].pair_conductance_of = first;
  }
}

} // namespace tumble
