// The twin's magnet (twin/magnet.hpp): it picks up a tool its point touches slowly enough, the
// weld carries the tool with the link, switched off it lets go, and the person's hand takes the
// tool only within reach.
#include "twin/magnet.hpp"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "delta/core/error.hpp"
#include "robot_fixture.hpp"
#include "scene_files.hpp"
#include "twin/prop_monitor.hpp"
#include "twin/scene.hpp"
#include "twin/twin.hpp"

namespace delta::sim {
namespace {

using testing::WriteScene;

std::string ToolScene(const Eigen::Vector3d& at, const Eigen::Vector3d& hand) {
  std::ostringstream y;
  y.precision(10);
  y << "props:\n  - {name: tool, kind: tool, position_m: [" << at.x() << ", " << at.y() << ", " << at.z()
    << "], size_m: [0.12, 0.04, 0.02], mass_kg: 0.1, hand_m: [" << hand.x() << ", " << hand.y() << ", " << hand.z()
    << "]}\n";
  return y.str();
}

// The robot lying at rest, with the tool on the floor `gap_m` beyond link 1's magnet point
// (horizontally, away from the robot's centre), and the hand at `hand` (NaN: at the tool).
class MagnetTwin {
 public:
  MagnetTwin(double gap_m, Eigen::Vector3d hand) {
    const auto& d = ::delta::testing::DeltaRobot();
    Eigen::Vector3d point, centre;
    {
      // Where the magnet's point rests: a tool far away, the robot dropped and settled.
      MjcfOptions o;
      const Scene far = LoadScene(WriteScene("far", ToolScene({3, 3, 0.01}, {3, 3, 1.8})));
      o.extra_worldbody_xml = SceneMjcf(far, Eigen::Vector2d::Zero(), 0.0);
      o.extra_equality_xml = SceneEqualityMjcf(far, d.magnet_link);
      Twin dropped(d, o);
      for (int i = 0; i < 2000; ++i) dropped.Step();
      initial_height_m_ = dropped.BasePosition().z();
      point = Magnet(dropped, far, d, Eigen::Vector2d::Zero(), 0.0).PointW(dropped, 0);
      centre = Eigen::Map<const Eigen::Vector3d>(dropped.data()->subtree_com);
    }
    Eigen::Vector3d out = point - centre;
    out.z() = 0.0;
    out.normalize();
    // The tool's long side along `out`: its near end face `gap_m` beyond the point.
    tool_at_ = point + out * (0.06 + gap_m);
    tool_at_.z() = 0.01;
    if (!hand.allFinite()) hand = tool_at_;
    std::ostringstream y;
    y.precision(10);
    const double yaw = std::atan2(out.y(), out.x());
    y << "props:\n  - {name: tool, kind: tool, position_m: [" << tool_at_.x() << ", " << tool_at_.y() << ", "
      << tool_at_.z() << "], facing_rad: " << yaw << ", mass_kg: 0.1, hand_m: [" << hand.x() << ", " << hand.y() << ", "
      << hand.z() << "]}\n";
    scene_ = LoadScene(WriteScene("near", y.str()));
    MjcfOptions o;
    o.initial_height_m = initial_height_m_;
    o.extra_worldbody_xml = SceneMjcf(scene_, Eigen::Vector2d::Zero(), 0.0);
    o.extra_equality_xml = SceneEqualityMjcf(scene_, d.magnet_link);
    twin_ = std::make_unique<Twin>(d, o);
    magnet_ = std::make_unique<Magnet>(*twin_, scene_, d, Eigen::Vector2d::Zero(), 0.0);
    monitor_ = std::make_unique<PropMonitor>(*twin_, scene_, 0.0);
  }
  // Steps `seconds`; the events of the magnet.
  std::vector<std::string> Run(double seconds) {
    std::vector<std::string> events;
    for (int i = 0; i < static_cast<int>(seconds * 1000); ++i) {
      twin_->Step();
      for (auto& e : magnet_->Step(*twin_)) events.push_back(e);
    }
    return events;
  }
  PropReading Tool() { return monitor_->Read(*twin_).at(0); }
  Twin& twin() { return *twin_; }
  Magnet& magnet() { return *magnet_; }

