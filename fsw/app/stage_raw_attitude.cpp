// Stage raw_attitude: the channel FDIR (fdir.hpp), then Wahba's problem
// (q-method) on the raw LOS left; the solver the correct stage shares.
#include "fsw/app/stages.hpp"

#include <array>

namespace gpsatt::app {

void solve_attitude(const ChannelSet& channels, bool calibrated, const Params& params,
                    Solution* out) {
  std::array<attitude::LosPair, cap::kMaxChannels> pairs{};
  out->valid = false;
  out->n_los = 0;
  for (std::size_t c = 0; c < channels.n; ++c) {
    const ChannelData& ch = channels.channel[c];
    if (ch.usable() && (!calibrated || ch.cal_valid)) {
      pairs[out->n_los].body = calibrated ? ch.cal : ch.raw;
      pairs[out->n_los].ref = ch.ref;
      pairs[out->n_los].weight = 1.0;
      ++out->n_los;
    }
  }
  out->valid = out->n_los >= params.min_channels &&
               attitude::solve_wahba(pairs.data(), out->n_los, params.los_sigma_rad,
                                     &out->attitude) == Status::Ok;
}

void raw_attitude(const EpochData& epoch, const Params& params, const FdirContext& fdir,
                  ChannelSet* channels, bool* suspect, Solution* raw) {
  FdirOutcome outcome;
  screen_channels(fdir, epoch.time, channels, &outcome);
  *suspect = outcome.suspect;
  solve_attitude(*channels, false, params, raw);
}

}  // namespace gpsatt::app
