#include <cmath>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "delta/core/error.hpp"
#include "joystick_device.hpp"
#include "pad.hpp"
#include "recorded_pad.hpp"
#include "recorded_stream.hpp"
#include "teleop_mapper.hpp"

namespace delta::teleop {
namespace {

using ::testing::HasSubstr;

std::vector<PadLayout> Layouts() { return LoadPadLayouts(::delta::testing::SourceDir() + "/config/joystick"); }

// Plays a recorded stream through a FIFO into a JoystickDevice and a PadState, mapping after
// every record as the client would at each of its ticks.
struct Played {
  std::vector<TeleopFrame> frames;
  PadState pad;
  const PadLayout* layout = nullptr;
};

// `layouts` must outlive the result (it points to the chosen layout).
Played Play(const std::string& file, const std::vector<PadLayout>& layouts) {
  Fifo fifo(file);
  JoystickDevice dev;
  EXPECT_EQ(dev.Open(fifo.path()), "");
  fifo.OpenWriter();
  fifo.Write(RecordedStream(file));
  std::vector<js_event> events;
  EXPECT_EQ(dev.Read(events), JoystickDevice::ReadStatus::kOk);
  Played p;
  TeleopMapper mapper;
  double t = 0.0;
  for (const js_event& e : events) {
    p.pad.Apply(e);
    if (e.type & JS_EVENT_INIT) continue;
    if (!p.layout) p.layout = &ChooseLayout(layouts, "auto", dev.name(), p.pad.axes_seen(), p.pad.buttons_seen());
    p.frames.push_back(mapper.Map(p.pad, *p.layout, t += 0.02));
  }
  return p;
}

std::vector<PadRequest> AllRequests(const Played& p) {
  std::vector<PadRequest> out;
  for (const auto& f : p.frames) out.insert(out.end(), f.requests.begin(), f.requests.end());
  return out;
}

TEST(JoystickTest, AxesAreNormalisedAsRosJoyDoes) {
  EXPECT_EQ(NormaliseAxis(0, 0.05), 0.0);
  EXPECT_EQ(NormaliseAxis(-32767, 0.05), 1.0) << "up/left is +1";
  EXPECT_EQ(NormaliseAxis(32767, 0.05), -1.0);
  EXPECT_EQ(NormaliseAxis(-32768, 0.05), 1.0) << "clamped";
  EXPECT_EQ(NormaliseAxis(-1600, 0.05), 0.0) << "inside the deadzone";
  EXPECT_NEAR(NormaliseAxis(-16384, 0.05), (16384.0 / 32767.0 - 0.05) / 0.95, 1e-12) << "rescaled beyond it";
}

TEST(JoystickTest, LayoutsAreChosenByNameOrByTheirCounts) {
  const auto layouts = Layouts();
  EXPECT_EQ(ChooseLayout(layouts, "auto", "", 8, 13).name, "ps4_kernel");
  EXPECT_EQ(ChooseLayout(layouts, "auto", "", 14, 14).name, "ps4_ds4drv");
  EXPECT_EQ(ChooseLayout(layouts, "ps4_ds4drv", "", 8, 13).name, "ps4_ds4drv");
  try {
    ChooseLayout(layouts, "auto", "Sony PLAYSTATION(R)3 Controller", 29, 17);
    FAIL() << "a PS3 pad has no layout";
  } catch (const core::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no joystick layout for 'Sony PLAYSTATION(R)3 Controller' with 29 axes and 17"));
  }
  EXPECT_THROW(ChooseLayout(layouts, "xbox", "", 8, 13), core::ConfigError);
}

TEST(JoystickTest, ABadLayoutFileIsNamedWithTheKey) {
  const std::string path = "/tmp/delta_js_layout_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << "name: bad\naxes_count: 8\nbuttons_count: 13\n"
                         "axes: {left_x: 0, left_y: 1, right_x: 3, right_y: 4, dpad_x: 6, dpad_y: 9}\n"
                         "buttons: {cross: 0, circle: 1, triangle: 2, square: 3, l1: 4, r1: 5, l2: 6, r2: 7, share: "
                         "8, options: 9, ps: 10}\n";
  try {
    LoadPadLayout(path);
    FAIL();
  } catch (const core::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": axes.dpad_y: 9 outside 0..7"));
  }
  unlink(path.c_str());
}

