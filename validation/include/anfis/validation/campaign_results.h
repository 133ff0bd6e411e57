// The results file of a campaign run (JSON lines, schema "anfis.campaign-results/2"): a header
// line naming the spec, the fingerprints of the spec, the observer models and the FDI
// configuration, the FDI code that ran (interpreter or generated), the campaign's scenario count
// and the shard; then one CampaignRecord per line in index order.
//
// ReadCampaignResults refuses, naming the file and line: a line that is not one JSON object
// (a truncated or corrupt file), a missing or foreign header, a record that does not parse,
// indices out of order or outside the shard. MergeCampaignResults refuses files from different
// specs, models, configurations or FDI code, and a set of shards that misses or repeats a
// scenario; its records are the unsharded run's, so the report built from them is the same byte
// for byte.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "anfis/validation/campaign_run.h"

namespace anfis::validation {

inline constexpr char kCampaignResultsSchema[] = "anfis.campaign-results/2";

struct CampaignResultsHeader {
  std::string spec;  // the spec's path as given (informative; the fingerprint decides)
  std::string spec_fingerprint;
  std::string models_fingerprint;
  std::string fdi_fingerprint;
  std::string fdi_code;  // "interpreter", "generated double", "generated float"
  std::int64_t scenarios = 0;
  int shard = 0, shards = 1;
};

struct CampaignResults {
  CampaignResultsHeader header;
  std::vector<CampaignRecord> records;  // in index order
};

// The header line and one line per record, each ending in '\n'.
std::string CampaignResultsText(const CampaignResults& results);
std::string CampaignRecordLine(const CampaignRecord& record);
CampaignResults ReadCampaignResults(const std::string& path);
// `inputs` in any order; throws Error naming the file that does not fit.
CampaignResults MergeCampaignResults(const std::vector<std::string>& paths);

// The fingerprint of an observer folder: the six observers' files (FdiObserverNames()) in order.
std::string ModelsFingerprint(const std::string& models_dir);
std::string FileFingerprint(const std::string& path);

}  // namespace anfis::validation
