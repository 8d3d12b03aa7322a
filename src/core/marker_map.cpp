#include "mopred/motion/marker_map.hpp"

#include <cmath>
#include <unordered_map>

#include "mopred/error.hpp"
#include "mopred/geometry/vec.hpp"

namespace mopred {

void validate_marker_map(const MarkerMap& map, const Linkage& linkage) {
  const std::string where = "marker map '" + map.id + "': ";
  if (map.linkage_id != linkage.id())
    throw Error(where + "is for linkage '" + map.linkage_id + "', not '" + linkage.id() + "'");
  if (!std::isfinite(map.unit_to_m) || !(map.unit_to_m > 0.0))
    throw Error(where + "unit_to_m " + std::to_string(map.unit_to_m) + "; expected a finite factor > 0");
  const Eigen::Matrix3d err = map.axes * map.axes.transpose() - Eigen::Matrix3d::Identity();
  if (!map.axes.allFinite() || err.cwiseAbs().maxCoeff() > 1e-9 || map.axes.determinant() < 0.0)
    throw Error(where + "axes is not a rotation (orthonormal with determinant +1)");
  std::vector<int> count(linkage.marker_count(), 0);
  for (const auto& [name, src] : map.markers) {
    const auto m = linkage.find_marker(name);
    if (!m) throw Error(where + "'" + name + "' is not a marker of linkage '" + linkage.id() + "'");
    if (++count[*m] > 1) throw Error(where + "marker '" + name + "' mapped twice");
    if (src.labels.empty() || src.labels.size() != src.weights.size())
      throw Error(where + "marker '" + name + "': expected as many weights as source labels (got " +
                  std::to_string(src.labels.size()) + " labels, " + std::to_string(src.weights.size()) + " weights)");
    double sum = 0.0;
    for (double w : src.weights) {
      if (!std::isfinite(w)) throw Error(where + "marker '" + name + "': a weight is not finite");
      sum += w;
    }
    if (std::abs(sum - 1.0) > 1e-9)
      throw Error(where + "marker '" + name + "': weights sum to " + std::to_string(sum) + ", expected 1");
  }
  for (int m = 0; m < linkage.marker_count(); ++m)
    if (count[m] == 0) throw Error(where + "linkage marker '" + linkage.marker_name(m) + "' is not mapped");
}

RawMotion apply_marker_map(const RawMotion& motion, const MarkerMap& map, const Linkage& linkage) {
  validate_marker_map(map, linkage);
  std::unordered_map<std::string, int> index;
  for (int i = 0; i < motion.marker_count(); ++i) index.emplace(motion.labels[i], i);
  std::string absent;
  for (const auto& [name, src] : map.markers)
    for (const std::string& l : src.labels)
      if (!index.count(l)) absent += (absent.empty() ? "'" : ", '") + l + "'";
  if (!absent.empty())
    throw Error((motion.source.empty() ? std::string("motion") : motion.source) + ": marker map '" +
                map.id + "' needs source label(s) the file does not have: " + absent);

  RawMotion out;
  const int frames = motion.frame_count();
  const int markers = linkage.marker_count();
  out.rate_hz = motion.rate_hz;
  out.source = motion.source;
  out.source_units = motion.source_units;
  out.time_s = motion.time_s;
  out.warnings = motion.warnings;
  for (int m = 0; m < markers; ++m) out.labels.push_back(linkage.marker_name(m));
  out.xyz = Eigen::MatrixXd::Zero(frames, 3 * markers);
  out.missing.setConstant(frames, markers, false);
  const Eigen::Matrix3d r = map.axes * map.unit_to_m;
  for (const auto& [name, src] : map.markers) {
    const int m = linkage.marker_index(name);
    for (int f = 0; f < frames; ++f) {
      Vec3 p = Vec3::Zero();
      bool miss = false;
      for (std::size_t k = 0; k < src.labels.size(); ++k) {
        const int s = index.at(src.labels[k]);
        if (motion.missing(f, s)) { miss = true; break; }
        p += src.weights[k] * Vec3(motion.xyz(f, 3 * s), motion.xyz(f, 3 * s + 1), motion.xyz(f, 3 * s + 2));
      }
      out.missing(f, m) = miss;
      if (!miss) out.xyz.block<1, 3>(f, 3 * m) = (r * p).transpose();
    }
  }
  return out;
}

}  // namespace mopred
