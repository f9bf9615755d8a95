// The twin's props: the YAML scene (every key checked, errors naming the file and the key), the
// generated bodies beside the robot, and what PropMonitor reads of a button and a sliding door.
#include "twin/scene.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "delta/core/error.hpp"
#include "robot_fixture.hpp"
#include "scene_files.hpp"
#include "test_domain.hpp"
#include "twin/hand_over.hpp"
#include "twin/prop_monitor.hpp"
#include "twin/twin.hpp"

namespace delta::sim {
namespace {

using testing::WriteScene;

std::string LoadError(const std::string& name, const std::string& text) { return testing::SceneLoadError(name, text); }

constexpr const char* kButtonAndDoor = R"(frame: world
props:
  - {name: button, kind: button, position_m: [2.0, 0.0, 0.78], facing_rad: 3.14159265}
  - {name: door, kind: sliding_door, position_m: [-2.0, 0.0, 0.7], facing_rad: 0.0, friction_N: 7, opens: left,
     handle_friction: 0.3}
  - {name: box, kind: box, position_m: [0.0, 2.0, 1.0], size_m: [0.2, 0.15, 0.1], mass_kg: 0.2}
)";

TEST(SceneTest, TheButtonScenesFileLoadsWithThePapersButton) {
  const Scene s = LoadScene(::delta::testing::SourceDir() + "/config/scenes/button_push.yaml");
  ASSERT_EQ(s.props.size(), 1u);
  EXPECT_TRUE(s.relative_to_start);
  EXPECT_EQ(s.props[0].kind, PropKind::kButton);
  EXPECT_DOUBLE_EQ(s.props[0].diameter_m, 0.05);
  EXPECT_DOUBLE_EQ(s.props[0].position_m.z(), 0.78);
}

TEST(SceneTest, WrongScenesAreRefusedNamingTheFileAndTheKey) {
  const std::string bad_kind = LoadError("kind", "props: [{name: b, kind: lever, position_m: [1, 0, 1]}]");
  EXPECT_NE(bad_kind.find("scene_kind.yaml"), std::string::npos) << bad_kind;
  EXPECT_NE(bad_kind.find("props[0].kind: 'lever'"), std::string::npos) << bad_kind;
  EXPECT_NE(LoadError("typo", "props: [{name: b, kind: button, position_m: [1, 0, 1], travle_m: 0.01}]")
                .find("unknown key 'travle_m'"),
            std::string::npos);
  EXPECT_NE(LoadError("range", "props: [{name: b, kind: button, position_m: [1, 0, 1], travel_m: 2}]")
                .find("props[0].travel_m: 2 outside"),
            std::string::npos);
  EXPECT_NE(LoadError("where", "props: [{name: b, kind: button}]").find("position_m: needs [x, y, z]"),
            std::string::npos);
  EXPECT_NE(LoadError("twice",
                      "props: [{name: b, kind: button, position_m: [1, 0, 1]}, "
                      "{name: b, kind: button, position_m: [2, 0, 1]}]")
                .find("'b' used twice"),
            std::string::npos);
  EXPECT_NE(LoadError("frame", "frame: robot\nprops: [{name: b, kind: button, position_m: [1, 0, 1]}]")
                .find("frame: 'robot'"),
            std::string::npos);
  EXPECT_NE(LoadError("many", "props: [" + std::string("{name: a, kind: button, position_m: [1, 0, 1]},") +
                                  "{name: b, kind: button, position_m: [1, 1, 1]}," +
                                  "{name: c, kind: button, position_m: [1, 2, 1]}," +
                                  "{name: d, kind: button, position_m: [1, 3, 1]}," +
                                  "{name: e, kind: button, position_m: [1, 4, 1]}]")
                .find("at most 4"),
            std::string::npos);
  EXPECT_NE(LoadError("grip", "props: [{name: d, kind: sliding_door, position_m: [1, 0, 1], handle_friction: -0.1}]")
                .find("props[0].handle_friction: -0.1 outside"),
            std::string::npos);
  EXPECT_EQ(LoadError("good", kButtonAndDoor), "");
}

TEST(SceneTest, StartRelativePropsFollowTheStartPose) {
  Scene s = LoadScene(WriteScene("start", "frame: start\nprops: [{name: b, kind: button, position_m: [1, 0, 0.78]}]"));
  const Eigen::Vector3d p = PropOriginW(s, s.props[0], Eigen::Vector2d(0.5, -0.5), M_PI / 2);
  EXPECT_NEAR(p.x(), 0.5, 1e-12);
  EXPECT_NEAR(p.y(), 0.5, 1e-12);
  EXPECT_NEAR(p.z(), 0.78, 1e-12);
  EXPECT_NEAR(PropFacingW(s, s.props[0], M_PI / 2), M_PI / 2, 1e-12);
}

class PropTwinTest : public ::testing::Test {
 protected:
  PropTwinTest()
      : scene_(LoadScene(WriteScene("twin", kButtonAndDoor))),
        twin_(::delta::testing::DeltaRobot(), Make(scene_)),
        props_(twin_, scene_, 0.0) {}
  static MjcfOptions Make(const Scene& s) {
    MjcfOptions o;
    o.extra_worldbody_xml = SceneMjcf(s, Eigen::Vector2d::Zero(), 0.0);
    o.extra_equality_xml = SceneEqualityMjcf(s);
    return o;
  }
  const PropReading& Prop(const std::string& name) {
    readings_ = props_.Read(twin_);
    for (const auto& r : readings_)
      if (r.name == name) return r;
    throw std::runtime_error("no prop " + name);
  }
  // Pushes the prop's moving body with `f` (world) for `seconds`.
  void Push(const std::string& body, const Eigen::Vector3d& f, double seconds) {
    const int b = mj_name2id(twin_.model(), mjOBJ_BODY, body.c_str());
    for (int i = 0; i < static_cast<int>(seconds / 0.001); ++i) {
      for (int k = 0; k < 3; ++k) twin_.data()->xfrc_applied[6 * b + k] = f[k];
      twin_.Step();
    }
    for (int k = 0; k < 3; ++k) twin_.data()->xfrc_applied[6 * b + k] = 0.0;
  }
  Scene scene_;
  Twin twin_;
  PropMonitor props_;
  std::vector<PropReading> readings_;
};

TEST_F(PropTwinTest, TheRobotKeepsItsFreeJointAndItsMassBesideTheProps) {
  Twin plain(::delta::testing::DeltaRobot());
  EXPECT_LT((twin_.BasePosition() - plain.BasePosition()).norm(), 1e-12);
  twin_.Apply(Perturbation::Nominal(3));
  const int cap = mj_name2id(twin_.model(), mjOBJ_BODY, "button_cap");
  EXPECT_DOUBLE_EQ(twin_.model()->body_mass[cap], 0.02);
  EXPECT_FALSE(twin_.IsRobotBody(cap));
}

TEST_F(PropTwinTest, TheButtonIsPressedPastItsPressPointAndSpringsBack) {
  EXPECT_NEAR(Prop("button").travel_m, 0.0, 1e-6);
  EXPECT_FALSE(Prop("button").active);
  EXPECT_NEAR(Prop("button").p_W.z(), 0.78, 1e-9);
  // Facing -x: pressing in is +x. 2.5 N against 500 N/m holds it 5 mm in (the stop at 6 mm).
  Push("button_cap", Eigen::Vector3d(2.5, 0, 0), 1.0);
  EXPECT_NEAR(Prop("button").travel_m, 0.005, 3e-4);
  EXPECT_TRUE(Prop("button").active);
  Push("button_cap", Eigen::Vector3d(20.0, 0, 0), 0.5);
  EXPECT_LE(Prop("button").travel_m, 0.007);  // the stop (soft by a millimetre under 20 N, as MuJoCo limits are)
  Push("button_cap", Eigen::Vector3d::Zero(), 1.0);
  EXPECT_LT(Prop("button").travel_m, 0.0005);
  EXPECT_FALSE(Prop("button").active);
  EXPECT_DOUBLE_EQ(Prop("button").robot_force_N, 0.0);  // nothing of the robot touches it
}

TEST_F(PropTwinTest, TheDoorNeedsItsFrictionForceAndStopsAtItsOpening) {
  // Facing +x, opening to the left: along +y. Below 7 N it stays; above, it slides to the stop.
  Push("door_panel", Eigen::Vector3d(0, 5.0, 0), 1.0);
  EXPECT_LT(Prop("door").travel_m, 0.002);
  Push("door_panel", Eigen::Vector3d(0, 12.0, 0), 3.0);
  EXPECT_NEAR(Prop("door").travel_m, 0.5, 0.01);
  EXPECT_TRUE(Prop("door").active);
  EXPECT_NEAR(Prop("door").p_W.y(), 0.5, 0.01);
  EXPECT_TRUE(Prop("door").axis_W.isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(Prop("button").axis_W.isApprox(Eigen::Vector3d::UnitX(), 1e-6)) << "pressed in along +x";
}

// The handle bar slides on the robot's frames with its own friction (the scene's
// handle_friction, here 0.3): its priority is above every robot geom's, so MuJoCo takes its
// friction for their contacts instead of the larger of the two (the frames' ground friction, 1).
TEST_F(PropTwinTest, TheDoorsHandleSlidesOnTheRobotWithItsOwnFriction) {
  const mjModel* m = twin_.model();
  const int handle = mj_name2id(m, mjOBJ_GEOM, "door_handle");
  ASSERT_GE(handle, 0);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * handle], 0.3);
  int robot_geoms = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (!twin_.IsRobotBody(m->geom_bodyid[g])) continue;
    ++robot_geoms;
    EXPECT_LT(m->geom_priority[g], m->geom_priority[handle]) << "robot geom " << g;
    EXPECT_GT(m->geom_friction[3 * g], m->geom_friction[3 * handle]) << "robot geom " << g;
  }
  EXPECT_GE(robot_geoms, 3);
}