TEST(JoystickTest, AStickHeldAtStartDoesNothingUntilItMovesAndL1IsTheDeadMan) {
  const auto layouts = Layouts();  // outlives the layout the played stream points to
  const Played p = Play("ps4_kernel_sticks.txt", layouts);
  ASSERT_EQ(p.layout->name, "ps4_kernel") << "from the INIT burst's counts";
  ASSERT_GE(p.frames.size(), 5u);
  EXPECT_TRUE(p.frames[0].deadman) << "L1 pressed";
  EXPECT_EQ(p.frames[0].linear.x(), 0.0) << "the INIT value of the held stick is taken as centre";
  EXPECT_EQ(p.frames[1].linear.x(), 1.0) << "the stick moved: forward at full";
  EXPECT_FALSE(p.frames[4].deadman) << "L1 released";
  EXPECT_EQ(p.frames[4].linear, Eigen::Vector3d::Zero());
}

TEST(JoystickTest, ChordsFireOnceWhenTheyCloseInEitherLayout) {
  const auto layouts = Layouts();
  for (const char* file : {"ps4_kernel_chords.txt", "ps4_ds4drv_chords.txt"}) {
    const Played p = Play(file, layouts);
    EXPECT_EQ(AllRequests(p), (std::vector<PadRequest>{PadRequest::kTakeoff, PadRequest::kLand})) << file;
    for (const auto& f : p.frames) EXPECT_FALSE(f.deadman) << "chords move nothing";
  }
}

TEST(JoystickTest, GarbageIsIgnoredAndCountedATornRecordWaits) {
  const auto layouts = Layouts();
  const Played p = Play("garbage.txt", layouts);
  EXPECT_EQ(p.pad.ignored(), 2u);
  ASSERT_EQ(p.frames.size(), 3u) << "two ignored records and L1; the torn one waits for its rest";
  EXPECT_FALSE(p.frames[1].deadman);
  EXPECT_TRUE(p.frames[2].deadman);
}

TEST(JoystickTest, UnpluggingIsSeenAtOnce) {
  Fifo fifo("unplug");
  JoystickDevice dev;
  ASSERT_EQ(dev.Open(fifo.path()), "");
  fifo.OpenWriter();
  fifo.Write(RecordedStream("ps4_kernel_sticks.txt"));
  std::vector<js_event> events;
  ASSERT_EQ(dev.Read(events), JoystickDevice::ReadStatus::kOk);
  fifo.CloseWriter();  // the device goes away (ENODEV on a real pad)
  EXPECT_EQ(dev.Read(events), JoystickDevice::ReadStatus::kUnplugged);
  EXPECT_FALSE(dev.is_open());
  PadState pad;
  for (const auto& e : events) pad.Apply(e);
  pad.ReleaseAll();
  EXPECT_EQ(pad.ButtonMask(), 0u);
}

TEST(JoystickTest, HoldingShareForceLandsThenHaltsAfterOneSecond) {
  const auto layouts = Layouts();
  const PadLayout& l = ChooseLayout(layouts, "ps4_kernel", "", 8, 13);
  PadState pad;
  js_event share{0, 1, JS_EVENT_BUTTON, static_cast<uint8_t>(l.button[static_cast<size_t>(Button::kShare)])};
  pad.Apply(share);
  TeleopMapper m;
  std::vector<PadRequest> seen;
  for (double t = 0.0; t < 1.5; t += 0.02) {
    const auto f = m.Map(pad, l, t);
    seen.insert(seen.end(), f.requests.begin(), f.requests.end());
  }
  EXPECT_EQ(seen, (std::vector<PadRequest>{PadRequest::kForceLand, PadRequest::kHalt}));
}

