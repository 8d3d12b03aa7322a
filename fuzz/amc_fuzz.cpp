// libFuzzer target for the ASF/AMC reader. The input is read twice: as an AMC against a fixed
// hand-made skeleton (with the CMU bone names, so CMU AMC files exercise every bone line), and as
// an ASF with a fixed one-frame AMC. Either read gives a consistent RawMotion or throws
// mopred::ParseError; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"
#include "mopred/io/asf_amc.hpp"

namespace {

// A made-up skeleton (directions and lengths invented) with the CMU bone names and hierarchy.
constexpr std::string_view kAsf = R"(:version 1.10
:name fuzz
:units
  mass 1.0
  length 0.45
  angle deg
:root
  order TX TY TZ RX RY RZ
  axis XYZ
  position 0 0 0
  orientation 0 0 0
:bonedata
begin
name lhipjoint
direction 0.6 -0.7 0.2
length 2.5
axis 0 0 0 XYZ
end
begin
name lfemur
direction 0.3 -0.9 0
length 7.5
axis 0 0 20 XYZ
dof rx ry rz
limits (-160.0 20.0)
(-70.0 70.0)
(-60.0 70.0)
end
begin
name ltibia
direction 0.3 -0.9 0
length 7.2
axis 0 0 20 XYZ
dof rx
end
begin
name lfoot
direction 0.1 -0.2 0.9
length 2.2
axis -90 0 20 XYZ
dof rx rz
end
begin
name ltoes
direction 0 0 1
length 1.1
axis -90 0 20 XYZ
dof rx
end
begin
name rhipjoint
direction -0.6 -0.7 0.2
length 2.5
axis 0 0 0 XYZ
end
begin
name rfemur
direction -0.3 -0.9 0
length 7.5
axis 0 0 -20 XYZ
dof rx ry rz
end
begin
name rtibia
direction -0.3 -0.9 0
length 7.2
axis 0 0 -20 XYZ
dof rx
end
begin
name rfoot
direction -0.1 -0.2 0.9
length 2.2
axis -90 0 -20 XYZ
dof rx rz
end
begin
name rtoes
direction 0 0 1
length 1.1
axis -90 0 -20 XYZ
dof rx
end
begin
name lowerback
direction 0 1 0
length 2
axis 0 0 0 XYZ
dof rx ry rz
end
begin
name upperback
direction 0 1 0
length 2
axis 0 0 0 XYZ
dof rx ry rz
end
begin
name thorax
direction 0 1 0
length 2
axis 0 0 0 XYZ
dof rx ry rz
end
begin
name lowerneck
direction 0 1 0.1
length 1.5
axis 0 0 0 XYZ
dof rx ry rz
end
begin
name upperneck
direction 0 1 0
length 1.5
axis 0 0 0 XYZ
dof rx ry rz
end
begin
name head
direction 0 1 0
length 1.6
axis 0 0 0 XYZ
dof rx ry rz
end
begin
name lclavicle
direction 1 0.2 0
length 3.6
axis 0 0 0 XYZ
dof ry rz
end
begin
name lhumerus
direction 1 0 0
length 4.8
axis 180 -30 -90 XYZ
dof rx ry rz
end
begin
name lradius
direction 1 0 0
length 3.3
axis 180 -30 -90 XYZ
dof rx
end
begin
name lwrist
direction 1 0 0
length 1.6
axis 0 90 90 XYZ
dof ry
end
begin
name lhand
direction 1 0 0
length 0.6
axis 0 90 90 XYZ
dof rx rz
end
begin
name lfingers
direction 1 0 0
length 0.5
axis 0 90 90 XYZ
dof rx
end
begin
name lthumb
direction 0.7 0 0.7
length 0.7
axis -90 45 0 XYZ
dof rx rz
end
begin
name rclavicle
direction -1 0.2 0
length 3.6
axis 0 0 0 XYZ
dof ry rz
end
begin
name rhumerus
direction -1 0 0
length 5
axis 180 30 90 XYZ
dof rx ry rz
end
begin
name rradius
direction -1 0 0
length 3.3
axis 180 30 90 XYZ
dof rx
end
begin
name rwrist
direction -1 0 0
length 1.6
axis 0 -90 -90 XYZ
dof ry
end
begin
name rhand
direction -1 0 0
length 0.7
axis 0 -90 -90 XYZ
dof rx rz
end
begin
name rfingers
direction -1 0 0
length 0.5
axis 0 -90 -90 XYZ
dof rx
end
begin
name rthumb
direction -0.7 0 0.7
length 0.8
axis -90 -45 0 XYZ
dof rx rz
end
:hierarchy
begin
root lhipjoint rhipjoint lowerback
lhipjoint lfemur
lfemur ltibia
ltibia lfoot
lfoot ltoes
rhipjoint rfemur
rfemur rtibia
rtibia rfoot
rfoot rtoes
lowerback upperback
upperback thorax
thorax lowerneck lclavicle rclavicle
lowerneck upperneck
upperneck head
lclavicle lhumerus
lhumerus lradius
lradius lwrist
lwrist lhand lthumb
lhand lfingers
rclavicle rhumerus
rhumerus rradius
rradius rwrist
rwrist rhand rthumb
rhand rfingers
end
)";

constexpr std::string_view kAmc = ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 1 2 3 10 20 30\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    mopred::fuzz::check_motion(mopred::io::read_asf_amc_text(kAsf, "fixed.asf", text, "fuzz.amc", 0.05));
  } catch (const mopred::ParseError&) {
  }
  try {
    // As an ASF: the AMC names only the root, so a skeleton whose bones have dofs is rejected
    // after a full parse and FK of whatever it declares.
    mopred::fuzz::check_motion(mopred::io::read_asf_amc_text(text, "fuzz.asf", kAmc, "fixed.amc", 0.05));
  } catch (const mopred::ParseError&) {
  }
  return 0;
}
