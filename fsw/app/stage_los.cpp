// Stage los: body-frame LOS from the single differences of every Ready
// channel (method.md eq. 3.9, the elevation mask), each outcome counted by
// reason (los::count).
#include "fsw/app/stages.hpp"

namespace gpsatt::app {

void compute_los(const los::LosGeometry& geometry, ChannelSet* channels,
                 los::LosCounters* counters) {
  channels->n_usable = 0;
  for (std::size_t c = 0; c < channels->n; ++c) {
    ChannelData& ch = channels->channel[c];
    if (ch.state != ChannelState::Ready) {
      continue;
    }
    los::LosEstimate est;
    const Status s = los::estimate_los_from(geometry, ch.sd_cycles, ch.baselines, &est);
    los::count(est, counters);
    ch.reject = est.reason;
    if (s != Status::Ok) {
      ch.state = ChannelState::LosRejected;
      continue;
    }
    ch.raw = est.u;
    ch.residual_m = est.residual_m;
    ch.state = ChannelState::Usable;
    ++channels->n_usable;
  }
}

}  // namespace gpsatt::app