// The grasp chords (d-pad down + cross, d-pad up + triangle) fire once, never with L1 held (L1 +
// d-pad down is DOWN).
TEST(JoystickTest, GraspAndReleaseAreTwoButtonChords) {
  const auto layouts = Layouts();
  const PadLayout& l = ChooseLayout(layouts, "ps4_kernel", "", 8, 13);
  auto button = [&](Button b, int16_t v) {
    return js_event{0, v, JS_EVENT_BUTTON, static_cast<uint8_t>(l.button[static_cast<size_t>(b)])};
  };
  auto dpad_y = [&](int16_t v) {
    return js_event{0, v, JS_EVENT_AXIS, static_cast<uint8_t>(l.axis[static_cast<size_t>(Axis::kDpadY)])};
  };
  PadState pad;
  TeleopMapper m;
  std::vector<PadRequest> seen;
  double t = 0.0;
  auto tick = [&](std::initializer_list<js_event> events) {
    for (const auto& e : events) pad.Apply(e);
    for (int i = 0; i < 3; ++i) {
      const auto f = m.Map(pad, l, t += 0.02);
      seen.insert(seen.end(), f.requests.begin(), f.requests.end());
    }
  };
  tick({dpad_y(32767), button(Button::kCross, 1)});  // d-pad down (+32767 is down) and cross
  tick({dpad_y(0), button(Button::kCross, 0)});
  tick({dpad_y(-32767), button(Button::kTriangle, 1)});
  tick({dpad_y(0), button(Button::kTriangle, 0)});
  tick({button(Button::kL1, 1), dpad_y(32767), button(Button::kCross, 1)});
  EXPECT_EQ(seen, (std::vector<PadRequest>{PadRequest::kGrasp, PadRequest::kRelease, PadRequest::kDown}));
}

}  // namespace
}  // namespace delta::teleop

namespace delta::teleop {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/delta_js_" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(JsRecordingTest, ABadLineIsNamedWithItsFileAndLine) {
  const std::string bad_type = WriteTemp("bad_type.txt", "# comment\n0 init-axis 0 0\n10 stick 1 5\n");
  EXPECT_THAT([&] { LoadJsRecording(bad_type); },
              ::testing::ThrowsMessage<core::ConfigError>(HasSubstr(bad_type + ":3: unknown type 'stick'")));
  const std::string backwards = WriteTemp("backwards.txt", "20 axis 0 1\n10 axis 0 2\n");
  EXPECT_THAT([&] { LoadJsRecording(backwards); },
              ::testing::ThrowsMessage<core::ConfigError>(HasSubstr(backwards + ":2: time goes backwards")));
  const std::string range = WriteTemp("range.txt", "0 axis 0 40000\n");
  EXPECT_THAT([&] { LoadJsRecording(range); },
              ::testing::ThrowsMessage<core::ConfigError>(HasSubstr("value -32768..32767")));
  const std::string hex = WriteTemp("hex.txt", "raw 01 zz\n");
  EXPECT_THAT([&] { LoadJsRecording(hex); }, ::testing::ThrowsMessage<core::ConfigError>(HasSubstr("'zz' is no hex")));
  EXPECT_THAT([] { LoadJsRecording("/nonexistent/stream.txt"); },
              ::testing::ThrowsMessage<core::ConfigError>(HasSubstr("cannot read")));
  for (const auto& p : {bad_type, backwards, range, hex}) std::remove(p.c_str());
}

// Played on a clock, only what has been recorded by then counts: the L1 press at 100 ms and the
// stick at 120 ms of ps4_kernel_sticks.txt, the release at 600 ms.
TEST(RecordedPadTest, OnlyWhatHasArrivedByTheClockIsPlayed) {
  RecordedPad pad(RecordedRecords("ps4_kernel_sticks.txt"), Layouts());
  EXPECT_FALSE(pad.Tick(0.05).deadman) << "before L1";
  ASSERT_NE(pad.layout(), nullptr);
  EXPECT_EQ(pad.layout()->name, "ps4_kernel");
  EXPECT_TRUE(pad.Tick(0.10).deadman);
  EXPECT_EQ(pad.Tick(0.11).linear.x(), 0.0) << "the stick held at start is centre until it moves";
  EXPECT_EQ(pad.Tick(0.12).linear.x(), 1.0);
  EXPECT_FALSE(pad.finished());
  EXPECT_FALSE(pad.Tick(0.70).deadman);
  EXPECT_TRUE(pad.finished());
  EXPECT_NEAR(pad.duration_s(), 0.62, 1e-9);
}

}  // namespace
}  // namespace delta::teleop