// The paper's box, handed over: its hand holds it in the air where the scene puts it; let go, it
// falls (and is said to be let go); a wrong size is refused naming the key.
TEST_F(PropTwinTest, TheBoxStaysInItsHandAndFallsWhenTheHandLetsGo) {
  const int body = mj_name2id(twin_.model(), mjOBJ_BODY, "box_body");
  ASSERT_GE(body, 0);
  EXPECT_NEAR(twin_.model()->body_mass[body], 0.2, 1e-12);
  for (int i = 0; i < 1000; ++i) twin_.Step();
  EXPECT_LT(Prop("box").travel_m, 0.002) << "held 1 s";
  EXPECT_FALSE(Prop("box").active);
  EXPECT_NEAR(Prop("box").p_W.z(), 1.0, 0.002);
  ASSERT_TRUE(twin_.SetEqualityActive("box_hand", false));
  for (int i = 0; i < 300; ++i) twin_.Step();
  EXPECT_TRUE(Prop("box").active);
  EXPECT_NEAR(Prop("box").travel_m, 0.5 * 9.81 * 0.09, 0.05) << "0.3 s of free fall";
  EXPECT_FALSE(twin_.SetEqualityActive("no_such_hand", false));
  EXPECT_NE(LoadError("bad_box", "props: [{name: b, kind: box, position_m: [0, 0, 1], size_m: [0.2, 0.1]}]")
                .find("props[0].size_m: needs [x, y, z] in metres"),
            std::string::npos);
}

