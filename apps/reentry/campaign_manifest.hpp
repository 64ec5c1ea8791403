// The manifest of a campaign file (<out>.manifest.json, beside --out): what
// made the rows -- the campaign options, a hash of the model files and the
// code version -- so that `--resume` only continues a file this very
// campaign wrote, and refuses one made otherwise.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/reentry/campaign.hpp"

namespace taylorc::reentry {

struct CampaignManifest {
  std::string format = "reentry-montecarlo-1";
  std::string code_version;  // taylorc's version and commit at configure time
  std::string model_hash;    // FNV-1a 64 of the model files and data (hex)
  nlohmann::ordered_json options;
};

std::string manifest_path(const std::string& out);  // out + ".manifest.json"
CampaignManifest make_manifest(const CampaignOptions& o);
nlohmann::ordered_json to_json(const CampaignManifest& m);

// Written to a temporary file, fsync'ed, renamed over `path` (never torn).
// Throws std::runtime_error (one line).
void write_manifest(const CampaignManifest& m, const std::string& path);
// nullopt if `path` does not exist; throws std::runtime_error if unreadable.
std::optional<CampaignManifest> read_manifest(const std::string& path);

// Throws std::invalid_argument "--resume: <path> was written by another
// campaign: tol 1e-08 there, 1e-06 here" naming the first difference.
void check_same_campaign(const CampaignManifest& here, const CampaignManifest& there, const std::string& path);

// FNV-1a 64 of the .ode files under `models_dir` (and its subfolders) and of
// data/*, in name order.
std::string model_files_hash(const std::string& models_dir);

}  // namespace taylorc::reentry
