#include "recorded_pad.hpp"

#include "joystick_device.hpp"

namespace delta::teleop {

RecordedPad::RecordedPad(std::vector<JsRecord> records, std::vector<PadLayout> layouts, std::string layout)
    : records_(std::move(records)), layouts_(std::move(layouts)), requested_(std::move(layout)) {}

TeleopFrame RecordedPad::Tick(double t_s) {
  for (; next_ < records_.size() && 1e-3 * records_[next_].time_ms <= t_s; ++next_)
    bytes_.insert(bytes_.end(), records_[next_].bytes.begin(), records_[next_].bytes.end());
  events_.clear();
  TakeJsEvents(bytes_, events_);
  for (const js_event& e : events_) pad_.Apply(e);
  // As the client with a plain file: the counts come from the INIT burst.
  if (!layout_ && (requested_ != "auto" || (pad_.axes_seen() > 0 && pad_.buttons_seen() > 0)))
    layout_ = &ChooseLayout(layouts_, requested_, "", pad_.axes_seen(), pad_.buttons_seen());
  return layout_ ? mapper_.Map(pad_, *layout_, t_s) : TeleopFrame{};
}

}  // namespace delta::teleop
