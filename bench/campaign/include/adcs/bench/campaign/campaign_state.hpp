#pragma once
// DIR/campaign-options.json (issue 16): the options a Slurm campaign was submitted with, so that
// `adcs-bench campaign collect DIR` can rebuild the same runs (seeds, per-run scenario paths, required
// metrics, kept files) and gather them without the command line that started it. Written with
// nlohmann-json; every path in it is absolute.
#include <string>

#include <tl/expected.hpp>

#include "adcs/bench/campaign/campaign.hpp"

namespace adcs::bench::campaign {

tl::expected<void, std::string> writeCampaignState(const std::string& path, const CampaignOptions& options);
tl::expected<CampaignOptions, std::string> readCampaignState(const std::string& path);

}  // namespace adcs::bench::campaign
