// YOLO box centre (paper "YOLO Grasp"): the organized cloud at the detector box's centre pixel
// (box_grasp.h), its normal from the 3D neighbourhood.
#include "bag_perception/box_grasp.h"
#include "bag_perception/grasp.h"

namespace bag_perception {

namespace {

class YoloBox : public GraspStrategy {
 public:
  StrategyInputs inputs() const override {
    StrategyInputs in;
    in.bag_cloud = false;
    in.box_required = true;
    return in;
  }
  BoxGraspResult graspBox(const Cloud& organized, const PixelBox& box, const GraspConfig& config) const override {
    return boxCentreGrasp(organized, box, config.box);
  }
};

const StrategyRegistration kRegistration("yolo_box", [] { return std::make_unique<YoloBox>(); });

}  // namespace

}  // namespace bag_perception
