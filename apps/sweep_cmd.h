// rths CLI: the `sweep` verb — a scenario over a grid of keys (scenario/sweep.h), on all cores,
// writing DIR/sweep.csv, sweep.json, points.h5 and the plots of python/rths/sweep_plot.py.
#pragma once

#include <atomic>
#include <string>

namespace rths::apps {

int CmdSweep(const std::string& path, std::string out, int threads, bool quiet, bool plots,
             const std::atomic<const char*>* stop_flag);

}  // namespace rths::apps