 private:
  double initial_height_m_ = 0.0;
  Eigen::Vector3d tool_at_;
  Scene scene_;
  std::unique_ptr<Twin> twin_;
  std::unique_ptr<Magnet> magnet_;
  std::unique_ptr<PropMonitor> monitor_;
};

TEST(MagnetTest, PicksUpATouchedToolCarriesItWithTheLinkAndDropsItAwayFromTheHand) {
  MagnetTwin t(0.005, Eigen::Vector3d(-3, -3, 1.8));
  t.Run(0.2);
  EXPECT_FALSE(t.Tool().active) << "off: nothing attaches";
  t.magnet().Command(true);
  const auto events = t.Run(0.1);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NE(events[0].find("the magnet picks up 'tool'"), std::string::npos) << events[0];
  EXPECT_TRUE(t.Tool().active);
  const Eigen::Vector3d at = t.Tool().p_W;
  const double gap = t.magnet().Gap(t.twin(), 0);
  // Link 1 lifted: the tool goes with it, where it was on the link.
  t.twin().AddDisturbance(0, t.twin().time(), 0.3, Eigen::Vector3d(0, 0, 40), Eigen::Vector3d::Zero());
  t.Run(0.3);
  EXPECT_GT(t.Tool().p_W.z() - at.z(), 0.02) << "lifted with link 1";
  EXPECT_NEAR(t.magnet().Gap(t.twin(), 0), gap, 0.002) << "still where it was on the link";
  t.magnet().Command(false);
  const auto dropped = t.Run(1.0);
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_NE(dropped[0].find("it falls"), std::string::npos) << dropped[0];
  EXPECT_FALSE(t.Tool().active);
  EXPECT_FALSE(t.Tool().in_hand);
  EXPECT_LT(t.Tool().p_W.z(), 0.02) << "back on the floor";
}

TEST(MagnetTest, TheHandTakesTheToolWhenTheMagnetLetsGoWithinReach) {
  MagnetTwin t(0.005, Eigen::Vector3d::Constant(NAN));
  t.magnet().Command(true);
  t.Run(0.1);
  ASSERT_TRUE(t.Tool().active);
  t.magnet().Command(false);
  const auto events = t.Run(0.5);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NE(events[0].find("the hand takes it"), std::string::npos) << events[0];
  EXPECT_TRUE(t.Tool().in_hand);
  t.magnet().Command(true);
  EXPECT_TRUE(t.Run(0.5).empty()) << "the hand's tool is not picked up again";
  EXPECT_FALSE(t.Tool().active);
}

TEST(MagnetTest, AToolBeyondReachIsNotPickedUp) {
  MagnetTwin t(0.03, Eigen::Vector3d(-3, -3, 1.8));
  t.magnet().Command(true);
  EXPECT_TRUE(t.Run(0.5).empty());
  EXPECT_FALSE(t.Tool().active);
  EXPECT_GT(t.magnet().Gap(t.twin(), 0), 0.02);
}

TEST(MagnetTest, AToolSceneNamesItsMistakes) {
  auto error = [](const std::string& text) { return testing::SceneLoadError("bad_tool", text); };
  EXPECT_NE(error("props: [{name: t, kind: tool, position_m: [1, 0, 0.01]}]").find("hand_m: needs [x, y, z]"),
            std::string::npos);
  EXPECT_NE(
      error("props: [{name: t, kind: tool, position_m: [1, 0, 0.01], hand_m: [1, 0, -1]}]").find("below the floor"),
      std::string::npos);
  const Scene tool =
      LoadScene(WriteScene("tool", "props: [{name: t, kind: tool, position_m: [1, 0, 0.01], hand_m: [1, 0, 1.8]}]"));
  try {
    SceneEqualityMjcf(tool);
    ADD_FAILURE() << "a tool for a robot without a magnet was accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("needs a robot with a magnet"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace delta::sim