// The hand lets go once both end links press on the box: a small box where the lying robot's end
// links' guard arcs meet is pressed by both and let go after 0.5 s; a box that nothing touches
// stays in its hand.
TEST(HandOverTest, TheHandLetsGoOnceBothEndLinksPressOnTheBox) {
  const auto& d = ::delta::testing::DeltaRobot();
  // The robot lying at rest from the first step (where it comes to rest when dropped), and where
  // link 1's guard arc touches link 3's there (the standard shape closes the circle).
  MjcfOptions o;
  Eigen::Vector3d corner = Eigen::Vector3d::Constant(NAN);
  {
    Twin dropped(d, o);
    for (int i = 0; i < 2000; ++i) dropped.Step();
    o.initial_height_m = dropped.BasePosition().z();
    const mjModel* m = dropped.model();
    const mjData* dd = dropped.data();
    const int l1 = mj_name2id(m, mjOBJ_BODY, "link1"), l3 = mj_name2id(m, mjOBJ_BODY, "link3");
    for (int i = 0; i < dd->ncon; ++i) {
      const int b1 = m->geom_bodyid[dd->contact[i].geom1], b2 = m->geom_bodyid[dd->contact[i].geom2];
      if ((b1 == l1 && b2 == l3) || (b1 == l3 && b2 == l1))
        corner = Eigen::Map<const Eigen::Vector3d>(dd->contact[i].pos);
    }
    // Just outside the guard circle there, 2 mm into both arcs (deeper, the stiff hand shoves
    // the robot away at the first step).
    Eigen::Vector3d out = corner - Eigen::Map<const Eigen::Vector3d>(dd->subtree_com);
    out.z() = 0.0;
    corner += out.normalized() * 0.018;
  }
  ASSERT_TRUE(corner.allFinite()) << "the end links' arcs meet in the standard shape";
  std::ostringstream yaml;
  yaml << "props:\n  - {name: box, kind: box, position_m: [" << corner.x() << ", " << corner.y() << ", " << corner.z()
       << "], size_m: [0.04, 0.04, 0.04], mass_kg: 0.05}\n"
       << "  - {name: far, kind: box, position_m: [0, 3, 1]}\n";
  const Scene scene = LoadScene(WriteScene("hand_over", yaml.str()));
  o.extra_worldbody_xml = SceneMjcf(scene, Eigen::Vector2d::Zero(), 0.0);
  o.extra_equality_xml = SceneEqualityMjcf(scene);
  Twin twin(d, o);
  HandOver hand(twin, scene);
  std::vector<std::string> let_go;
  double at = -1.0;
  for (int i = 0; i < 2000 && let_go.empty(); ++i) {
    twin.Step();
    let_go = hand.Step(twin, twin.time());
    if (!let_go.empty()) at = twin.time();
  }
  ASSERT_EQ(let_go, std::vector<std::string>{"box"});
  EXPECT_GE(at, 0.5);
  EXPECT_FALSE(twin.EqualityActive("box_hand"));
  EXPECT_TRUE(twin.EqualityActive("far_hand"));
}

}  // namespace
}  // namespace delta::sim
