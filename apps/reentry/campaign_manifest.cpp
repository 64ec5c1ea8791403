#include "apps/reentry/campaign_manifest.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "apps/reentry/campaign_summary.hpp"

#ifndef TAYLORC_CODE_VERSION
#define TAYLORC_CODE_VERSION "unknown"
#endif

namespace taylorc::reentry {

namespace {

void fnv1a(std::uint64_t& h, const std::string& bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string manifest_path(const std::string& out) { return out + ".manifest.json"; }

std::string model_files_hash(const std::string& models_dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(models_dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    const fs::path rel = fs::relative(it->path(), models_dir);
    if (it->path().extension() == ".ode" || rel.begin()->string() == "data") files.push_back(rel);
  }
  std::sort(files.begin(), files.end());
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const fs::path& f : files) {
    fnv1a(h, f.generic_string());
    fnv1a(h, std::string(1, '\0'));
    fnv1a(h, slurp(fs::path(models_dir) / f));
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

CampaignManifest make_manifest(const CampaignOptions& o) {
  CampaignManifest m;
  m.code_version = TAYLORC_CODE_VERSION;
  m.model_hash = model_files_hash(o.models_dir.empty() ? default_models_dir() : o.models_dir);
  m.options = campaign_options_json(o);
  return m;
}

nlohmann::ordered_json to_json(const CampaignManifest& m) {
  return {{"format", m.format}, {"code_version", m.code_version}, {"model_hash", m.model_hash}, {"options", m.options}};
}

void write_manifest(const CampaignManifest& m, const std::string& path) {
  const std::string tmp = path + ".tmp";
  const std::string text = to_json(m).dump(2) + "\n";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write '" + tmp + "': " + std::strerror(errno));
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) && ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot write '" + path + "': " + std::strerror(ok ? errno : err));
}

std::optional<CampaignManifest> read_manifest(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  try {
    const auto j = nlohmann::ordered_json::parse(slurp(path));
    CampaignManifest m;
    m.format = j.at("format").get<std::string>();
    m.code_version = j.at("code_version").get<std::string>();
    m.model_hash = j.at("model_hash").get<std::string>();
    m.options = j.at("options");
    return m;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a campaign manifest (" + e.what() + ")");
  }
}

void check_same_campaign(const CampaignManifest& here, const CampaignManifest& there, const std::string& path) {
  const std::string what = "--resume: '" + path + "' was written by another campaign: ";
  if (there.format != here.format)
    throw std::invalid_argument(what + "format " + there.format + " there, " + here.format + " here");
  for (const auto& [key, value] : here.options.items())
    if (!there.options.contains(key) || there.options[key] != value)
      throw std::invalid_argument(what + key + " " + (there.options.contains(key) ? there.options[key].dump() : "-") +
                                  " there, " + value.dump() + " here");
  if (there.model_hash != here.model_hash)
    throw std::invalid_argument(what + "the model files differ (hash " + there.model_hash + " there, " +
                                here.model_hash + " here)");
  if (there.code_version != here.code_version)
    throw std::invalid_argument(what + "code version " + there.code_version + " there, " + here.code_version + " here");
}

}  // namespace taylorc::reentry
