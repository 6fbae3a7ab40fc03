#include "mdp/env/afterstate_environment.hpp"

#include "mdp/model/error.hpp"

namespace mdp {

MdpAfterstateEnvironment::MdpAfterstateEnvironment(std::shared_ptr<const MdpSampler> sampler,
                                                   std::shared_ptr<const AfterstateMap> map,
                                                   std::int64_t max_episode_steps)
    : inner_(std::move(sampler), max_episode_steps), map_(std::move(map)) {
  if (!map_) throw InvalidArgument("afterstate environment: no afterstate map");
  const Mdp& m = *inner_.model();
  if (map_->row_afterstate.size() != static_cast<std::size_t>(m.num_rows()))
    throw InvalidArgument("afterstate environment: the map has " +
                          std::to_string(map_->row_afterstate.size()) + " rows, the model " +
                          std::to_string(m.num_rows()));
  const auto n = static_cast<std::int64_t>(map_->names.size());
  for (RowIndex k = 0; k < m.num_rows(); ++k)
    if (map_->row_afterstate[static_cast<std::size_t>(k)] < 0 ||
        map_->row_afterstate[static_cast<std::size_t>(k)] >= n)
      throw InvalidArgument("afterstate environment: row " + std::to_string(k) +
                            " has no valid afterstate");
}

std::unique_ptr<Environment> MdpAfterstateEnvironment::clone() const {
  return std::make_unique<MdpAfterstateEnvironment>(inner_.sampler(), map_,
                                                    inner_.max_episode_steps());
}

}  // namespace mdp
