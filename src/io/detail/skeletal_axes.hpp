#pragma once
// Private helper of the skeletal readers (BVH, ASF/AMC): the matrix taking a file coordinate to
// the output, out = M * in, for the chosen axes and unit factor.
#include <Eigen/Core>

#include "mopred/io/bvh.hpp"  // SkeletalAxes

namespace mopred::io::detail {

inline Eigen::Matrix3d skeletal_output_matrix(SkeletalAxes axes, double unit_to_m) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  if (axes == SkeletalAxes::y_up_to_z_up) {  // rows pick the file axes: X = Z, Y = X, Z = Y
    m << 0, 0, 1,  //
        1, 0, 0,   //
        0, 1, 0;
  }
  return m * unit_to_m;
}

}  // namespace mopred::io::detail
