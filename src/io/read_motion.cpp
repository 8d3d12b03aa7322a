#include "mopred/io/read_motion.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>

#include "mopred/io/asf_amc.hpp"
#include "mopred/io/bvh.hpp"
#include "mopred/io/c3d.hpp"
#include "mopred/io/csv_motion.hpp"
#include "mopred/io/json_motion.hpp"
#include "mopred/io/parse_error.hpp"
#include "mopred/io/trc.hpp"

namespace mopred::io {
namespace {

using Reader = RawMotion (*)(const std::string& path);
using Writer = void (*)(const RawMotion& motion, const std::string& path);

struct Format {
  const char* extension;
  const char* name;
  Reader read;   // nullptr: not supported yet
  Writer write;  // nullptr: not supported yet
};

/// The skeleton of an AMC motion: CMU names motions <subject>_<trial>.amc beside <subject>.asf;
/// otherwise the one .asf in the folder.
std::string asf_beside(const std::string& amc_path) {
  namespace fs = std::filesystem;
  const fs::path amc(amc_path);
  const fs::path dir = amc.parent_path().empty() ? fs::path(".") : amc.parent_path();
  const std::string stem = amc.stem().string();
  const fs::path cmu = dir / (stem.substr(0, stem.find('_')) + ".asf");
  if (fs::exists(cmu)) return cmu.string();
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".asf") found.push_back(e.path().string());
  if (found.size() == 1) return found.front();
  throw ParseError::whole_file(amc_path, found.empty()
                                             ? "no ASF skeleton beside the AMC (expected " + cmu.string() + ")"
                                             : "several ASF skeletons beside the AMC and none named " +
                                                   cmu.filename().string());
}

// The one table of motion formats. A new reader or writer is one entry (or one pointer) here.
// Skeletal formats are read in file units, Z up (the marker map's unit_to_m converts).
const std::array<Format, 6> kFormats = {{
    {".c3d", "C3D", [](const std::string& p) { return read_c3d(p); }, write_c3d},
    {".trc", "TRC", [](const std::string& p) { return read_trc(p); }, write_trc},
    {".bvh", "BVH", [](const std::string& p) { return read_bvh(p); }, nullptr},
    {".amc", "ASF/AMC", [](const std::string& p) { return read_asf_amc(asf_beside(p), p); }, nullptr},
    {".csv", "CSV", [](const std::string& p) { return read_csv_motion(p); }, write_csv_motion},
    {".json", "JSON motion", [](const std::string& p) { return read_json_motion(p); }, write_json_motion},
}};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : ", ") + e;
  return s;
}

const Format* find(const std::string& ext) {
  for (const auto& f : kFormats)
    if (ext == f.extension) return &f;
  return nullptr;
}

}  // namespace

std::string motion_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext;
}

std::vector<std::string> readable_extensions() {
  std::vector<std::string> v;
  for (const auto& f : kFormats)
    if (f.read) v.emplace_back(f.extension);
  return v;
}

std::vector<std::string> writable_extensions() {
  std::vector<std::string> v;
  for (const auto& f : kFormats)
    if (f.write) v.emplace_back(f.extension);
  return v;
}

RawMotion read_motion(const std::string& path) {
  const std::string ext = motion_extension(path);
  const Format* f = find(ext);
  if (!f || !f->read)
    throw UnsupportedFormat(path + ": " +
                            (f ? std::string(f->name) + " reading is not supported yet"
                               : "unknown motion file extension '" + ext + "'") +
                            " (readable: " + join(readable_extensions()) + ")");
  return f->read(path);
}

void write_motion(const RawMotion& motion, const std::string& path) {
  const std::string ext = motion_extension(path);
  const Format* f = find(ext);
  if (!f || !f->write)
    throw UnsupportedFormat(path + ": " +
                            (f ? std::string(f->name) + " writing is not supported yet"
                               : "unknown motion file extension '" + ext + "'") +
                            " (writable: " + join(writable_extensions()) + ")");
  f->write(motion, path);
}

RawMotion to_raw_motion(const Motion& motion, const std::string& source) {
  RawMotion r;
  r.labels = motion.markers();
  r.rate_hz = motion.rate_hz();
  const int frames = motion.frame_count();
  const int markers = motion.marker_count();
  r.xyz.resize(frames, 3 * markers);
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < markers; ++m)
      for (int k = 0; k < 3; ++k) r.xyz(f, 3 * m + k) = motion.data()(k, f * markers + m);
  r.missing.setConstant(frames, markers, false);
  r.source = source;
  r.source_units = "m";
  r.time_s.resize(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) r.time_s[static_cast<std::size_t>(f)] = f / motion.rate_hz();
  return r;
}

}  // namespace mopred::io
